//! Mode tracking across a grid: names carried from point to point by eigenvector
//! similarity, so that they do not swap between neighbours.
//!
//! At each point the classifier ([`crate::modes::analyse`]) names the modes on its own.
//! Tracking then starts at the most confidently classified point of each connected
//! region of trimmed points (4-neighbours) and walks the region breadth first. A mode at
//! a new point takes the name of the mode it matches at the neighbour it was reached
//! from, where the match is the one-to-one pairing (greedy, best first) that maximises
//! `MAC × 1/(1 + d)`: the modal assurance criterion of the scaled complex eigenvectors
//! times the continuity of the eigenvalues, `d = |λ₁ − λ₂| / max(|λ₁|, |λ₂|)`. Only modes
//! of the same kind (both oscillatory or both real) can match, so a change of the
//! classical picture (roll and spiral merging into a roll-spiral oscillation, a short
//! period or phugoid splitting into real roots) is never bridged: there the classifier's
//! non-classical name stands. A pairing weaker than [`MAC_MIN`] or with `d` above
//! [`D_MAX`] also leaves the classifier's name.

use crate::modes::{AMBIGUOUS, Mode, ModeName};
use std::collections::VecDeque;

/// Smallest modal assurance criterion that counts as the same mode.
pub const MAC_MIN: f64 = 0.6;
/// Largest relative eigenvalue distance that counts as the same mode.
pub const D_MAX: f64 = 1.0;

/// Modal assurance criterion |aᴴb|² / (aᴴa · bᴴb) of two complex vectors [re, im].
/// 1 for parallel vectors (any complex scale), 0 for orthogonal ones.
pub fn mac(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    if a.len() != b.len() || a.is_empty() {
        return 0.0;
    }
    // aᴴ b = Σ conj(a_i) b_i
    let (mut re, mut im, mut na, mut nb) = (0.0, 0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        re += x[0] * y[0] + x[1] * y[1];
        im += x[0] * y[1] - x[1] * y[0];
        na += x[0] * x[0] + x[1] * x[1];
        nb += y[0] * y[0] + y[1] * y[1];
    }
    let d = na * nb;
    if d > 0.0 && d.is_finite() {
        ((re * re + im * im) / d).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Relative distance of two eigenvalues (reported with im ≥ 0).
pub fn eigen_distance(a: &Mode, b: &Mode) -> f64 {
    let dr = a.eigenvalue[0] - b.eigenvalue[0];
    let di = a.eigenvalue[1] - b.eigenvalue[1];
    let scale = a.wn_rad_s.max(b.wn_rad_s).max(1e-12);
    (dr * dr + di * di).sqrt() / scale
}

/// The match score of two modes (0 when they cannot be the same mode).
pub fn score(a: &Mode, b: &Mode) -> f64 {
    if a.is_oscillatory() != b.is_oscillatory() {
        return 0.0;
    }
    let m = mac(&a.vector, &b.vector);
    let d = eigen_distance(a, b);
    if m < MAC_MIN || d > D_MAX || !d.is_finite() {
        return 0.0;
    }
    m / (1.0 + d)
}

/// One-to-one pairing of `new` modes with `old` modes, best score first:
/// `result[i] = Some((j, score))` pairs new mode i with old mode j.
pub fn pair(new: &[Mode], old: &[Mode]) -> Vec<Option<(usize, f64)>> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, a) in new.iter().enumerate() {
        for (j, b) in old.iter().enumerate() {
            let s = score(a, b);
            if s > 0.0 {
                cand.push((s, i, j));
            }
        }
    }
    // Deterministic: by score, then by indices.
    cand.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut out = vec![None; new.len()];
    let mut used = vec![false; old.len()];
    for (s, i, j) in cand {
        if out[i].is_none() && !used[j] {
            out[i] = Some((j, s));
            used[j] = true;
        }
    }
    out
}

/// Whether a name is one tracking carries (a classical or non-classical mode name).
fn carried(name: ModeName) -> bool {
    name != ModeName::Unassigned
}

