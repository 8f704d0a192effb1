//! Eigenvalues and right eigenvectors (the one file that calls faer).
use nalgebra::DMatrix;

/// A complex number (re, im).
pub type C64 = (f64, f64);

/// Eigenvalues and right eigenvectors of a real square matrix.
#[derive(Debug, Clone)]
pub struct Eigen {
    /// Eigenvalues, 1/s.
    pub values: Vec<C64>,
    /// Right eigenvectors, one per eigenvalue (each of length n, unit 2-norm).
    pub vectors: Vec<Vec<C64>>,
}

/// Eigen-decompose `a`.
///
/// A matrix whose states fall into groups that do not reach one another (no non-zero
/// element couples two groups, either way: an aircraft's longitudinal and lateral states
/// in symmetric flight) is decomposed group by group, each eigenvector zero outside its
/// group: exactly the eigenpairs of the whole, at a fraction of the cost (faer's 8 × 8
/// decomposition takes about 19 µs, two 4 × 4 ones about 8 µs). Within a group, states
/// that drive the others one way only (block triangular) are decomposed block by block
/// too (`one_way`).
pub fn eigen(a: &DMatrix<f64>) -> crate::Result<Eigen> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Eigen {
            values: vec![],
            vectors: vec![],
        });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::NonFinite,
            "the matrix has non-finite elements",
        ));
    }
    let groups = decoupled_groups(a);
    if groups.len() == 1 {
        return one_way(a);
    }
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    for g in &groups {
        let sub = DMatrix::from_fn(g.len(), g.len(), |i, j| a[(g[i], g[j])]);
        let e = one_way(&sub)?;
        for (l, v) in e.values.into_iter().zip(e.vectors) {
            let mut full = vec![(0.0, 0.0); n];
            for (&i, c) in g.iter().zip(v) {
                full[i] = c;
            }
            values.push(l);
            vectors.push(full);
        }
    }
    Ok(Eigen { values, vectors })
}

/// The groups of states (each in increasing order, the groups by their first state)
/// that no non-zero element of `a` couples: the connected components of the graph with
/// an edge i–j wherever a(i, j) or a(j, i) is not zero.
fn decoupled_groups(a: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = a.nrows();
    let mut group = vec![usize::MAX; n];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for s in 0..n {
        if group[s] != usize::MAX {
            continue;
        }
        let id = groups.len();
        group[s] = id;
        let mut members = vec![s];
        let mut next = 0;
        while next < members.len() {
            let i = members[next];
            next += 1;
            for j in 0..n {
                if group[j] == usize::MAX && (a[(i, j)] != 0.0 || a[(j, i)] != 0.0) {
                    group[j] = id;
                    members.push(j);
                }
            }
        }
        members.sort_unstable();
        groups.push(members);
    }
    groups
}

/// The strongly connected components of the influence graph of `a` (an edge j → i
/// wherever a(i, j) is not zero: state j drives state i), each in increasing order, in
/// a topological order (a component drives only components after it).
fn driving_blocks(a: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = a.nrows();
    // reach[i * n + j]: j is reachable from i (Warshall's closure; n is a dozen at most)
    let mut reach = vec![false; n * n];
    for i in 0..n {
        reach[i * n + i] = true;
        for j in 0..n {
            if a[(j, i)] != 0.0 {
                reach[i * n + j] = true;
            }
        }
    }
    for k in 0..n {
        for i in 0..n {
            if reach[i * n + k] {
                for j in 0..n {
                    if reach[k * n + j] {
                        reach[i * n + j] = true;
                    }
                }
            }
        }
    }
    let mut block = vec![usize::MAX; n];
    let mut blocks: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        if block[i] != usize::MAX {
            continue;
        }
        let members: Vec<usize> = (0..n)
            .filter(|&j| reach[i * n + j] && reach[j * n + i])
            .collect();
        for &j in &members {
            block[j] = blocks.len();
        }
        blocks.push(members);
    }
    // a block before every block it reaches: by the count of blocks that reach it
    let reached_by = |b: &Vec<usize>| {
        blocks
            .iter()
            .filter(|o| o[0] != b[0] && reach[o[0] * n + b[0]])
            .count()
    };
    let mut order: Vec<(usize, Vec<usize>)> =
        blocks.iter().map(|b| (reached_by(b), b.clone())).collect();
    order.sort_by_key(|(k, b)| (*k, b[0]));
    order.into_iter().map(|(_, b)| b).collect()
}

