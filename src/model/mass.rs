//! Mass, CG and inertia, as FGMassBalance computes them.
//!
//! Weight = empty + point masses + tank contents. CG = weight-weighted mean of
//! the empty CG, point mass and tank locations (structural frame, inches).
//! Inertia (JSBSim's body-axis matrix, slug·ft²) is the sum of the XML
//! `ixx..iyz` matrix, the parallel-axis term of the empty mass at the empty CG,
//! for each point mass its parallel-axis term and its own matrix, and for each
//! tank its parallel-axis term and its "shrinking snowball" sphere inertia, all
//! about the total CG. JSBSim's matrix is the textbook tensor
//! [[Ixx, −Ixy, −Ixz], ...] with `<ixz>` entering as +ixz by default
//! (`negated_crossproduct_inertia` true), so textbook Ixz = −`<ixz>`.

use super::units::{child_in, child_num, triplet};
use super::xml::Node;
use crate::error::ModelError;

/// 3×3 matrix.
pub type M3 = [[f64; 3]; 3];

/// A point mass or a tank.
#[derive(Debug, Clone, PartialEq)]
pub struct Lump {
    /// Weight, lbs.
    pub weight_lbs: f64,
    /// Location, structural frame, inches.
    pub loc_in: [f64; 3],
    /// Own inertia, slug·ft² (body axes).
    pub own: M3,
    /// For tanks: radius (in) and inertia factor; the own inertia is
    /// recomputed from the contents.
    pub tank: Option<(f64, f64)>,
}

/// The mass model.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    /// Empty weight, lbs.
    pub empty_lbs: f64,
    /// Empty CG, structural inches.
    pub empty_cg_in: [f64; 3],
    /// Base inertia matrix (JSBSim form), slug·ft².
    pub base_j: M3,
    /// Point masses.
    pub points: Vec<Lump>,
    /// Tanks.
    pub tanks: Vec<Lump>,
}

/// Slugs per pound-mass (JSBSim's lbtoslug = 1/32.174049).
pub const LB_TO_SLUG: f64 = 1.0 / 32.174_049;

fn inertia_matrix(node: &Node) -> Result<M3, ModelError> {
    let g =
        |n: &str| -> Result<f64, ModelError> { Ok(child_in(node, n, "SLUG*FT2")?.unwrap_or(0.0)) };
    let (ixx, iyy, izz, ixy, ixz, iyz) = (
        g("ixx")?,
        g("iyy")?,
        g("izz")?,
        g("ixy")?,
        g("ixz")?,
        g("iyz")?,
    );
    Ok(
        if node.attr("negated_crossproduct_inertia") == Some("false") {
            [[ixx, ixy, -ixz], [ixy, iyy, iyz], [-ixz, iyz, izz]]
        } else {
            [[ixx, -ixy, ixz], [-ixy, iyy, -iyz], [ixz, -iyz, izz]]
        },
    )
}

/// Whether a symmetric 3×3 inertia tensor is positive definite (Sylvester's
/// criterion: every leading principal minor positive), with a relative tolerance of
/// 1e-12 so that the rounding of a valid tensor does not trip it.
pub fn positive_definite(j: &M3) -> bool {
    let scale = j[0][0].abs().max(j[1][1].abs()).max(j[2][2].abs());
    let m1 = j[0][0];
    let m2 = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let m3 = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    let tol = 1e-12;
    scale.is_finite()
        && m1 > tol * scale
        && m2 > tol * scale * scale
        && m3 > tol * scale * scale * scale
}

/// JSBSim's StructuralToBody, feet: r relative to the CG, x fwd, y right, z down.
pub fn structural_to_body(r_in: [f64; 3], cg_in: [f64; 3]) -> [f64; 3] {
    [
        (cg_in[0] - r_in[0]) / 12.0,
        (r_in[1] - cg_in[1]) / 12.0,
        (cg_in[2] - r_in[2]) / 12.0,
    ]
}

