//! Linear interpolation on scattered 2-D points: the table behind a DAVE-ML
//! `ungriddedTableDef` of two inputs whose points are not a full grid
//! ([`crate::formats::daveml`] says when this is used).
//!
//! - **Triangulation**: the Delaunay triangulation (the `spade` crate, exact predicates) of
//!   the points with each coordinate scaled to [0, 1] over the points' range, as DST's Janus
//!   DAVE-ML library does before its Qhull triangulation: the triangles then do not depend
//!   on the inputs' units (degrees or radians, Mach or knots). Delaunay triangles are
//!   ambiguous only where four or more points are cocircular in those scaled coordinates;
//!   spade's insertion order (file order) decides there.
//! - **Inside the convex hull**: the value is linear on each triangle (barycentric
//!   weights of its three points), so the surface is continuous, goes through every point,
//!   and reproduces any function linear in the two inputs exactly.
//! - **Outside the hull**: the value at the nearest point of the hull (nearest in the
//!   scaled coordinates), that is, linear along the nearest hull edge and held beyond its
//!   ends: the 2-D counterpart of a gridded table's held end values (`extrapolate =
//!   "neither"`). It is continuous across the hull.
//! - **Derivatives** ([`Scattered::lookup_s`]): the gradient of the piece the point is in
//!   (a triangle's plane, or the nearest edge's slope along the edge outside). On a shared
//!   triangle edge or vertex, on the hull, or on the boundary between two outside pieces
//!   (within [`FACE_SNAP`] in the scaled coordinates), where the gradient jumps, the mean
//!   of the pieces' gradients is taken and the inputs that move across the fold are marked
//!   as a kink ([`crate::dual::Scalar::mark_kink`]), as for gridded tables' breakpoints.

use crate::dual::Scalar;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// A point within this distance (in the scaled [0, 1] coordinates) of a triangle's edge,
/// of the hull, or of the boundary between two outside pieces counts as on it for the
/// gradient: far above rounding (1e-16), far below a finite-difference step (1e-5).
pub const FACE_SNAP: f64 = 1e-9;

/// Triangles with a scaled doubled area below this are slivers of rounding and are skipped
/// (spade's exact predicates give no zero-area triangle; this guards the inverse).
const MIN_AREA: f64 = 1e-13;

#[derive(Debug, Clone, PartialEq)]
struct Tri {
    /// The three points' indices.
    i: [usize; 3],
    /// Inverse of [u1 − u0, u2 − u0] (scaled coordinates), row-major.
    inv: [[f64; 2]; 2],
    /// The plane's gradient in the inputs' own units.
    grad: [f64; 2],
}

/// A scattered 2-D table, triangulated.
#[derive(Debug, Clone, PartialEq)]
pub struct Scattered {
    /// The points (x, y) as given.
    pub points: Vec<[f64; 2]>,
    /// The values.
    pub values: Vec<f64>,
    lo: [f64; 2],
    span: [f64; 2],
    u: Vec<[f64; 2]>,
    tri: Vec<Tri>,
    /// Hull edges (from, to), counter-clockwise.
    hull: Vec<(usize, usize)>,
}

struct Vtx {
    p: Point2<f64>,
    i: usize,
}