/// Relative separation below which an eigenvalue of one block counts as shared with a
/// block it drives ([`one_way`] then decomposes the matrix whole): (λI − A_mm) is then
/// near singular and the eigenvector's part in block m ill-determined by substitution.
const BLOCK_SEPARATION: f64 = 1e-8;

/// [`dense`] of a matrix whose states split into blocks that drive one another one way
/// only (block triangular after a permutation: the f16's roll rate drives u̇, ẇ and q̇
/// through its flaperons' mean slopes at the symmetric trim, while no longitudinal state
/// drives a lateral one): the eigenvalues are the diagonal blocks' ([`dense`] of each),
/// and the eigenvector of an eigenvalue λ of block k is the block's own on k, zero on the
/// blocks before it, and on each block m after it the solution of
/// (λI − A_mm)·v_m = Σ A_mj·v_j over the blocks j before m (complex LU), normalised to
/// unit 2-norm as a whole: the eigenpairs of the whole, exactly, where faer's
/// decomposition of the whole gives them to rounding (a lateral component of 1e-15 in
/// a longitudinal mode is 0 here). Two 4 × 4 decompositions cost about two thirds of one
/// 8 × 8. The whole is taken at once when the blocks are one, or when an eigenvalue of
/// a block lies within [`BLOCK_SEPARATION`] of one of a block it drives.
fn one_way(a: &DMatrix<f64>) -> crate::Result<Eigen> {
    use nalgebra::Complex;
    let n = a.nrows();
    let blocks = driving_blocks(a);
    if blocks.len() == 1 {
        return dense(a);
    }
    let sub = |b: &[usize]| DMatrix::from_fn(b.len(), b.len(), |i, j| a[(b[i], b[j])]);
    let parts = blocks
        .iter()
        .map(|b| dense(&sub(b)))
        .collect::<crate::Result<Vec<Eigen>>>()?;
    let scale = a.amax();
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    for (k, part) in parts.iter().enumerate() {
        for (&(lr, li), w) in part.values.iter().zip(&part.vectors) {
            let lambda = Complex::new(lr, li);
            let mut v = vec![Complex::new(0.0, 0.0); n];
            for (&i, &(re, im)) in blocks[k].iter().zip(w) {
                v[i] = Complex::new(re, im);
            }
            for m in k + 1..blocks.len() {
                let bm = &blocks[m];
                let rhs = nalgebra::DVector::from_fn(bm.len(), |r, _| {
                    let i = bm[r];
                    (0..n)
                        .filter(|j| !bm.contains(j))
                        .fold(Complex::new(0.0, 0.0), |s, j| s + v[j] * a[(i, j)])
                });
                if rhs.iter().all(|c| c.re == 0.0 && c.im == 0.0) {
                    continue;
                }
                let near = parts[m].values.iter().any(|&(mr, mi)| {
                    (lambda - Complex::new(mr, mi)).norm()
                        <= BLOCK_SEPARATION * (scale + lambda.norm())
                });
                let lhs = DMatrix::from_fn(bm.len(), bm.len(), |r, c| {
                    let d = if r == c {
                        lambda
                    } else {
                        Complex::new(0.0, 0.0)
                    };
                    d - Complex::new(a[(bm[r], bm[c])], 0.0)
                });
                match lhs.lu().solve(&rhs) {
                    Some(x) if !near && x.iter().all(|c| c.re.is_finite() && c.im.is_finite()) => {
                        for (&i, c) in bm.iter().zip(x.iter()) {
                            v[i] = *c;
                        }
                    }
                    _ => return dense(a),
                }
            }
            let norm = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
            values.push((lr, li));
            vectors.push(v.iter().map(|c| (c.re / norm, c.im / norm)).collect());
        }
    }
    Ok(Eigen { values, vectors })
}

