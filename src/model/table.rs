//! JSBSim `<table>`: 1-D, 2-D and N-D (nested `<tableData breakPoint=...>`)
//! look-ups with linear interpolation and clamping at the ends, as FGTable does
//! (no extrapolation).
//!
//! fq extension (not JSBSim's): a `<table>` with two `independentVar`s (row, column) and
//! a `<scatteredData>` of lines `x y value` (points in any order) is a scattered 2-D table,
//! linear on a Delaunay triangulation ([`super::scattered`]); fq's DAVE-ML reader writes it
//! for an `ungriddedTableDef` whose points are not a grid.

use super::xml::Node;
use crate::dual::Scalar;
use crate::error::ModelError;

/// A look-up table. Keys are given in axis order (row, column, table, axis4...).
#[derive(Debug, Clone, PartialEq)]
pub enum Table {
    /// `y(x)`.
    D1 {
        /// Row breakpoints, strictly increasing.
        x: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
    /// `z(row, col)`, `z[r * cols.len() + c]`.
    D2 {
        /// Row breakpoints.
        rows: Vec<f64>,
        /// Column breakpoints.
        cols: Vec<f64>,
        /// Values, row-major.
        z: Vec<f64>,
    },
    /// Interpolation over the last axis between sub-tables.
    Nd {
        /// Breakpoints of the outer axis.
        bp: Vec<f64>,
        /// One sub-table per breakpoint.
        sub: Vec<Table>,
    },
    /// Scattered 2-D points, triangulated (`<scatteredData>`, an fq extension).
    Scattered(Box<super::scattered::Scattered>),
}

/// The first breakpoint at or above `k`, for `x[0] < k < x[n-1]` (so 1 ≤ i ≤ n − 1):
/// `x.partition_point(|&b| b < k)`, found by walking from where `k` would lie were the
/// breakpoints evenly spaced (most tables' axes are: one step, where a bisection of a
/// 20-breakpoint axis takes five dependent comparisons).
#[inline]
fn first_at_or_above(x: &[f64], k: f64) -> usize {
    let n = x.len();
    let guess = (k - x[0]) / (x[n - 1] - x[0]) * (n - 1) as f64;
    // (a cast saturates: a NaN guess is 0)
    let mut i = (guess as usize).clamp(1, n - 1);
    while i < n - 1 && x[i] < k {
        i += 1;
    }
    while i > 1 && x[i - 1] >= k {
        i -= 1;
    }
    i
}

/// A key within [`BREAKPOINT_SNAP`] of the neighbouring cell widths of a breakpoint, as
/// the breakpoint itself (for the gradient only: a condition given on a breakpoint, such
/// as Mach 0.8 on a Mach table, lands a rounding error to one side of it).
fn snap(x: &[f64], k: f64) -> f64 {
    let n = x.len();
    let j = x.partition_point(|&b| b < k).min(n - 1);
    for i in [j.saturating_sub(1), j] {
        let lo = x[i.saturating_sub(1)];
        let hi = x[(i + 1).min(n - 1)];
        if (k - x[i]).abs() <= BREAKPOINT_SNAP * (hi - lo) {
            return x[i];
        }
    }
    k
}

/// Relative distance (of the two cells around a breakpoint) within which a key counts as
/// on the breakpoint for [`Table::lookup_grad`]: far above rounding (1e-16), far below any
/// finite-difference step (1e-5).
const BREAKPOINT_SNAP: f64 = 1e-9;

/// Index `i` of the segment [x[i], x[i+1]] holding `k` and the fraction in it,
/// clamped to [0, 1]. `x` has at least one element.
#[inline]
fn segment(x: &[f64], k: f64) -> (usize, f64) {
    let n = x.len();
    if n < 2 || k <= x[0] || k.is_nan() {
        return (0, 0.0);
    }
    if k >= x[n - 1] {
        return (n - 2, 1.0);
    }
    cell_fraction(x, first_at_or_above(x, k), k)
}

/// The segment [x[i - 1], x[i]] and `k`'s fraction in it, clamped to [0, 1] (0 on a
/// segment of zero span); `0 < i < x.len()`.
#[inline]
fn cell_fraction(x: &[f64], i: usize, k: f64) -> (usize, f64) {
    let x0 = x[i - 1];
    let span = x[i] - x0;
    let f = if span > 0.0 {
        ((k - x0) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (i - 1, f)
}

/// [`segment`] with the fraction's derivative (0 beyond the ends), for a key off the
/// breakpoints: `None` for a key within twice [`BREAKPOINT_SNAP`] of the axis' range of
/// a breakpoint (where [`snap`] may move it and the slopes on the two sides may differ),
/// or NaN.
#[inline]
fn cell_off_breakpoints(x: &[f64], k: f64) -> Option<(usize, f64, f64)> {
    let n = x.len();
    if k.is_nan() {
        return None;
    }
    let tol = 2.0 * BREAKPOINT_SNAP * (x[n - 1] - x[0]);
    if k < x[0] {
        return (x[0] - k > tol).then_some((0, 0.0, 0.0));
    }
    if k > x[n - 1] {
        return (k - x[n - 1] > tol).then_some((n - 2, 1.0, 0.0));
    }
    let (i, f) = segment(x, k);
    if k - x[i] <= tol || x[i + 1] - k <= tol {
        return None;
    }
    let span = x[i + 1] - x[i];
    Some((i, f, if span > 0.0 { 1.0 / span } else { 0.0 }))
}

/// A cell on one side of a key: its index, the key's fraction in it and the fraction's
/// derivative ([`Table::grad_side`]).
type SideCell = (usize, f64, f64);

/// One axis of a key on (or near) a breakpoint, from one search: the cell and fraction
/// [`segment`] gives for the value, and the cell, fraction and fraction's derivative that
/// [`Table::grad_side`] takes on each side (left, then right) of the key as [`snap`] moves
/// it, the same numbers bit for bit. `x` is strictly increasing.
#[inline]
#[allow(clippy::float_cmp)] // a key equal to the last breakpoint is the case
fn axis_sides(x: &[f64], k: f64) -> ((usize, f64), [SideCell; 2]) {
    let n = x.len();
    if n < 2 || k.is_nan() {
        return (segment(x, k), [(0, 0.0, 0.0); 2]);
    }
    // x.partition_point(|&b| b < k)
    let j = if k <= x[0] {
        0
    } else if k > x[n - 1] {
        n
    } else if k == x[n - 1] {
        n - 1
    } else {
        first_at_or_above(x, k)
    };
    let value = if k <= x[0] {
        (0, 0.0)
    } else if k >= x[n - 1] {
        (n - 2, 1.0)
    } else {
        cell_fraction(x, j, k)
    };
    // snap: the key as the breakpoint it is within BREAKPOINT_SNAP of, with the
    // partition points of b < ks and b <= ks
    let jj = j.min(n - 1);
    let mut snapped = None;
    for i in [jj.saturating_sub(1), jj] {
        let lo = x[i.saturating_sub(1)];
        let hi = x[(i + 1).min(n - 1)];
        if (k - x[i]).abs() <= BREAKPOINT_SNAP * (hi - lo) {
            snapped = Some(i);
            break;
        }
    }
    // (unsnapped, the key is no breakpoint: both partition points are j)
    let (ks, lt, le) = match snapped {
        Some(m) => (x[m], m, m + 1),
        None => (k, j, j),
    };
    let side = |right: bool| -> SideCell {
        let inside = if right {
            ks >= x[0] && ks < x[n - 1]
        } else {
            ks > x[0] && ks <= x[n - 1]
        };
        if !inside {
            // segment(x, ks) outside the open range
            return if ks <= x[0] {
                (0, 0.0, 0.0)
            } else {
                (n - 2, 1.0, 0.0)
            };
        }
        let i = if right { le } else { lt }.saturating_sub(1).min(n - 2);
        let span = x[i + 1] - x[i];
        if span > 0.0 {
            (i, ((ks - x[i]) / span).clamp(0.0, 1.0), 1.0 / span)
        } else {
            (i, 0.0, 0.0)
        }
    };
    (value, [side(false), side(true)])
}

/// The value and the slopes (along the row key, then the column key) of a 2-D table
/// `z` (`nr` rows, `nc` columns, row-major) in one cell: `(index, fraction, fraction's
/// derivative)` on each axis, index 0 on a single-breakpoint axis. [`Table::lookup`]'s
/// arithmetic, so the value is its, bit for bit.
fn bilinear(
    z: &[f64],
    nr: usize,
    nc: usize,
    (r, fr, dr): (usize, f64, f64),
    (c, fc, dc): (usize, f64, f64),
) -> (f64, [f64; 2]) {
    let c1 = if nc > 1 { c + 1 } else { c };
    let r1 = if nr > 1 { r + 1 } else { r };
    let da = z[r1 * nc + c] - z[r * nc + c];
    let db = z[r1 * nc + c1] - z[r * nc + c1];
    let a = z[r * nc + c] + fr * da;
    let b = z[r * nc + c1] + fr * db;
    (a + fc * (b - a), [(da + fc * (db - da)) * dr, (b - a) * dc])
}

impl Table {
    /// Number of keys this table takes.
    pub fn dims(&self) -> usize {
        match self {
            Table::D1 { .. } => 1,
            Table::D2 { .. } => 2,
            Table::Nd { sub, .. } => 1 + sub.first().map(Table::dims).unwrap_or(2),
            Table::Scattered(_) => 2,
        }
    }

    /// Look up with the keys in axis order; `keys.len()` must be `dims()`
    /// (missing keys are taken as 0).
    pub fn lookup(&self, keys: &[f64]) -> f64 {
        let key = |i: usize| keys.get(i).copied().unwrap_or(0.0);
        match self {
            Table::D1 { x, y } => {
                if x.len() == 1 {
                    return y[0];
                }
                let (i, f) = segment(x, key(0));
                y[i] + f * (y[i + 1] - y[i])
            }
            Table::D2 { rows, cols, z } => {
                let nc = cols.len();
                let (c, fc) = if nc > 1 {
                    segment(cols, key(1))
                } else {
                    (0, 0.0)
                };
                let c1 = if nc > 1 { c + 1 } else { c };
                let (r, fr) = if rows.len() > 1 {
                    segment(rows, key(0))
                } else {
                    (0, 0.0)
                };
                let r1 = if rows.len() > 1 { r + 1 } else { r };
                let a = z[r * nc + c] + fr * (z[r1 * nc + c] - z[r * nc + c]);
                let b = z[r * nc + c1] + fr * (z[r1 * nc + c1] - z[r * nc + c1]);
                a + fc * (b - a)
            }
            Table::Nd { bp, sub } => {
                let d = self.dims();
                let (i, f) = segment(bp, key(d - 1));
                let y0 = sub[i].lookup(keys);
                if sub.len() == 1 || f <= 0.0 {
                    return y0;
                }
                let y1 = sub[i + 1].lookup(keys);
                y0 + f * (y1 - y0)
            }
            Table::Scattered(s) => s.lookup([key(0), key(1)]),
        }
    }

    /// The value and its gradient with respect to the keys (`grad[..dims()]`; missing
    /// keys are taken as 0). The table is piecewise (multi)linear: inside a cell the
    /// gradient is the cell's slope. A key on a breakpoint (within [`BREAKPOINT_SNAP`] of
    /// the cell widths), where the slope jumps, gets the mean of the slopes on either side (the limit that central
    /// differences converge to); at an end breakpoint one side is the clamped, flat
    /// extension, so that is half the end segment's slope, and beyond the ends the slope
    /// is zero. (A symmetric trim sits exactly on the β = 0 and p = r = 0 breakpoints of
    /// many tables: a one-sided slope there would couple the lateral and longitudinal
    /// axes where the table does not.) The value is [`Table::lookup`]'s, bit for bit.
    pub fn lookup_grad(&self, keys: &[f64], grad: &mut [f64]) -> f64 {
        let n = grad.len().min(8);
        let mut right = [0.0f64; 8];
        self.grad_side(keys, &mut grad[..n], false);
        self.grad_side(keys, &mut right[..n], true);
        for (g, r) in grad.iter_mut().zip(right.iter()) {
            *g = 0.5 * (*g + r);
        }
        self.lookup(keys)
    }

    /// [`Table::lookup`] and the slope `grad` (as [`Table::grad_side`] gives it, either
    /// side) when no key is within twice [`BREAKPOINT_SNAP`] of its axis' whole range of
    /// a breakpoint, where the two sides agree; `None` otherwise (and for scattered
    /// tables), when the caller takes the two-sided path. One search per axis.
    fn value_grad_off_breakpoints(&self, keys: &[f64], grad: &mut [f64]) -> Option<f64> {
        let key = |i: usize| keys.get(i).copied().unwrap_or(0.0);
        grad.iter_mut().for_each(|g| *g = 0.0);
        match self {
            Table::D1 { x, y } => {
                if x.len() == 1 {
                    return Some(y[0]);
                }
                let (i, f, df) = cell_off_breakpoints(x, key(0))?;
                let dy = y[i + 1] - y[i];
                if let Some(g) = grad.get_mut(0) {
                    *g = dy * df;
                }
                Some(y[i] + f * dy)
            }
            Table::D2 { rows, cols, z } => {
                let nc = cols.len();
                let (c, fc, dc) = if nc > 1 {
                    cell_off_breakpoints(cols, key(1))?
                } else {
                    (0, 0.0, 0.0)
                };
                let rc = if rows.len() > 1 {
                    cell_off_breakpoints(rows, key(0))?
                } else {
                    (0, 0.0, 0.0)
                };
                let (v, g2) = bilinear(z, rows.len(), nc, rc, (c, fc, dc));
                for (g, d) in grad.iter_mut().zip(g2) {
                    *g = d;
                }
                Some(v)
            }
            Table::Nd { .. } | Table::Scattered(_) => None,
        }
    }

    /// [`Table::lookup`] and [`Table::grad_side`] on both sides (`left`, `right`), the
    /// same numbers bit for bit, with one search per axis: for a 1-D or 2-D table (`None`
    /// for the others, whose caller takes the three calls).
    #[inline(never)] // the breakpoint path: kept out of the interpreter's loop
    fn value_sides(&self, keys: &[f64], left: &mut [f64], right: &mut [f64]) -> Option<f64> {
        let key = |i: usize| keys.get(i).copied().unwrap_or(0.0);
        left.iter_mut().for_each(|g| *g = 0.0);
        right.iter_mut().for_each(|g| *g = 0.0);
        match self {
            Table::D1 { x, y } => {
                if x.len() == 1 {
                    return Some(y[0]);
                }
                let ((i, f), sides) = axis_sides(x, key(0));
                for (g, (s, _, df)) in [left.get_mut(0), right.get_mut(0)].into_iter().zip(sides) {
                    if let Some(g) = g {
                        *g = (y[s + 1] - y[s]) * df;
                    }
                }
                Some(y[i] + f * (y[i + 1] - y[i]))
            }
            Table::D2 { rows, cols, z } => {
                let (nr, nc) = (rows.len(), cols.len());
                let none = ((0, 0.0), [(0, 0.0, 0.0); 2]);
                let (cv, cs) = if nc > 1 {
                    axis_sides(cols, key(1))
                } else {
                    none
                };
                let (rv, rs) = if nr > 1 {
                    axis_sides(rows, key(0))
                } else {
                    none
                };
                let (v, _) = bilinear(z, nr, nc, (rv.0, rv.1, 0.0), (cv.0, cv.1, 0.0));
                for (g, side) in [left, right].into_iter().zip(0..2) {
                    let (_, g2) = bilinear(z, nr, nc, rs[side], cs[side]);
                    for (a, b) in g.iter_mut().zip(g2) {
                        *a = b;
                    }
                }
                Some(v)
            }
            Table::Nd { .. } | Table::Scattered(_) => None,
        }
    }

    /// The one-sided gradient: from below (`right` false: the cell whose upper
    /// breakpoint a key equal to a breakpoint is) or from above.
    fn grad_side(&self, keys: &[f64], grad: &mut [f64], right: bool) {
        let key = |i: usize| keys.get(i).copied().unwrap_or(0.0);
        // the cell [x[i], x[i+1]] on the chosen side of k, its fraction and the
        // fraction's derivative (0 where the table is flat on that side)
        let cell = |x: &[f64], k: f64| -> (usize, f64, f64) {
            let n = x.len();
            if n < 2 || k.is_nan() {
                return (0, 0.0, 0.0);
            }
            let k = snap(x, k);
            let inside = if right {
                k >= x[0] && k < x[n - 1]
            } else {
                k > x[0] && k <= x[n - 1]
            };
            if !inside {
                let (i, f) = segment(x, k);
                return (i, f, 0.0);
            }
            let i = if right {
                x.partition_point(|&b| b <= k).saturating_sub(1).min(n - 2)
            } else {
                x.partition_point(|&b| b < k).saturating_sub(1).min(n - 2)
            };
            let span = x[i + 1] - x[i];
            if span > 0.0 {
                (i, ((k - x[i]) / span).clamp(0.0, 1.0), 1.0 / span)
            } else {
                (i, 0.0, 0.0)
            }
        };
        grad.iter_mut().for_each(|g| *g = 0.0);
        match self {
            Table::D1 { x, y } => {
                if x.len() == 1 {
                    return;
                }
                let (i, _, df) = cell(x, key(0));
                if let Some(g) = grad.get_mut(0) {
                    *g = (y[i + 1] - y[i]) * df;
                }
            }
            Table::D2 { rows, cols, z } => {
                let nc = cols.len();
                let (c, fc, dc) = if nc > 1 {
                    cell(cols, key(1))
                } else {
                    (0, 0.0, 0.0)
                };
                let rc = if rows.len() > 1 {
                    cell(rows, key(0))
                } else {
                    (0, 0.0, 0.0)
                };
                let (_, g2) = bilinear(z, rows.len(), nc, rc, (c, fc, dc));
                for (g, v) in grad.iter_mut().zip(g2) {
                    *g = v;
                }
            }
            Table::Nd { bp, sub } => {
                let d = self.dims();
                let (i, f, df) = cell(bp, key(d - 1));
                let n = grad.len().min(d - 1);
                sub[i].grad_side(keys, &mut grad[..n], right);
                if sub.len() == 1 {
                    return;
                }
                let mut g1 = [0.0f64; 8];
                let m = n.min(g1.len());
                sub[i + 1].grad_side(keys, &mut g1[..m], right);
                for (g, h) in grad.iter_mut().zip(g1.iter()).take(m) {
                    *g += f * (h - *g);
                }
                if let Some(g) = grad.get_mut(d - 1) {
                    *g = (sub[i + 1].lookup(keys) - sub[i].lookup(keys)) * df;
                }
            }
            // the mean over the pieces meeting at the point (both sides alike)
            Table::Scattered(s) => {
                let (_, g, _) = s.lookup_grad([key(0), key(1)]);
                for (a, b) in grad.iter_mut().zip(g) {
                    *a = b;
                }
            }
        }
    }

    /// [`Table::lookup`] on any [`Scalar`]: the value, and for a dual number the
    /// derivative by [`Table::lookup_grad`]'s piecewise rule.
    #[inline]
    #[allow(clippy::float_cmp)] // a slope jump is any difference
    pub fn lookup_s<S: Scalar>(&self, keys: &[S]) -> S {
        if let Table::Scattered(s) = self {
            return s.lookup_s(keys);
        }
        let n = keys.len().min(8);
        let mut k = [0.0f64; 8];
        for (a, b) in k.iter_mut().zip(keys) {
            *a = b.re();
        }
        if S::TANGENT {
            let (mut g, mut right) = ([0.0f64; 8], [0.0f64; 8]);
            // the common case, no key near a breakpoint: one search per axis gives the
            // value and the slope (those of the two-sided path below, bit for bit)
            if let Some(v) = self.value_grad_off_breakpoints(&k[..n], &mut g[..n]) {
                return S::chain_n(v, &g[..n], &keys[..n]);
            }
            let v = match self.value_sides(&k[..n], &mut g[..n], &mut right[..n]) {
                Some(v) => v,
                None => {
                    self.grad_side(&k[..n], &mut g[..n], false);
                    self.grad_side(&k[..n], &mut right[..n], true);
                    self.lookup(&k[..n])
                }
            };
            let mut kink = false;
            for i in 0..n {
                // on a breakpoint where the slope jumps: a kink
                if g[i] != right[i] {
                    keys[i].mark_kink();
                    kink = true;
                }
            }
            if kink {
                // the mean slopes, or one-sidedly each lane's side (crate::dual::OneSided)
                S::chain_n_sided(v, &g[..n], &right[..n], &keys[..n])
            } else {
                S::chain_n(v, &g[..n], &keys[..n])
            }
        } else {
            S::cst(self.lookup(&k[..n]))
        }
    }

    /// Parse the numbers of a leaf `<tableData>` (or an internal table's data)
    /// into a 1-D or 2-D table, with FGTable's layout rules: every line of a
    /// 1-D table has two numbers; a 2-D table's first line holds the column
    /// breakpoints and every other line a row breakpoint followed by one value
    /// per column.
    pub fn parse_leaf(node: &Node) -> Result<Table, ModelError> {
        let mut lines: Vec<Vec<f64>> = Vec::new();
        let mut line_no: Vec<usize> = Vec::new();
        for (ln, line) in node.text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            let mut row = Vec::new();
            for tok in line.split_whitespace() {
                let v: f64 = tok.parse().map_err(|_| {
                    let mut e = node.error(format!("table data: '{tok}' is not a number"));
                    e.location.line = node.line + ln;
                    e
                })?;
                if !v.is_finite() {
                    let mut e = node.error(format!("table data: '{tok}' is not a finite number"));
                    e.location.line = node.line + ln;
                    return Err(e);
                }
                row.push(v);
            }
            lines.push(row);
            line_no.push(node.line + ln);
        }
        if lines.is_empty() {
            return Err(node.error("<tableData> is empty"));
        }
        let c0 = lines[0].len();
        let is_2d = lines.len() > 1 && lines[1].len() == c0 + 1;
        if !is_2d {
            let mut x = Vec::with_capacity(lines.len());
            let mut y = Vec::with_capacity(lines.len());
            for (i, l) in lines.iter().enumerate() {
                if l.len() != 2 {
                    let mut e = node.error(format!(
                        "table shape mismatch: line {} of a 1-D table has {} numbers, expected 2",
                        i + 1,
                        l.len()
                    ));
                    e.location.line = line_no[i];
                    return Err(e);
                }
                x.push(l[0]);
                y.push(l[1]);
            }
            check_increasing(node, &x, "row")?;
            Ok(Table::D1 { x, y })
        } else {
            let cols = lines[0].clone();
            check_increasing(node, &cols, "column")?;
            let mut rows = Vec::new();
            let mut z = Vec::new();
            for (i, l) in lines.iter().enumerate().skip(1) {
                if l.len() != c0 + 1 {
                    let mut e = node.error(format!(
                        "table shape mismatch: row {} has {} numbers, expected {} (a breakpoint and {} values)",
                        i,
                        l.len(),
                        c0 + 1,
                        c0
                    ));
                    e.location.line = line_no[i];
                    return Err(e);
                }
                rows.push(l[0]);
                z.extend_from_slice(&l[1..]);
            }
            check_increasing(node, &rows, "row")?;
            Ok(Table::D2 { rows, cols, z })
        }
    }

    /// Parse a `<table>` element's data (the independentVar elements are read
    /// by the caller): one `<tableData>` gives 1-D/2-D, several with
    /// `breakPoint` give an N-D table.
    pub fn parse(node: &Node) -> Result<Table, ModelError> {
        if let Some(sd) = node.child("scatteredData") {
            return Table::parse_scattered(sd);
        }
        let datas: Vec<&Node> = node.children_named("tableData").collect();
        match datas.len() {
            0 => {
                if node.name == "tableData" {
                    Table::parse_leaf(node)
                } else {
                    Err(node.error("<table> has no <tableData>"))
                }
            }
            1 if node.name != "tableData"
                && datas[0].child("tableData").is_none()
                && datas[0].attr("breakPoint").is_none() =>
            {
                Table::parse_leaf(datas[0])
            }
            _ => {
                let mut bp = Vec::new();
                let mut sub = Vec::new();
                for d in datas {
                    let b = d.attr("breakPoint").ok_or_else(|| {
                        d.error("<tableData> of an N-D table needs a breakPoint attribute")
                    })?;
                    let v: f64 = b
                        .trim()
                        .parse()
                        .ok()
                        .filter(|v: &f64| v.is_finite())
                        .ok_or_else(|| {
                            d.error(format!("breakPoint '{b}' is not a finite number"))
                        })?;
                    bp.push(v);
                    let t = if d.child("tableData").is_some() {
                        Table::parse(d)?
                    } else {
                        Table::parse_leaf(d)?
                    };
                    if let Some(first) = sub.first()
                        && Table::dims(first) != t.dims()
                    {
                        {
                            return Err(d.error(
                                "table shape mismatch: sub-tables of different dimensions",
                            ));
                        }
                    }
                    sub.push(t);
                }
                if sub.iter().any(|t| matches!(t, Table::D1 { .. })) {
                    return Err(
                        node.error("table shape mismatch: nested tables must hold 2-D sub-tables")
                    );
                }
                check_increasing(node, &bp, "breakPoint")?;
                Ok(Table::Nd { bp, sub })
            }
        }
    }
}

impl Table {
    /// A `<scatteredData>`: lines of `x y value`.
    fn parse_scattered(node: &Node) -> Result<Table, ModelError> {
        let mut pts = Vec::new();
        let mut vals = Vec::new();
        for (ln, line) in node.text.lines().enumerate() {
            let row: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| {
                    let mut e = node.error("scattered data: not a finite number");
                    e.location.line = node.line + ln;
                    e
                })?;
            match row.as_slice() {
                [] => {}
                [x, y, v] => {
                    pts.push([*x, *y]);
                    vals.push(*v);
                }
                _ => {
                    let mut e = node.error(format!(
                        "scattered data: a line has {} numbers, expected 3 (x y value)",
                        row.len()
                    ));
                    e.location.line = node.line + ln;
                    return Err(e);
                }
            }
        }
        super::scattered::Scattered::new(&pts, &vals)
            .map(|s| Table::Scattered(Box::new(s)))
            .map_err(|m| node.error(format!("scattered data: {m}")))
    }
}

fn check_increasing(node: &Node, x: &[f64], what: &str) -> Result<(), ModelError> {
    for w in x.windows(2) {
        if w[1] <= w[0] {
            return Err(node.error(format!(
                "table {what} breakpoints are not strictly increasing ({} then {})",
                w[0], w[1]
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::xml::parse_str;
    use approx::assert_relative_eq;
    use std::path::Path;
    /// Hand-worked interpolation: exact in binary up to a few ulp.
    const TOL: f64 = 1e-12;

    fn t(xml: &str) -> Table {
        Table::parse(&parse_str(xml, Path::new("t.xml")).unwrap()).unwrap()
    }

    // The breakpoint search walks from an evenly spaced guess: the index must be the
    // bisection's on any increasing axis (uneven, with repeated breakpoints, keys on and
    // between breakpoints, near the ends).
    proptest::proptest! {
        #[test]
        fn the_breakpoint_search_finds_the_bisections_index(
            steps in proptest::collection::vec(
                proptest::prop_oneof![proptest::strategy::Just(0.0), 1e-6..10.0f64], 1..40),
            x0 in -50.0..50.0f64,
            at in 0.0..1.0f64,
            on in proptest::bool::ANY,
        ) {
            let mut x = vec![x0];
            for d in &steps {
                x.push(x[x.len() - 1] + d);
            }
            let n = x.len();
            proptest::prop_assume!(x[n - 1] > x[0]);
            let k = if on {
                x[((at * n as f64) as usize).min(n - 1)]
            } else {
                x[0] + at * (x[n - 1] - x[0])
            };
            proptest::prop_assume!(k > x[0] && k < x[n - 1]);
            proptest::prop_assert_eq!(first_at_or_above(&x, k), x.partition_point(|&b| b < k));
        }
    }

    // The two-sided path of a dual look-up on a breakpoint (`Table::value_sides`, one
    // search per axis) gives `Table::lookup`'s value and `Table::grad_side`'s slopes on
    // both sides, bit for bit: random 1-D and 2-D tables, keys on breakpoints, within the
    // snap distance of one, between them and beyond the ends.
    proptest::proptest! {
        #[test]
        fn the_two_sided_path_is_the_three_calls_bit_for_bit(
            steps in proptest::collection::vec(1e-3..10.0f64, 1..12),
            csteps in proptest::collection::vec(1e-3..10.0f64, 0..6),
            x0 in -20.0..20.0f64,
            vals in proptest::collection::vec(-100.0..100.0f64, 91),
            picks in proptest::collection::vec((0usize..13, 0usize..5, -1.0..2.0f64), 2),
        ) {
            let axis = |x0: f64, steps: &[f64]| {
                let mut x = vec![x0];
                for d in steps {
                    x.push(x[x.len() - 1] + d);
                }
                x
            };
            let rows = axis(x0, &steps);
            let cols = axis(-x0, &csteps);
            // a key on, near, between or beyond the breakpoints
            let key = |x: &[f64], (i, how, t): (usize, usize, f64)| {
                let b = x[i.min(x.len() - 1)];
                let w = x[x.len() - 1] - x[0];
                match how {
                    0 => b,
                    1 => b + 1e-12 * w.max(1.0),
                    2 => b - 1e-12 * w.max(1.0),
                    3 => x[0] + t * w,
                    _ => x[0] - 1.0 - t,
                }
            };
            let d1 = Table::D1 { x: rows.clone(), y: vals[..rows.len()].to_vec() };
            let d2 = Table::D2 {
                rows: rows.clone(),
                cols: cols.clone(),
                z: vals[..rows.len() * cols.len()].to_vec(),
            };
            let keys = [key(&rows, picks[0]), key(&cols, picks[1])];
            for (tb, n) in [(&d1, 1), (&d2, 2)] {
                let (mut l, mut r) = ([0.0; 2], [0.0; 2]);
                let v = tb.value_sides(&keys[..n], &mut l[..n], &mut r[..n]).unwrap();
                let (mut l0, mut r0) = ([0.0; 2], [0.0; 2]);
                tb.grad_side(&keys[..n], &mut l0[..n], false);
                tb.grad_side(&keys[..n], &mut r0[..n], true);
                proptest::prop_assert_eq!(v.to_bits(), tb.lookup(&keys[..n]).to_bits());
                for i in 0..n {
                    proptest::prop_assert_eq!(l[i].to_bits(), l0[i].to_bits(), "left {}", i);
                    proptest::prop_assert_eq!(r[i].to_bits(), r0[i].to_bits(), "right {}", i);
                }
            }
        }
    }

    #[test]
    fn one_d_interpolates_and_clamps() {
        let tb = t("<table><tableData>0 1\n 2 5\n 4 -3</tableData></table>");
        assert_relative_eq!(tb.lookup(&[1.0]), 3.0, epsilon = TOL); // 1 + 0.5*(5-1)
        assert_relative_eq!(tb.lookup(&[3.0]), 1.0, epsilon = TOL); // 5 + 0.5*(-3-5)
        assert_relative_eq!(tb.lookup(&[-10.0]), 1.0, epsilon = TOL); // clamped low
        assert_relative_eq!(tb.lookup(&[10.0]), -3.0, epsilon = TOL); // clamped high
        assert_relative_eq!(tb.lookup(&[2.0]), 5.0, epsilon = TOL);
    }

    /// On a breakpoint a one-sided evaluation (`crate::dual::OneSided`) gives each lane the
    /// slope of the cell its direction moves the key into: +e the slope above (-4), −e
    /// minus the slope below (-2); their half difference is the mean, -1. Off it, the
    /// mean slopes of both lanes (what central differences converge to).
    #[test]
    #[allow(clippy::float_cmp)] // exact: the slopes are small binary fractions
    fn a_one_sided_lookup_takes_each_lanes_side_of_a_breakpoint() {
        use crate::dual::{Dual, OneSided};
        let tb = t("<table><tableData>0 1\n2 5\n4 -3</tableData></table>");
        let key = Dual::<2> {
            v: 2.0,
            d: [1.0, -1.0],
        };
        assert_eq!(tb.lookup_s(&[key]).d, [-1.0, 1.0]);
        let _on = OneSided::on();
        let y = tb.lookup_s(&[key]);
        assert_eq!(y.v, 5.0);
        assert_eq!(y.d, [-4.0, -2.0]);
        assert_eq!(0.5 * (y.d[0] - y.d[1]), -1.0);
    }

    #[test]
    fn gradients_are_the_cell_slopes_and_their_mean_on_a_breakpoint() {
        // y(x): 1 at 0, 5 at 2, -3 at 4: slopes 2 and -4
        let tb = t("<table><tableData>0 1\n2 5\n4 -3</tableData></table>");
        let mut g = [0.0];
        assert_relative_eq!(tb.lookup_grad(&[1.0], &mut g), 3.0, epsilon = TOL);
        assert_relative_eq!(g[0], 2.0, epsilon = TOL);
        tb.lookup_grad(&[2.0], &mut g);
        assert_relative_eq!(g[0], -1.0, epsilon = TOL); // mean of 2 and -4
        tb.lookup_grad(&[0.0], &mut g);
        assert_relative_eq!(g[0], 1.0, epsilon = TOL); // half the end slope
        tb.lookup_grad(&[9.0], &mut g);
        assert_relative_eq!(g[0], 0.0, epsilon = TOL); // clamped
        // 2-D: z = [[0, 10], [2, 30]] at (0.5, 5): dz/drow = 0.5·2 + 0.5·20 = 11, dz/dcol = (20 - 1)/10 = 1.9
        let tb = t("<table><tableData>  0 10\n 0 0 10\n 1 2 30</tableData></table>");
        let mut g = [0.0; 2];
        assert_relative_eq!(tb.lookup_grad(&[0.5, 5.0], &mut g), 10.5, epsilon = TOL);
        assert_relative_eq!(g[0], 11.0, epsilon = TOL);
        assert_relative_eq!(g[1], 1.9, epsilon = TOL);
    }

    /// The one-search path of a dual look-up ([`Table::value_grad_off_breakpoints`])
    /// gives [`Table::lookup`]'s value and [`Table::grad_side`]'s slopes, both sides,
    /// bit for bit, wherever it answers; near a breakpoint (and at the ends) it declines.
    /// Keys: a grid through and beyond both tables, with breakpoints and their 1e-12
    /// neighbours among them.
    #[test]
    #[allow(clippy::float_cmp)] // bit for bit is the claim
    fn the_one_search_path_agrees_with_both_sides_bit_for_bit() {
        let d1 = t(
            "<table><tableData>0 1\n0.3 5\n2 -3\n2.5 4\n3 0\n3.7 1\n4 2\n5 3\n6 1\n7 0</tableData></table>",
        );
        let d2 = t(
            "<table><tableData>  -10 -5 0 5 10 20 30 40 45\n-2 1 2 3 4 5 6 7 8 9\n0 3 1 4 1 5 9 2 6 5\n\
             3 5 8 9 7 9 3 2 3 8\n4 4 6 2 6 4 3 3 8 3</tableData></table>",
        );
        let mut keys: Vec<f64> = (-40..=180).map(|i| f64::from(i) * 0.3).collect();
        for b in [-10.0f64, -2.0, 0.0, 0.3, 2.0, 3.0, 4.0, 7.0, 45.0] {
            keys.extend([b, b + 1e-12, b - 1e-12, b + 1e-6]);
        }
        let (mut answered, mut declined) = (0, 0);
        for tb in [&d1, &d2] {
            for &k0 in &keys {
                for &k1 in keys.iter().step_by(7) {
                    let k = [k0, k1];
                    let ks = &k[..tb.dims()];
                    let (mut g, mut lo, mut hi) = ([0.0; 2], [0.0; 2], [0.0; 2]);
                    let m = tb.dims();
                    match tb.value_grad_off_breakpoints(ks, &mut g[..m]) {
                        Some(v) => {
                            answered += 1;
                            tb.grad_side(ks, &mut lo[..m], false);
                            tb.grad_side(ks, &mut hi[..m], true);
                            assert_eq!(v.to_bits(), tb.lookup(ks).to_bits(), "{ks:?}");
                            assert_eq!(g, lo, "{ks:?}");
                            assert_eq!(g, hi, "{ks:?}");
                        }
                        None => declined += 1,
                    }
                }
            }
        }
        assert!(
            answered > declined,
            "{answered} answered, {declined} declined"
        );
        assert!(declined > 0);
    }

    #[test]
    fn two_d_bilinear() {
        // columns 0, 10; rows 0, 1; z = [[0, 10], [2, 30]]
        let tb = t("<table><tableData>  0 10\n 0 0 10\n 1 2 30</tableData></table>");
        // at (0.5, 5): row0 -> 5, row1 -> 16, mid -> 10.5
        assert_relative_eq!(tb.lookup(&[0.5, 5.0]), 10.5, epsilon = TOL);
        assert_relative_eq!(tb.lookup(&[2.0, 20.0]), 30.0, epsilon = TOL);
        assert_relative_eq!(tb.lookup(&[-1.0, -1.0]), 0.0, epsilon = TOL);
        assert_relative_eq!(tb.lookup(&[0.25, 10.0]), 15.0, epsilon = TOL); // 10 + .25*20
    }

    #[test]
    fn three_d_interpolates_between_breakpoints() {
        let tb = t(
            "<table><tableData breakPoint='0'>0 1\n0 0 1\n1 1 2</tableData>\
                    <tableData breakPoint='2'>0 1\n0 10 11\n1 11 12</tableData></table>",
        );
        assert_eq!(tb.dims(), 3);
        // sub0(0.5,0.5) = 1, sub1(0.5,0.5) = 11; at table key 1 -> 6
        assert_relative_eq!(tb.lookup(&[0.5, 0.5, 1.0]), 6.0, epsilon = TOL);
        assert_relative_eq!(tb.lookup(&[0.5, 0.5, 5.0]), 11.0, epsilon = TOL);
    }

    #[test]
    fn shape_errors_are_located() {
        let n = parse_str(
            "<table>\n<tableData>\n0 1\n1 2 3 4\n</tableData></table>",
            Path::new("t.xml"),
        )
        .unwrap();
        let e = Table::parse(&n).unwrap_err();
        assert!(e.message.contains("shape"), "{}", e.message);
        let n = parse_str(
            "<table><tableData>0 1\n0 2</tableData></table>",
            Path::new("t.xml"),
        )
        .unwrap();
        assert!(Table::parse(&n).unwrap_err().message.contains("increasing"));
        let n = parse_str(
            "<table><tableData>0 nan</tableData></table>",
            Path::new("t.xml"),
        )
        .unwrap();
        assert!(Table::parse(&n).is_err());
    }
}