fn parallel_axis(mass_slug: f64, r_in: [f64; 3], cg_in: [f64; 3]) -> M3 {
    let v = structural_to_body(r_in, cg_in);
    let s = [mass_slug * v[0], mass_slug * v[1], mass_slug * v[2]];
    let (xx, yy, zz) = (s[0] * v[0], s[1] * v[1], s[2] * v[2]);
    let (xy, xz, yz) = (-s[0] * v[1], -s[0] * v[2], -s[1] * v[2]);
    [[yy + zz, xy, xz], [xy, xx + zz, yz], [xz, yz, xx + yy]]
}

fn add(a: &mut M3, b: &M3) {
    for i in 0..3 {
        for j in 0..3 {
            a[i][j] += b[i][j];
        }
    }
}

impl MassModel {
    /// Read `<mass_balance>`.
    pub fn load(node: &Node) -> Result<MassModel, ModelError> {
        let base_j = inertia_matrix(node)?;
        let empty_lbs = child_in(node, "emptywt", "LBS")?.unwrap_or(0.0);
        let mut empty_cg_in = [0.0; 3];
        for l in node.children_named("location") {
            if l.attr("name") == Some("CG") {
                empty_cg_in = triplet(l, "IN")?;
            }
        }
        let mut points = Vec::new();
        for p in node.children_named("pointmass") {
            let w = child_in(p, "weight", "LBS")?
                .ok_or_else(|| p.error("<pointmass> needs a <weight>"))?;
            let loc = p
                .child("location")
                .ok_or_else(|| p.error("<pointmass> has no <location>"))?;
            let loc_in = triplet(loc, "IN")?;
            let m = w * LB_TO_SLUG;
            let own = if let Some(f) = p.child("form") {
                let r = child_in(f, "radius", "FT")?.unwrap_or(0.0);
                let len = child_in(f, "length", "FT")?.unwrap_or(0.0);
                let (a, t) = match f.attr("shape").unwrap_or("") {
                    "tube" => (m * r * r, m / 12.0 * (6.0 * r * r + len * len)),
                    "cylinder" => (0.5 * m * r * r, m / 12.0 * (3.0 * r * r + len * len)),
                    "sphere" => (2.0 * m * r * r / 3.0, 2.0 * m * r * r / 3.0),
                    "ball" => (2.0 * m * r * r / 5.0, 2.0 * m * r * r / 5.0),
                    _ => (0.0, 0.0),
                };
                [[a, 0.0, 0.0], [0.0, t, 0.0], [0.0, 0.0, t]]
            } else {
                inertia_matrix(p)?
            };
            points.push(Lump {
                weight_lbs: w,
                loc_in,
                own,
                tank: None,
            });
        }
        Ok(MassModel {
            empty_lbs,
            empty_cg_in,
            base_j,
            points,
            tanks: Vec::new(),
        })
    }

    /// Read a `<tank>` of `<propulsion>`.
    pub fn add_tank(&mut self, t: &Node) -> Result<(), ModelError> {
        let loc_in = match t.child("location") {
            Some(l) => triplet(l, "IN")?,
            None => [0.0; 3],
        };
        let capacity = child_in(t, "capacity", "LBS")?.unwrap_or(0.0);
        let mut contents = child_in(t, "contents", "LBS")?.unwrap_or(0.0);
        if capacity <= 0.0 {
            contents = 0.0;
        }
        let radius = child_in(t, "radius", "IN")?.unwrap_or(0.0);
        let factor = child_num(t, "inertia_factor")?.unwrap_or(1.0);
        self.tanks.push(Lump {
            weight_lbs: contents,
            loc_in,
            own: [[0.0; 3]; 3],
            tank: Some((radius, factor)),
        });
        Ok(())
    }

