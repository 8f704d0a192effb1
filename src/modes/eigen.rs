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
/// decomposition takes about 19 µs, two 4 × 4 ones about 8 µs).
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
        return dense(a);
    }
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    for g in &groups {
        let sub = DMatrix::from_fn(g.len(), g.len(), |i, j| a[(g[i], g[j])]);
        let e = dense(&sub)?;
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