impl HasPosition for Vtx {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// One piece of the interpolant at a point: its value and gradient (inputs' units).
type Piece = (f64, [f64; 2]);

impl Scattered {
    /// Triangulate `points` (at least three, pairwise distinct, not all on one line) with
    /// their `values`. The error says what is wrong with the points (the caller locates
    /// it).
    pub fn new(points: &[[f64; 2]], values: &[f64]) -> Result<Self, String> {
        if points.len() != values.len() {
            return Err(format!(
                "{} points but {} values",
                points.len(),
                values.len()
            ));
        }
        if points.len() < 3 {
            return Err(format!(
                "{} points cannot span an area: a 2-D scattered table needs at least 3 not on one line",
                points.len()
            ));
        }
        if let Some(k) = points
            .iter()
            .flatten()
            .chain(values)
            .position(|v| !v.is_finite())
        {
            return Err(format!("value {k} is not finite"));
        }
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in points {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        let span = [hi[0] - lo[0], hi[1] - lo[1]];
        if let Some(a) = (0..2).find(|&a| span[a] <= 0.0 || !span[a].is_finite()) {
            return Err(format!(
                "every point has the same input {} ({}): the points lie on one line, the hull is degenerate",
                a + 1,
                lo[a]
            ));
        }
        let scale = |p: &[f64; 2]| -> [f64; 2] {
            std::array::from_fn(|a| {
                let s = (p[a] - lo[a]) / span[a];
                // spade refuses coordinates below 2^-142 in magnitude: such a scaled
                // coordinate is 0 to every purpose here
                if s.abs() < 1e-40 { 0.0 } else { s }
            })
        };
        let u: Vec<[f64; 2]> = points.iter().map(scale).collect();
        let mut dt: DelaunayTriangulation<Vtx> = DelaunayTriangulation::new();
        for (i, q) in u.iter().enumerate() {
            dt.insert(Vtx {
                p: Point2::new(q[0], q[1]),
                i,
            })
            .map_err(|e| format!("point {} could not be triangulated: {e:?}", i + 1))?;
        }
        if dt.num_vertices() != points.len() {
            return Err("two points coincide after scaling to the points' range".into());
        }
        let mut tri = Vec::new();
        for f in dt.inner_faces() {
            let i = f.vertices().map(|v| v.data().i);
            let (a, b, c) = (u[i[0]], u[i[1]], u[i[2]]);
            let m = [[b[0] - a[0], c[0] - a[0]], [b[1] - a[1], c[1] - a[1]]];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if det.abs() < MIN_AREA {
                continue;
            }
            let inv = [
                [m[1][1] / det, -m[0][1] / det],
                [-m[1][0] / det, m[0][0] / det],
            ];
            // value = v0 + λ1 (v1 − v0) + λ2 (v2 − v0), λ = inv · (u − u0); u = (x − lo)/span
            let (d1, d2) = (values[i[1]] - values[i[0]], values[i[2]] - values[i[0]]);
            let grad = std::array::from_fn(|a| (d1 * inv[0][a] + d2 * inv[1][a]) / span[a]);
            tri.push(Tri { i, inv, grad });
        }
        if tri.is_empty() {
            return Err(
                "the points lie on one line: no triangle, the hull is degenerate (give the data as a 1-D table of the line's parameter)"
                    .into(),
            );
        }
        let hull = dt
            .convex_hull()
            .map(|e| (e.from().data().i, e.to().data().i))
            .collect();
        Ok(Scattered {
            points: points.to_vec(),
            values: values.to_vec(),
            lo,
            span,
            u,
            tri,
            hull,
        })
    }

    /// The points' range on input `a` (0 or 1).
    pub fn range(&self, a: usize) -> (f64, f64) {
        let a = a.min(1);
        (self.lo[a], self.lo[a] + self.span[a])
    }

    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.tri.len()
    }

    fn scaled(&self, k: [f64; 2]) -> [f64; 2] {
        std::array::from_fn(|a| (k[a] - self.lo[a]) / self.span[a])
    }

    /// Barycentric weights (λ0, λ1, λ2) of scaled `u` in triangle `t`.
    fn bary(&self, t: &Tri, u: [f64; 2]) -> [f64; 3] {
        let a = self.u[t.i[0]];
        let (dx, dy) = (u[0] - a[0], u[1] - a[1]);
        let l1 = t.inv[0][0] * dx + t.inv[0][1] * dy;
        let l2 = t.inv[1][0] * dx + t.inv[1][1] * dy;
        [1.0 - l1 - l2, l1, l2]
    }