    /// Total weight (lbs), CG (structural inches) and JSBSim inertia matrix
    /// about the CG (slug·ft²).
    pub fn totals(&self) -> (f64, [f64; 3], M3) {
        let all = self.points.iter().chain(self.tanks.iter());
        let mut w = self.empty_lbs;
        let mut mom = [
            self.empty_lbs * self.empty_cg_in[0],
            self.empty_lbs * self.empty_cg_in[1],
            self.empty_lbs * self.empty_cg_in[2],
        ];
        for l in all.clone() {
            w += l.weight_lbs;
            for (k, m) in mom.iter_mut().enumerate() {
                *m += l.weight_lbs * l.loc_in[k];
            }
        }
        let cg = if w > 0.0 {
            [mom[0] / w, mom[1] / w, mom[2] / w]
        } else {
            self.empty_cg_in
        };
        let mut j = self.base_j;
        add(
            &mut j,
            &parallel_axis(self.empty_lbs * LB_TO_SLUG, self.empty_cg_in, cg),
        );
        for l in all {
            let m = l.weight_lbs * LB_TO_SLUG;
            add(&mut j, &parallel_axis(m, l.loc_in, cg));
            if let Some((r, f)) = l.tank {
                if r > 0.0 {
                    let i = m * f * 0.4 * r * r / 144.0;
                    add(&mut j, &[[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]]);
                }
            } else {
                add(&mut j, &l.own);
            }
        }
        (w, cg, j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::xml::parse_str;
    use std::path::Path;
    /// Hand arithmetic below is exact to rounding.
    const TOL: f64 = 1e-9;

    #[test]
    fn point_mass_parallel_axis() {
        // Empty: 1000 lb at x=100 in, no base inertia. Point mass 200 lb at x=160, z=12 in.
        // CG x = (1000*100 + 200*160)/1200 = 110 in; z = 200*12/1200 = 2 in.
        // Empty mass offset: dx = 10 in fwd of... body r = ((110-100)/12, 0, (2-0)/12) ft.
        // Iyy = m_e (dx² + dz²) + m_p (dx_p² + dz_p²), m in slugs:
        //   empty: (1000/32.174049) * ((10/12)² + (2/12)²)
        //   point: (200/32.174049) * ((50/12)² + (10/12)²)
        let n = parse_str(
            "<mass_balance><emptywt unit='LBS'>1000</emptywt><location name='CG' unit='IN'><x>100</x><y>0</y><z>0</z></location>\
             <pointmass name='p'><weight unit='LBS'>200</weight><location unit='IN'><x>160</x><y>0</y><z>12</z></location></pointmass></mass_balance>",
            Path::new("t.xml"),
        )
        .unwrap();
        let m = MassModel::load(&n).unwrap();
        let (w, cg, j) = m.totals();
        assert!((w - 1200.0).abs() < TOL);
        assert!((cg[0] - 110.0).abs() < TOL && (cg[2] - 2.0).abs() < TOL);
        let iyy = 1000.0 / 32.174049 * ((10.0f64 / 12.0).powi(2) + (2.0f64 / 12.0).powi(2))
            + 200.0 / 32.174049 * ((50.0f64 / 12.0).powi(2) + (10.0f64 / 12.0).powi(2));
        assert!((j[1][1] - iyy).abs() < TOL * iyy);
        // Ixz product: JSBSim matrix element (1,3) = -Σ m x z with body x = (cg-x)/12, z = (cg-z)/12:
        // empty: x=10/12, z=2/12 -> -m_e*(10/12)(2/12); point: x=-50/12, z=-10/12 -> -m_p*(50/12)(10/12)
        let j13 = -(1000.0 / 32.174049) * (10.0 / 12.0) * (2.0 / 12.0)
            - (200.0 / 32.174049) * (50.0 / 12.0) * (10.0 / 12.0);
        assert!((j[0][2] - j13).abs() < TOL * j13.abs());
    }

    #[test]
    fn negated_crossproduct_flag() {
        let a = parse_str(
            "<mass_balance><ixz>5</ixz></mass_balance>",
            Path::new("t.xml"),
        )
        .unwrap();
        let b = parse_str(
            "<mass_balance negated_crossproduct_inertia='false'><ixz>5</ixz></mass_balance>",
            Path::new("t.xml"),
        )
        .unwrap();
        assert!((MassModel::load(&a).unwrap().base_j[0][2] - 5.0).abs() < TOL);
        assert!((MassModel::load(&b).unwrap().base_j[0][2] + 5.0).abs() < TOL);
    }
}