/// What tracking did over a grid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrackSummary {
    /// Points where tracking started (one per connected region of trimmed points).
    pub seeds: Vec<usize>,
    /// Number of modes whose classifier name tracking changed.
    pub renamed: usize,
}

/// Rename the modes of every trimmed point (`points[k] = Some(modes)`, row-major over
/// `n_rows × n_cols`) so that names follow the eigenvectors from point to point.
/// Renamed modes say so in their `reason`; their confidence becomes the match score
/// times the confidence of the mode they were matched to.
pub fn track(n_rows: usize, n_cols: usize, points: &mut [Option<Vec<Mode>>]) -> TrackSummary {
    let n = n_rows * n_cols;
    let mut summary = TrackSummary::default();
    if points.len() != n {
        return summary;
    }
    let mut visited = vec![false; n];
    loop {
        // The seed: the unvisited trimmed point with the highest total confidence.
        let seed = (0..n)
            .filter(|&k| !visited[k])
            .filter_map(|k| {
                points[k]
                    .as_ref()
                    .map(|m| (k, m.iter().map(|x| x.confidence).sum::<f64>()))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let Some((seed, _)) = seed else { break };
        summary.seeds.push(seed);
        visited[seed] = true;
        let mut queue = VecDeque::from([seed]);
        while let Some(k) = queue.pop_front() {
            let (r, c) = (k / n_cols, k % n_cols);
            let mut next = Vec::with_capacity(4);
            if r > 0 {
                next.push(k - n_cols);
            }
            if r + 1 < n_rows {
                next.push(k + n_cols);
            }
            if c > 0 {
                next.push(k - 1);
            }
            if c + 1 < n_cols {
                next.push(k + 1);
            }
            let fresh: Vec<usize> = next
                .into_iter()
                .filter(|&q| !visited[q] && points[q].is_some())
                .collect();
            if fresh.is_empty() {
                continue;
            }
            // the parent's modes lent out (not copied) to its new neighbours, then put back
            let Some(parent) = points[k].take() else {
                continue;
            };
            for q in fresh {
                visited[q] = true;
                if let Some(modes) = points[q].as_mut() {
                    summary.renamed += carry(&parent, modes);
                }
                queue.push_back(q);
            }
            points[k] = Some(parent);
        }
    }
    summary
}

/// Carry names from `parent` to `modes`; returns how many names changed.
fn carry(parent: &[Mode], modes: &mut [Mode]) -> usize {
    let pairs = pair(modes, parent);
    let original: Vec<ModeName> = modes.iter().map(|m| m.name).collect();
    let mut renamed = 0;
    let mut taken: Vec<Option<ModeName>> = vec![None; modes.len()];
    for (i, p) in pairs.iter().enumerate() {
        if let Some((j, s)) = *p {
            let old = &parent[j];
            if carried(old.name) {
                taken[i] = Some(old.name);
                if old.name != modes[i].name {
                    let conf = (s * old.confidence).clamp(0.0, 1.0);
                    let reason = format!(
                        "named {} by tracking (MAC·continuity {:.3} with the neighbour's {}); the classifier alone said {} ({})",
                        old.name, s, old.name, modes[i].name, modes[i].reason
                    );
                    modes[i].name = old.name;
                    modes[i].confidence = conf;
                    modes[i].ambiguous = conf < AMBIGUOUS;
                    modes[i].reason = reason;
                    renamed += 1;
                }
            }
        }
    }
    // Unmatched modes keep the classifier's name unless a matched mode now holds it; then
    // they take a name that a renamed mode gave up, or become unassigned.
    for i in 0..modes.len() {
        if taken[i].is_some() || !carried(modes[i].name) {
            continue;
        }
        let name = modes[i].name;
        let clash = taken
            .iter()
            .enumerate()
            .any(|(k, t)| k != i && *t == Some(name));
        if !clash {
            taken[i] = Some(name);
            continue;
        }
        let freed = original
            .iter()
            .enumerate()
            .filter(|(k, o)| taken[*k] != Some(**o) && carried(**o) && !taken.contains(&Some(**o)))
            .map(|(_, o)| *o)
            .next();
        let reason = format!(
            "the classifier's name {name} was carried to another mode by tracking; {}",
            modes[i].reason
        );
        match freed {
            Some(f) => {
                modes[i].name = f;
                taken[i] = Some(f);
            }
            None => {
                modes[i].name = ModeName::Unassigned;
                modes[i].ambiguous = true;
            }
        }
        modes[i].reason = reason;
        renamed += 1;
    }
    renamed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mode with a given root, eigenvector (real, CONTENT order) and name.
    fn mode(name: &str, re: f64, im: f64, v: [f64; 8], conf: f64) -> Mode {
        let wn = re.hypot(im);
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        Mode {
            name: ModeName::parse(name).expect("a mode name"),
            eigenvalue: [re, im],
            wn_rad_s: wn,
            zeta: -re / wn,
            damped_freq_rad_s: (im > 0.0).then_some(im),
            period_s: None,
            time_constant_s: None,
            t_half_s: None,
            t_double_s: None,
            cycles_to_half: None,
            confidence: conf,
            ambiguous: conf < AMBIGUOUS,
            longitudinal_fraction: 0.0,
            content: v,
            reason: "synthetic".into(),
            vector: v.iter().map(|x| [x / n, 0.0]).collect(),
        }
    }

    const ROLL_V: [f64; 8] = [0.0, 0.05, 0.0, 1.0, 0.0, 0.1, 0.8, 0.0];
    const SPIRAL_V: [f64; 8] = [0.0, 0.02, 0.0, 0.05, 0.0, 0.6, 1.0, 0.0];

    #[test]
    fn mac_is_phase_invariant_and_bounded() {
        let a = [[1.0, 0.0], [0.0, 2.0]];
        // a times the complex scale (0.3 + 0.4i)
        let b = [[0.3, 0.4], [-0.8, 0.6]];
        assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
        let c = [[0.0, 0.0], [0.0, 0.0]];
        assert!(mac(&a, &c).abs() < f64::MIN_POSITIVE);
        let d = [[2.0, 0.0], [0.0, -1.0]];
        // orthogonal in the complex inner product: conj(1)*2 + conj(2i)*(-i) = 2 - 2 = 0
        assert!(mac(&a, &d) < 1e-15);
    }

    #[test]
    fn real_and_oscillatory_never_match() {
        let a = mode("roll", -1.0, 0.0, ROLL_V, 0.9);
        let b = mode("roll_spiral", -1.0, 0.1, ROLL_V, 0.9);
        assert!(score(&a, &b).abs() < f64::MIN_POSITIVE);
    }

    /// Roll and spiral roots whose magnitudes cross along a row while their eigenvectors
    /// stay apart: the per-point classifier (by magnitude) would swap the names half way;
    /// tracking keeps each name on its eigenvector.
    #[test]
    fn crossing_real_roots_keep_their_names() {
        let n = 11;
        let mut pts: Vec<Option<Vec<Mode>>> = (0..n)
            .map(|k| {
                let t = k as f64 / (n - 1) as f64;
                let l_roll = -(0.5 - 0.4 * t); // -0.5 .. -0.1
                let l_spiral = -(0.1 + 0.45 * t); // -0.1 .. -0.55
                // classifier by magnitude: the faster one is "roll"
                let (n_roll, n_spiral) = if l_roll.abs() >= l_spiral.abs() {
                    ("roll", "spiral")
                } else {
                    ("spiral", "roll")
                };
                let conf = if k == 0 { 0.99 } else { 0.7 };
                Some(vec![
                    mode(n_roll, l_roll, 0.0, ROLL_V, conf),
                    mode(n_spiral, l_spiral, 0.0, SPIRAL_V, conf),
                ])
            })
            .collect();
        // the untracked names do swap
        assert_eq!(pts[n - 1].as_ref().unwrap()[0].name, "spiral");
        let s = track(1, n, &mut pts);
        assert_eq!(s.seeds, vec![0]);
        for p in &pts {
            let m = p.as_ref().unwrap();
            assert_eq!(m[0].name, "roll");
            assert_eq!(m[1].name, "spiral");
        }
        assert!(s.renamed > 0);
    }

    /// Two oscillatory modes that approach in frequency on a 2-D grid keep their names
    /// between every pair of neighbours.
    #[test]
    fn approaching_pairs_do_not_swap_on_a_grid() {
        let (rows, cols) = (6, 7);
        let sp_v = [0.05, 0.0, 1.0, 0.0, 0.6, 0.0, 0.0, 0.3];
        let ph_v = [1.0, 0.0, 0.05, 0.0, 0.01, 0.0, 0.0, 0.9];
        let mut pts: Vec<Option<Vec<Mode>>> = (0..rows * cols)
            .map(|k| {
                let (r, c) = (k / cols, k % cols);
                let w_sp = 1.2 - 0.12 * (r + c) as f64; // 1.2 .. -0.24 -> clamp
                let w_sp = w_sp.max(0.35);
                let w_ph = 0.2 + 0.03 * (r + c) as f64; // 0.2 .. 0.53
                let (a, b) = if w_sp >= w_ph {
                    ("short_period", "phugoid")
                } else {
                    ("phugoid", "short_period")
                };
                Some(vec![
                    mode(a, -0.3 * w_sp, w_sp, sp_v, if k == 0 { 0.95 } else { 0.8 }),
                    mode(b, -0.05 * w_ph, w_ph, ph_v, 0.8),
                ])
            })
            .collect();
        // one point untrimmed: a hole the walk goes around
        pts[cols + 1] = None;
        track(rows, cols, &mut pts);
        for p in pts.iter().flatten() {
            assert_eq!(p[0].name, "short_period");
            assert_eq!(p[1].name, "phugoid");
        }
    }

    /// Where roll and spiral merge into an oscillation the classifier's roll_spiral stands,
    /// and the classical names come back where the roots split again.
    #[test]
    fn a_change_of_regime_is_not_bridged() {
        let rs_v = [0.0, 0.02, 0.0, 0.7, 0.0, 0.3, 1.0, 0.0];
        let mut pts: Vec<Option<Vec<Mode>>> = (0..5)
            .map(|k| {
                if k == 2 {
                    Some(vec![mode("roll_spiral", -0.2, 0.1, rs_v, 0.8)])
                } else {
                    Some(vec![
                        mode("roll", -0.6, 0.0, ROLL_V, 0.9),
                        mode("spiral", -0.02, 0.0, SPIRAL_V, 0.9),
                    ])
                }
            })
            .collect();
        track(1, 5, &mut pts);
        assert_eq!(pts[2].as_ref().unwrap()[0].name, "roll_spiral");
        for k in [0, 1, 3, 4] {
            let m = pts[k].as_ref().unwrap();
            assert_eq!((m[0].name.as_str(), m[1].name.as_str()), ("roll", "spiral"));
        }
    }

    #[test]
    fn duplicate_names_are_resolved() {
        // parent: roll (ROLL_V), spiral (SPIRAL_V); child: the roll-like mode is matched, the
        // other has a vector matching nothing but the classifier called it "roll" too.
        let parent = vec![
            mode("roll", -0.6, 0.0, ROLL_V, 0.9),
            mode("spiral", -0.02, 0.0, SPIRAL_V, 0.9),
        ];
        let odd = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut child = vec![
            mode("spiral", -0.55, 0.0, ROLL_V, 0.7),
            mode("roll", -0.03, 0.0, odd, 0.7),
        ];
        carry(&parent, &mut child);
        assert_eq!(child[0].name, "roll");
        assert_eq!(child[1].name, "spiral");
    }
}