thread_local! {
    /// faer's scratch for [`dense`], kept per thread with the dimension it was sized for.
    static EVD_SCRATCH: std::cell::RefCell<Option<(usize, faer::dyn_stack::MemBuffer)>> =
        const { std::cell::RefCell::new(None) };
}

/// [`eigen`] of a matrix taken whole (finite, at least 1 × 1): faer's real
/// decomposition (`linalg::evd::evd_real`, sequential, its scratch kept per thread),
/// each conjugate pair's eigenvectors from the real and imaginary parts faer packs in
/// two columns, as `Mat::eigen` unpacks them: the same numbers, bit for bit (`fq assess`
/// of the f16, c172x and A320 with its filter states), without that call's allocations
/// and complex copy (the f16's point 0–2 % faster).
fn dense(a: &DMatrix<f64>) -> crate::Result<Eigen> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors};
    let n = a.nrows();
    if n == 1 {
        return Ok(Eigen {
            values: vec![(a[(0, 0)], 0.0)],
            vectors: vec![vec![(1.0, 0.0)]],
        });
    }
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut u = faer::Mat::<f64>::zeros(n, n);
    let failed = EVD_SCRATCH.with(|c| {
        let mut c = c.borrow_mut();
        let mut buf = match c.take() {
            Some((k, b)) if k == n => b,
            _ => MemBuffer::new(evd::evd_scratch::<f64>(
                n,
                ComputeEigenvectors::No,
                ComputeEigenvectors::Yes,
                faer::Par::Seq,
                Default::default(),
            )),
        };
        let out = evd::evd_real(
            m.as_ref(),
            s_re.as_mut(),
            s_im.as_mut(),
            None,
            Some(u.as_mut()),
            faer::Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .err();
        *c = Some((n, buf));
        out
    });
    if let Some(e) = failed {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::Eigen,
            format!("eigen-decomposition failed: {e:?}"),
        ));
    }
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    let mut push = |l: C64, v: Vec<C64>| {
        let norm = v.iter().map(|(r, i)| r * r + i * i).sum::<f64>().sqrt();
        let v = if norm > 0.0 {
            v.into_iter().map(|(r, i)| (r / norm, i / norm)).collect()
        } else {
            v
        };
        values.push(l);
        vectors.push(v);
    };
    let mut k = 0;
    while k < n {
        if s_im[k] == 0.0 || k + 1 == n {
            push(
                (s_re[k], s_im[k]),
                (0..n).map(|i| (u[(i, k)], 0.0)).collect(),
            );
            k += 1;
        } else {
            push(
                (s_re[k], s_im[k]),
                (0..n).map(|i| (u[(i, k)], u[(i, k + 1)])).collect(),
            );
            push(
                (s_re[k], -s_im[k]),
                (0..n).map(|i| (u[(i, k)], -u[(i, k + 1)])).collect(),
            );
            k += 2;
        }
    }
    Ok(Eigen { values, vectors })
}

