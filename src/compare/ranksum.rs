//! The Wilcoxon rank-sum (Mann-Whitney U) test of two independent samples:
//! midranks for ties, the normal approximation with tie and continuity
//! corrections, two-sided p-value. With the 30 seeds a comparison uses, the
//! normal approximation is accurate to well under the 0.05 it is read at.

/// Outcome of a rank-sum test of `x` against `y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankSum {
    /// Sum of the ranks of `x` in the pooled sample (midranks on ties).
    pub rank_sum: f64,
    /// `U = rank_sum - n_x (n_x + 1) / 2`.
    pub u: f64,
    /// Standardised statistic (continuity-corrected, sign of `U - mean`).
    pub z: f64,
    /// Two-sided p-value; 1 when either sample is empty or all values tie.
    pub p: f64,
}

/// Rank-sum test of `x` against `y`. NaN values are not expected.
pub fn rank_sum(x: &[f64], y: &[f64]) -> RankSum {
    let (nx, ny) = (x.len() as f64, y.len() as f64);
    let mut pooled: Vec<(f64, bool)> = x
        .iter()
        .map(|&v| (v, true))
        .chain(y.iter().map(|&v| (v, false)))
        .collect();
    pooled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = pooled.len();
    let (mut rank_sum, mut tie_term) = (0.0, 0.0);
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && pooled[j + 1].0 == pooled[i].0 {
            j += 1;
        }
        // Ranks i+1 ..= j+1 share their mean.
        let midrank = (i + j + 2) as f64 / 2.0;
        let t = (j - i + 1) as f64;
        tie_term += t * t * t - t;
        rank_sum += midrank * pooled[i..=j].iter().filter(|p| p.1).count() as f64;
        i = j + 1;
    }
    let u = rank_sum - nx * (nx + 1.0) / 2.0;
    let total = nx + ny;
    let mean = nx * ny / 2.0;
    let variance = if total > 1.0 {
        nx * ny / 12.0 * ((total + 1.0) - tie_term / (total * (total - 1.0)))
    } else {
        0.0
    };
    if x.is_empty() || y.is_empty() || variance <= 0.0 {
        return RankSum {
            rank_sum,
            u,
            z: 0.0,
            p: 1.0,
        };
    }
    let d = u - mean;
    let z = d.signum() * (d.abs() - 0.5).max(0.0) / variance.sqrt();
    let p = (2.0 * normal_upper_tail(z.abs())).min(1.0);
    RankSum { rank_sum, u, z, p }
}

/// `P(Z > z)` for a standard normal `Z`: `erfc(z / sqrt 2) / 2`.
pub fn normal_upper_tail(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// The complementary error function, Chebyshev fit of Numerical Recipes
/// (`erfcc`), relative error below 1.2e-7 everywhere.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_matches_tabulated_values() {
        // erfc(0) = 1, erfc(1) = 0.157299207, erfc(2) = 0.004677735,
        // erfc(-1) = 1.842700793 (Abramowitz and Stegun, table 7.1).
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((erfc(1.0) - 0.157_299_207).abs() < 1e-7);
        assert!((erfc(2.0) - 0.004_677_735).abs() < 1e-8);
        assert!((erfc(-1.0) - 1.842_700_793).abs() < 1e-7);
        // P(Z > 1.959964) = 0.025.
        assert!((normal_upper_tail(1.959_964) - 0.025).abs() < 1e-6);
    }

    #[test]
    fn separated_samples_by_hand() {
        // x = 1, 2, 3 below y = 4, 5, 6: ranks of x 1 + 2 + 3 = 6, U = 6 - 6 = 0.
        // Mean 9/2, variance 3 * 3 * 7 / 12 = 5.25; corrected |U - mean| =
        // 4.5 - 0.5 = 4, z = -4 / sqrt(5.25) = -1.745743;
        // p = 2 P(Z > 1.745743) = 2 * 0.040428 = 0.080856.
        let r = rank_sum(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]);
        assert_eq!(r.rank_sum, 6.0);
        assert_eq!(r.u, 0.0);
        assert!((r.z + 4.0 / 5.25_f64.sqrt()).abs() < 1e-12);
        assert!((r.p - 0.080_856).abs() < 1e-5, "{}", r.p);
        // Swapped: same p, opposite sign, U = 9.
        let s = rank_sum(&[4.0, 5.0, 6.0], &[1.0, 2.0, 3.0]);
        assert_eq!(s.u, 9.0);
        assert!((s.z - 4.0 / 5.25_f64.sqrt()).abs() < 1e-12);
        assert!((s.p - r.p).abs() < 1e-15);
    }

    #[test]
    fn ties_get_midranks_and_shrink_the_variance() {
        // x = 1, 2, 2; y = 2, 3, 4. Pooled sorted: 1 (x), 2 2 2 (x x y), 3, 4.
        // Ranks: 1, then the three 2s share (2 + 3 + 4) / 3 = 3, then 5, 6.
        // Rank sum of x = 1 + 3 + 3 = 7, U = 7 - 6 = 1, mean 4.5.
        // Tie term: one group of 3: 27 - 3 = 24; variance =
        // 9/12 * (7 - 24 / (6 * 5)) = 0.75 * 6.2 = 4.65.
        // z = -(3.5 - 0.5) / sqrt(4.65) = -1.391217; p = 2 * 0.082085 = 0.164170.
        let r = rank_sum(&[1.0, 2.0, 2.0], &[2.0, 3.0, 4.0]);
        assert_eq!(r.rank_sum, 7.0);
        assert_eq!(r.u, 1.0);
        assert!((r.z + 3.0 / 4.65_f64.sqrt()).abs() < 1e-12);
        assert!((r.p - 0.164_17).abs() < 1e-4, "{}", r.p);
    }

    #[test]
    fn identical_or_empty_samples_give_p_one() {
        assert_eq!(rank_sum(&[1.0, 1.0], &[1.0, 1.0]).p, 1.0);
        assert_eq!(rank_sum(&[], &[1.0]).p, 1.0);
        // Equal samples without ties: U = mean, z = 0, p = 1.
        let r = rank_sum(&[1.0, 4.0], &[2.0, 3.0]);
        assert_eq!(r.z, 0.0);
        assert!((r.p - 1.0).abs() < 1e-7);
    }
}
