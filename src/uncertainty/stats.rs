//! Statistics for the uncertainty study: the standard normal (statrs), Wilson score
//! intervals, Spearman rank correlation and first-order variance-based (Sobol) indices.

use statrs::distribution::{ContinuousCDF, Normal};

fn std_normal() -> Normal {
    // mean 0, sd 1 is always a valid normal
    Normal::standard()
}

/// Φ(x), the standard normal CDF.
pub fn normal_cdf(x: f64) -> f64 {
    std_normal().cdf(x)
}

/// Φ⁻¹(p), the standard normal quantile, p ∈ (0, 1).
pub fn normal_inv(p: f64) -> f64 {
    std_normal().inverse_cdf(p)
}

/// The Wilson score interval of a proportion k/n at confidence `level` (e.g. 0.95):
/// (low, high). For n = 0 the whole [0, 1].
pub fn wilson(k: usize, n: usize, level: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = normal_inv(0.5 + level / 2.0);
    let (nf, p) = (n as f64, k as f64 / n as f64);
    let d = 1.0 + z * z / nf;
    let c = (p + z * z / (2.0 * nf)) / d;
    let h = z * ((p * (1.0 - p) + z * z / (4.0 * nf)) / nf).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// Ranks (1-based, ties given their mean rank).
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]].total_cmp(&x[idx[i]]).is_eq() {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    if x.len() < 3 {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Spearman's rank correlation of paired samples (None with fewer than 3 pairs or no spread).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&ranks(x), &ranks(y))
}

/// First-order Sobol index S_i = Var(E[Y | X_i]) / Var(Y), estimated from given samples by
/// sorting on X_i and averaging Y in ⌊√n⌋ bins of equal count (the "binning" or
/// conditional-means estimator); the between-bin variance is corrected for the noise of
/// the bin means (subtracting Var(Y within bins)/(bin size)). None for fewer than 16 samples.
pub fn sobol_first_order(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len();
    if n < 16 || y.len() != n {
        return None;
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let var = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
    if var.is_nan() || var <= 0.0 {
        return None;
    }
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let bins = (n as f64).sqrt().floor() as usize;
    let (mut between, mut within) = (0.0, 0.0);
    for b in 0..bins {
        let lo = b * n / bins;
        let hi = (b + 1) * n / bins;
        let ys: Vec<f64> = idx[lo..hi].iter().map(|&k| y[k]).collect();
        let m = ys.len() as f64;
        let bm = ys.iter().sum::<f64>() / m;
        between += m * (bm - mean).powi(2);
        let w = ys.iter().map(|v| (v - bm).powi(2)).sum::<f64>() / (m - 1.0).max(1.0);
        within += w; // Var(Y | bin), summed; each bin mean has noise w / m, weight m
    }
    let s = (between - within) / n as f64 / var;
    Some(s.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_textbook_example() {
        // Wilson (1927) / Newcombe (1998), Table I case 81/263 at 95 %: 0.2553 .. 0.3662
        let (lo, hi) = wilson(81, 263, 0.95);
        assert!(
            (lo - 0.2553).abs() < 5e-4 && (hi - 0.3662).abs() < 5e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson(0, 10, 0.95);
        assert!(lo.abs() < 1e-15 && (hi - 0.2775).abs() < 5e-4, "{hi}");
    }

    #[test]
    fn spearman_of_monotone_maps_is_one() {
        let x: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(3) - 2.0).collect();
        assert!((spearman(&x, &y).unwrap() - 1.0).abs() < 1e-12);
        let z: Vec<f64> = x.iter().map(|v| -v.exp()).collect();
        assert!((spearman(&x, &z).unwrap() + 1.0).abs() < 1e-12);
        assert_eq!(ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
    }

    /// Y = X1 + 0.5·X2 with independent uniforms: S1 = 1/1.25 = 0.8, S2 = 0.25/1.25 = 0.2
    /// (variances 1/12 and 0.25/12); the binning estimator with 10 000 samples is within 0.02.
    #[test]
    fn sobol_indices_of_an_additive_model() {
        let n = 10_000;
        // a deterministic low-discrepancy pair (golden-ratio sequences)
        let x1: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.618_033_988_75).fract())
            .collect();
        let x2: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.754_877_666_25).fract())
            .collect();
        let y: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| a + 0.5 * b).collect();
        let s1 = sobol_first_order(&x1, &y).unwrap();
        let s2 = sobol_first_order(&x2, &y).unwrap();
        assert!((s1 - 0.8).abs() < 0.02, "{s1}");
        assert!((s2 - 0.2).abs() < 0.02, "{s2}");
    }
}