/// ‖A·v − λ·v‖ / ‖A‖ for each pair (a residual check).
pub fn residuals(a: &DMatrix<f64>, e: &Eigen) -> Vec<f64> {
    let n = a.nrows();
    let an = a.norm().max(1e-300);
    e.values
        .iter()
        .zip(&e.vectors)
        .map(|(&(lr, li), v)| {
            let mut s = 0.0;
            for i in 0..n {
                let mut re = 0.0;
                let mut im = 0.0;
                for j in 0..n {
                    re += a[(i, j)] * v[j].0;
                    im += a[(i, j)] * v[j].1;
                }
                re -= lr * v[i].0 - li * v[i].1;
                im -= lr * v[i].1 + li * v[i].0;
                s += re * re + im * im;
            }
            s.sqrt() / an
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A v = λ v, relative to max|A|.
    fn worst_residual(a: &DMatrix<f64>, e: &Eigen) -> f64 {
        residuals(a, e).into_iter().fold(0.0, f64::max)
    }

    fn sorted(mut v: Vec<C64>) -> Vec<C64> {
        v.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        v
    }

    /// Rounding of an eigenvalue of a 6 × 6 matrix of entries of order 1 to 10 by faer's
    /// QR iteration; the block and whole decompositions differ by both roundings.
    /// Measured 3.2e-13 (absolute, the test's matrix, whose roots are of order 1 to 10).
    const ROOTS_AGREE: f64 = 1e-12;
    /// ‖A v − λ v‖ / ‖A‖ of a unit eigenvector, at rounding level: measured 2.5e-16.
    const PAIR_RESIDUAL: f64 = 1e-15;

    /// A longitudinal block (states 0, 2, 4) driven by a lateral one (1, 3, 5) and not
    /// driving it back, in the f16's pattern (its roll rate into u̇, ẇ and q̇).
    fn one_way_matrix() -> DMatrix<f64> {
        let mut a = DMatrix::zeros(6, 6);
        let lon = [[-0.02, 0.1, -9.8], [-0.3, -1.2, 0.0], [0.01, -4.0, -0.9]];
        let lat = [[-0.2, 0.05, -1.0], [-8.0, -3.0, 0.6], [2.5, -0.1, -0.4]];
        for i in 0..3 {
            for j in 0..3 {
                a[(2 * i, 2 * j)] = lon[i][j];
                a[(2 * i + 1, 2 * j + 1)] = lat[i][j];
            }
        }
        // the lateral state 3 drives the longitudinal rows
        a[(0, 3)] = -3.7;
        a[(2, 3)] = -18.5;
        a[(4, 3)] = -0.1;
        a
    }

    #[test]
    fn one_way_blocks_give_the_whole_matrix_eigenpairs() {
        let a = one_way_matrix();
        let blocks = driving_blocks(&a);
        assert_eq!(blocks, vec![vec![1, 3, 5], vec![0, 2, 4]]);
        let e = eigen(&a).unwrap();
        let whole = dense(&a).unwrap();
        assert!(
            worst_residual(&a, &e) < PAIR_RESIDUAL,
            "{}",
            worst_residual(&a, &e)
        );
        let mut apart: f64 = 0.0;
        for (x, y) in sorted(e.values.clone()).iter().zip(sorted(whole.values)) {
            apart = apart.max((x.0 - y.0).abs()).max((x.1 - y.1).abs());
        }
        assert!(apart < ROOTS_AGREE, "{apart:e}");
        println!(
            "worst pair residual {:.1e}, roots apart {apart:.1e}",
            worst_residual(&a, &e)
        );
        // a longitudinal root's vector is exactly zero on the lateral states
        let lon_block = dense(&DMatrix::from_fn(3, 3, |i, j| a[(2 * i, 2 * j)])).unwrap();
        let mut longitudinal = 0;
        for (l, v) in e.values.iter().zip(&e.vectors) {
            if lon_block.values.contains(l) {
                longitudinal += 1;
                assert!([1, 3, 5].iter().all(|&i| v[i] == (0.0, 0.0)));
            }
        }
        assert_eq!(longitudinal, 3);
    }

    #[test]
    fn a_root_shared_with_a_driven_block_is_taken_whole() {
        // a Jordan block: state 1 drives state 0, both with the root 1
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
        assert_eq!(driving_blocks(&a).len(), 2);
        let e = one_way(&a).unwrap();
        let whole = dense(&a).unwrap();
        assert_eq!(e.values, whole.values);
        assert_eq!(e.vectors, whole.vectors);
    }
}
