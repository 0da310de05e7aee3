//! Ranks, rank correlation and quantiles: shared by the measures' summary (`sample`) and
//! the calibration.

/// The ranks of `x`, 1-based, ties given the mean of the ranks they span.
///
/// ```
/// assert_eq!(trigrasp::campaign::ranks(&[10.0, 30.0, 20.0, 20.0]), vec![1.0, 4.0, 2.5, 2.5]);
/// ```
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        // Positions i..=j (0-based) hold ranks i+1..=j+1.
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y`: Pearson's correlation of their ranks
/// ([`ranks`], ties averaged).
///
/// ```text
/// ρ_s = Σ (r_i − r̄)(q_i − q̄) / sqrt( Σ (r_i − r̄)² · Σ (q_i − q̄)² ),  r = ranks(x), q = ranks(y)
/// ```
///
/// Edge cases: NaN when there are fewer than two pairs, or when either side is constant
/// (its ranks have no spread); the slices must have the same length (else NaN).
///
/// ```
/// // Ranks (1, 2.5, 2.5, 4, 5) and (1, 3, 2, 4.5, 4.5): 9 / sqrt(9.5 · 9.5) = 18/19.
/// let rho = trigrasp::campaign::spearman(&[1.0, 2.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0, 4.0]);
/// assert!((rho - 18.0 / 19.0).abs() < 1e-15);
/// ```
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    if x.len() != y.len() || x.len() < 2 {
        return f64::NAN;
    }
    rank_correlation(&ranks(x), &ranks(y))
}

/// Pearson's correlation of two rank vectors of the same length `n` (from [`ranks`]):
/// Spearman's ρ when the ranks are already at hand, so that several correlations can
/// share them. NaN when either is constant or they are empty.
///
/// ```
/// let r = trigrasp::campaign::ranks(&[1.0, 2.0, 3.0]);
/// assert_eq!(trigrasp::campaign::rank_correlation(&r, &r), 1.0);
/// ```
pub fn rank_correlation(r: &[f64], q: &[f64]) -> f64 {
    if r.len() != q.len() || r.is_empty() {
        return f64::NAN;
    }
    // Both rank vectors have mean (n + 1)/2, exactly.
    let mean = (r.len() as f64 + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in r.iter().zip(q) {
        let (da, db) = (a - mean, b - mean);
        sxy += da * db;
        sxx += da * da;
        syy += db * db;
    }
    if sxx == 0.0 || syy == 0.0 {
        return f64::NAN;
    }
    sxy / (sxx * syy).sqrt()
}

/// The `p`-quantile of `sorted` (ascending), interpolated linearly between order
/// statistics (Hyndman & Fan's type 7, R's and NumPy's default).
///
/// ```text
/// h = (n − 1)·p,  Q(p) = x[⌊h⌋] + (h − ⌊h⌋)·(x[⌊h⌋ + 1] − x[⌊h⌋])   (0-based)
/// ```
///
/// Edge cases: NaN for an empty slice; `p` is clamped to `[0, 1]`.
///
/// ```
/// let x = [1.0, 2.0, 3.0, 4.0];
/// assert_eq!(trigrasp::campaign::quantile(&x, 0.5), 2.5);
/// assert_eq!(trigrasp::campaign::quantile(&x, 0.25), 1.75);
/// assert_eq!(trigrasp::campaign::quantile(&x, 0.75), 3.25);
/// ```
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let k = h.floor() as usize;
    if k + 1 >= n {
        return sorted[n - 1];
    }
    sorted[k] + (h - k as f64) * (sorted[k + 1] - sorted[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        assert_eq!(ranks(&[10.0, 20.0, 10.0, 5.0]), vec![2.5, 4.0, 2.5, 1.0]);
    }

    #[test]
    fn spearman_of_a_monotone_map_is_one_and_of_its_reverse_minus_one() {
        let x = [0.3, 1.0, 2.5, 7.0, 9.0];
        let y = x.map(|v: f64| v.exp());
        let z = x.map(|v: f64| -v * v);
        let r = ranks(&x);
        assert!((rank_correlation(&r, &ranks(&y)) - 1.0).abs() < 1e-15);
        assert!((rank_correlation(&r, &ranks(&z)) + 1.0).abs() < 1e-15);
    }

    /// A hand-computed value with ties on both sides (the doc example is another).
    #[test]
    fn spearman_averages_ties_as_computed_by_hand() {
        // x ranks: 5 -> 1, 7,7 -> 2.5, 9,9,9 -> 5 ; y ranks: 1,1 -> 1.5, 2 -> 3, 4 -> 4,
        // 6,6 -> 5.5.
        let x = [7.0, 5.0, 9.0, 7.0, 9.0, 9.0];
        let y = [1.0, 2.0, 6.0, 1.0, 4.0, 6.0];
        assert_eq!(ranks(&x), vec![2.5, 1.0, 5.0, 2.5, 5.0, 5.0]);
        assert_eq!(ranks(&y), vec![1.5, 3.0, 5.5, 1.5, 4.0, 5.5]);
        // Deviations from 3.5: x (-1, -2.5, 1.5, -1, 1.5, 1.5), y (-2, -0.5, 2, -2, 0.5, 2):
        // Σxy = 2 + 1.25 + 3 + 2 + 0.75 + 3 = 12, Σx² = 1 + 6.25 + 3·2.25 + 1 = 15,
        // Σy² = 4 + 0.25 + 4 + 4 + 0.25 + 4 = 16.5.
        let expected = 12.0 / (15.0f64 * 16.5).sqrt();
        assert!((spearman(&x, &y) - expected).abs() < 1e-15);
        assert!((expected - 0.762_770_071_4).abs() < 1e-9);
    }

    #[test]
    fn spearman_is_one_for_any_increasing_map_and_nan_when_undefined() {
        let x = [0.3, 1.0, 2.0, 8.0, 9.5];
        let y: Vec<f64> = x.iter().map(|v: &f64| v.exp()).collect();
        assert_eq!(spearman(&x, &y), 1.0);
        let z: Vec<f64> = x.iter().map(|v| -v).collect();
        assert_eq!(spearman(&x, &z), -1.0);
        assert!(spearman(&[1.0], &[2.0]).is_nan());
        assert!(spearman(&[1.0, 2.0], &[3.0, 3.0]).is_nan());
        assert!(spearman(&[1.0, 2.0], &[3.0]).is_nan());
    }

    #[test]
    fn quantiles_interpolate_and_clamp() {
        let x = [1.0, 2.0, 4.0, 8.0, 16.0];
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 16.0);
        assert_eq!(quantile(&x, 0.5), 4.0);
        assert_eq!(quantile(&x, 0.625), 6.0);
        assert_eq!(quantile(&x, 2.0), 16.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