    fn tri_value(&self, t: &Tri, l: [f64; 3]) -> f64 {
        let v = |k: usize| self.values[t.i[k]];
        v(0) + l[1] * (v(1) - v(0)) + l[2] * (v(2) - v(0))
    }

    /// Hull edge `e`'s nearest point to scaled `u`: (fraction along the edge unclamped,
    /// squared distance to the clamped point).
    fn edge_foot(&self, e: (usize, usize), u: [f64; 2]) -> (f64, f64) {
        let (a, b) = (self.u[e.0], self.u[e.1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let dd = d[0] * d[0] + d[1] * d[1];
        let t = ((u[0] - a[0]) * d[0] + (u[1] - a[1]) * d[1]) / dd;
        let tc = t.clamp(0.0, 1.0);
        let (px, py) = (a[0] + tc * d[0] - u[0], a[1] + tc * d[1] - u[1]);
        (t, px * px + py * py)
    }

    /// The outside piece of hull edge `e` with foot fraction `t`: value along the edge,
    /// gradient along it inside the edge's span (zero where the foot is an end, and the
    /// mean of both at an end within [`FACE_SNAP`]).
    fn edge_piece(&self, e: (usize, usize), t: f64) -> Vec<Piece> {
        let (va, vb) = (self.values[e.0], self.values[e.1]);
        let tc = t.clamp(0.0, 1.0);
        let value = va + tc * (vb - va);
        let (a, b) = (self.u[e.0], self.u[e.1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let dd = d[0] * d[0] + d[1] * d[1];
        let along: [f64; 2] = std::array::from_fn(|k| (vb - va) * d[k] / dd / self.span[k]);
        let elen = dd.sqrt();
        let mut out = Vec::new();
        if t > -FACE_SNAP / elen && t < 1.0 + FACE_SNAP / elen {
            out.push((value, along));
        }
        if t <= FACE_SNAP / elen || t >= 1.0 - FACE_SNAP / elen {
            out.push((value, [0.0; 2]));
        }
        out
    }

    /// Every piece whose closure holds `k`: the first is the one whose value is returned.
    fn pieces(&self, k: [f64; 2]) -> Vec<Piece> {
        let u = self.scaled(k);
        let mut out: Vec<Piece> = Vec::new();
        let mut inside = false;
        for t in &self.tri {
            let l = self.bary(t, u);
            let m = l[0].min(l[1]).min(l[2]);
            if m >= -FACE_SNAP {
                inside = true;
                out.push((self.tri_value(t, l), t.grad));
            }
        }
        // the nearest hull edge (and any other as near, to FACE_SNAP)
        let feet: Vec<(usize, f64, f64)> = self
            .hull
            .iter()
            .enumerate()
            .map(|(j, &e)| {
                let (t, d2) = self.edge_foot(e, u);
                (j, t, d2)
            })
            .collect();
        let dmin = feet.iter().map(|f| f.2).fold(f64::INFINITY, f64::min);
        if inside && dmin.sqrt() > FACE_SNAP {
            return out;
        }
        let tol = dmin.sqrt() + FACE_SNAP;
        for &(j, t, d2) in &feet {
            if d2.sqrt() <= tol {
                out.extend(self.edge_piece(self.hull[j], t));
            }
        }
        out
    }

    /// The value at `k` (x, y).
    pub fn lookup(&self, k: [f64; 2]) -> f64 {
        if k.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        let u = self.scaled(k);
        let mut best: Option<(f64, f64)> = None;
        for t in &self.tri {
            let l = self.bary(t, u);
            let m = l[0].min(l[1]).min(l[2]);
            if m >= 0.0 {
                return self.tri_value(t, l);
            }
            if m >= -FACE_SNAP && best.is_none() {
                best = Some((self.tri_value(t, l), m));
            }
        }
        if let Some((v, _)) = best {
            return v;
        }
        let mut near = (f64::INFINITY, 0.0);
        for &e in &self.hull {
            let (t, d2) = self.edge_foot(e, u);
            if d2 < near.0 {
                let (va, vb) = (self.values[e.0], self.values[e.1]);
                near = (d2, va + t.clamp(0.0, 1.0) * (vb - va));
            }
        }
        near.1
    }

    /// The value, its gradient (the mean over the pieces meeting at `k`), and for each
    /// input whether the gradient jumps there (a kink).
    pub fn lookup_grad(&self, k: [f64; 2]) -> (f64, [f64; 2], [bool; 2]) {
        let v = self.lookup(k);
        if v.is_nan() {
            return (v, [0.0; 2], [false; 2]);
        }
        let p = self.pieces(k);
        if p.is_empty() {
            return (v, [0.0; 2], [false; 2]);
        }
        let n = p.len() as f64;
        let g = std::array::from_fn(|a| p.iter().map(|q| q.1[a]).sum::<f64>() / n);
        // a jump: pieces whose gradients differ in this input (beyond rounding)
        let kink = std::array::from_fn(|a| {
            let (lo, hi) = p
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| {
                    (l.min(q.1[a]), h.max(q.1[a]))
                });
            hi - lo > 1e-12 * (hi.abs().max(lo.abs()).max(1e-300))
        });
        (v, g, kink)
    }

    /// [`Scattered::lookup`] on any [`Scalar`], with [`Scattered::lookup_grad`]'s
    /// derivative; inputs moving across a fold are marked as a kink.
    pub fn lookup_s<S: Scalar>(&self, keys: &[S]) -> S {
        let k = [
            keys.first().map(|x| x.re()).unwrap_or(0.0),
            keys.get(1).map(|x| x.re()).unwrap_or(0.0),
        ];
        if !S::TANGENT || keys.len() < 2 {
            return S::cst(self.lookup(k));
        }
        let (v, g, kink) = self.lookup_grad(k);
        for (key, kk) in keys.iter().zip(kink) {
            if kk {
                // no one-sided rule for a triangulation's edge: differenced like a jump
                // (crate::dual::OneSided)
                key.mark_jump();
            }
        }
        S::chain_n(v, &g, &keys[..2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rounding of barycentric weights on values of order 1.
    const ROUNDING: f64 = 1e-13;

    fn square_with_centre() -> Scattered {
        // f = 1 + 2x − 3y on the unit square's corners and its centre
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        let v: Vec<f64> = p.iter().map(|q| 1.0 + 2.0 * q[0] - 3.0 * q[1]).collect();
        Scattered::new(&p, &v).unwrap()
    }

    #[test]
    fn reproduces_a_linear_function_inside_and_holds_the_hull_outside() {
        let s = square_with_centre();
        assert_eq!(s.triangles(), 4);
        for k in [[0.2, 0.7], [0.9, 0.1], [0.5, 0.5], [1.0, 0.3]] {
            let want = 1.0 + 2.0 * k[0] - 3.0 * k[1];
            assert!((s.lookup(k) - want).abs() < ROUNDING, "{k:?}");
            // the plane's gradient off the hull (on a shared vertex too: one plane)
            if k[0] < 1.0 {
                let (_, g, kink) = s.lookup_grad(k);
                assert!((g[0] - 2.0).abs() < ROUNDING && (g[1] + 3.0).abs() < ROUNDING);
                assert_eq!(kink, [false, false]);
            }
        }
        // outside: the nearest hull point's value; beyond x = 1 at y = 0.3, the point
        // (1, 0.3), gradient along the edge only
        let (v, g, kink) = s.lookup_grad([1.5, 0.3]);
        assert!((v - (1.0 + 2.0 - 0.9)).abs() < ROUNDING);
        assert!(g[0].abs() < ROUNDING && (g[1] + 3.0).abs() < ROUNDING);
        assert_eq!(kink, [false, false]);
        // beyond a corner: the corner's value, flat
        let (v, g, _) = s.lookup_grad([2.0, -1.0]);
        assert!((v - 3.0).abs() < ROUNDING && g == [0.0, 0.0]);
        // on the hull: the mean of the inside and outside gradients, x marked
        let (_, g, kink) = s.lookup_grad([1.0, 0.3]);
        assert!((g[0] - 1.0).abs() < ROUNDING && kink == [true, false]);
    }

    /// The dual-number derivative is the piece's gradient (central differences agree to
    /// their truncation, 1e-9 at h = 1e-6 on a piecewise-linear function away from folds);
    /// inside a triangle no kink, on a shared edge with a fold both inputs marked.
    #[test]
    fn dual_derivatives_and_kinks() {
        use crate::dual::{Dual, LANES, take_kinks};
        const FD_AGREEMENT: f64 = 1e-9;
        // f = x² + y² on the square's corners and centre: the four triangles' planes differ
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        let v: Vec<f64> = p.iter().map(|q| q[0] * q[0] + q[1] * q[1]).collect();
        let s = Scattered::new(&p, &v).unwrap();
        let _ = take_kinks();
        let (x, y) = (0.3, 0.6);
        let r: Dual<LANES> = s.lookup_s(&[Dual::var(x, 0), Dual::var(y, 1)]);
        assert_eq!(r.v.to_bits(), s.lookup([x, y]).to_bits());
        let h = 1e-6;
        let dx = (s.lookup([x + h, y]) - s.lookup([x - h, y])) / (2.0 * h);
        let dy = (s.lookup([x, y + h]) - s.lookup([x, y - h])) / (2.0 * h);
        assert!((r.d[0] - dx).abs() < FD_AGREEMENT && (r.d[1] - dy).abs() < FD_AGREEMENT);
        assert_eq!(take_kinks(), 0);
        // (0.25, 0.25) is on the edge from the centre to (0, 0), between the bottom and
        // left triangles: the mean of their gradients, both lanes marked
        let r: Dual<LANES> = s.lookup_s(&[Dual::var(0.25, 0), Dual::var(0.25, 1)]);
        let dx = (s.lookup([0.25 + h, 0.25]) - s.lookup([0.25 - h, 0.25])) / (2.0 * h);
        assert!((r.d[0] - dx).abs() < FD_AGREEMENT, "{} vs {dx}", r.d[0]);
        assert_eq!(take_kinks(), 0b11);
        // through the JSBSim-side element: <table> with <scatteredData>
        let xml = "<table><independentVar lookup=\"row\">a</independentVar><independentVar lookup=\"column\">b</independentVar><scatteredData>\n0 0 0\n1 0 1\n1 1 2\n0 1 1\n0.5 0.5 0.5\n</scatteredData></table>";
        let n = crate::model::xml::parse_str(xml, std::path::Path::new("t.xml")).unwrap();
        let t = crate::model::table::Table::parse(&n).unwrap();
        assert_eq!(t.dims(), 2);
        assert!((t.lookup(&[0.5, 0.5]) - 0.5).abs() < ROUNDING);
        let bad = xml.replace("0.5 0.5 0.5", "0.5 0.5");
        let n = crate::model::xml::parse_str(&bad, std::path::Path::new("t.xml")).unwrap();
        let e = crate::model::table::Table::parse(&n).unwrap_err();
        assert!(
            e.message.contains("expected 3") && e.location.line == 6,
            "{e:?}"
        );
    }

    #[test]
    fn degenerate_points_are_refused() {
        let e = Scattered::new(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], &[0.0; 3]).unwrap_err();
        assert!(e.contains("one line"), "{e}");
        let e = Scattered::new(&[[0.0, 1.0], [1.0, 1.0], [2.0, 1.0]], &[0.0; 3]).unwrap_err();
        assert!(e.contains("same input 2"), "{e}");
        assert!(Scattered::new(&[[0.0, 0.0], [1.0, 1.0]], &[0.0; 2]).is_err());
    }
}
