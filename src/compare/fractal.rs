//! Fractal terrain for the `rugged` scenario class: the diamond-square
//! algorithm (Fournier, Fussell and Carpenter, 1982) on a `2^L + 1` lattice,
//! cut to the side wanted and scaled to a given relief.
//!
//! The lattice starts from independent uniform heights every
//! [`COARSE`] cells (3.84 km at 30 m cells: a map of 900 cells holds seven
//! or eight hills and valleys across, not one blob), and each finer level
//! halves the step and multiplies the displacement by [`ROUGHNESS`] =
//! 2^-H with H = 0.9, so below that scale the surface is close to a
//! fractional Brownian one of Hurst exponent H: the mean squared height
//! difference at lag `d` grows about as `d^(2H)` (measured over lags of 4
//! to 16 cells, 2H is 1.6: diamond-square falls a little short of its
//! nominal exponent; the unit tests hold it to that). Only `+ - * /` on f64 and the seeded draws make a height, so the
//! same seed gives the same bits on every platform.

use rand::Rng;

/// The displacement's factor from one level to the next: 2^-0.9.
pub const ROUGHNESS: f64 = 0.535_886_731_268_146_6;

/// The step, in cells, of the lattice of independent heights.
pub const COARSE: usize = 128;

/// The displacement of the first level below the coarse lattice, as a
/// share of the coarse heights' range [-1, 1).
pub const FIRST: f64 = 0.5;

/// The diamond-square lattice of side `2^levels + 1`, row-major: the
/// points every `coarse` cells (a power of two, at most `2^levels`) drawn
/// uniformly in [-1, 1) from `rng`, row by row; then per level the diamond
/// step (centres of squares, row by row) and the square step (edge
/// midpoints, row by row), each the mean of its neighbours plus a uniform
/// draw in [-1, 1) times the level's scale, [`FIRST`] for the first level
/// and `roughness` times the last below. A square-step point on the
/// lattice's border averages its three neighbours.
pub fn diamond_square(rng: &mut impl Rng, levels: u32, coarse: usize, roughness: f64) -> Vec<f64> {
    let n = (1usize << levels) + 1;
    assert!(coarse.is_power_of_two() && coarse < n);
    let at = |x: usize, y: usize| y * n + x;
    let mut g = vec![0.0f64; n * n];
    for y in (0..n).step_by(coarse) {
        for x in (0..n).step_by(coarse) {
            g[at(x, y)] = rng.random_range(-1.0..1.0);
        }
    }
    let (mut step, mut scale) = (coarse, FIRST);
    while step > 1 {
        let half = step / 2;
        for y in (half..n).step_by(step) {
            for x in (half..n).step_by(step) {
                let corners = g[at(x - half, y - half)]
                    + g[at(x + half, y - half)]
                    + g[at(x - half, y + half)]
                    + g[at(x + half, y + half)];
                g[at(x, y)] = corners * 0.25 + scale * rng.random_range(-1.0..1.0);
            }
        }
        for y in (0..n).step_by(half) {
            let first = if (y / half).is_multiple_of(2) {
                half
            } else {
                0
            };
            for x in (first..n).step_by(step) {
                let (mut sum, mut count) = (0.0, 0.0);
                if x >= half {
                    sum += g[at(x - half, y)];
                    count += 1.0;
                }
                if x + half < n {
                    sum += g[at(x + half, y)];
                    count += 1.0;
                }
                if y >= half {
                    sum += g[at(x, y - half)];
                    count += 1.0;
                }
                if y + half < n {
                    sum += g[at(x, y + half)];
                    count += 1.0;
                }
                g[at(x, y)] = sum / count + scale * rng.random_range(-1.0..1.0);
            }
        }
        step = half;
        scale *= roughness;
    }
    g
}

/// A `side` x `side` terrain (row-major, first row north) whose lowest
/// cell is 0 and highest exactly `relief` metres (the largest float32 not
/// above it): the first `side` rows and columns of the smallest
/// diamond-square lattice that holds them (coarse step [`COARSE`], or the
/// lattice's side for a small one), scaled linearly.
///
/// Panics when `side` is below 2 or `relief` is not a positive finite
/// number (the caller checks the options first).
pub fn terrain(rng: &mut impl Rng, side: usize, relief: f64) -> Vec<f32> {
    assert!(side > 1 && relief.is_finite() && relief > 0.0);
    let levels = (side - 1).next_power_of_two().trailing_zeros();
    let lattice = diamond_square(rng, levels, COARSE.min(1 << levels), ROUGHNESS);
    let n = (1usize << levels) + 1;
    let cut: Vec<f64> = (0..side)
        .flat_map(|y| lattice[y * n..y * n + side].iter().copied())
        .collect();
    let (lo, hi) = cut
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let mut top = relief as f32;
    if f64::from(top) > relief {
        top = top.next_down();
    }
    let span = hi - lo;
    cut.iter()
        .map(|&v| {
            if span > 0.0 {
                ((v - lo) / span * relief).min(f64::from(top)) as f32
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn roughness_is_two_to_the_minus_point_nine() {
        assert!((ROUGHNESS - 2f64.powf(-0.9)).abs() < 1e-15);
    }

    /// A 3 x 3 lattice worked out by hand from the same draws: corners, the
    /// centre from the four corners, each edge midpoint from its three
    /// neighbours (two corners and the centre), each with its draw at the
    /// first level's scale, 0.5.
    #[test]
    fn a_three_by_three_lattice_is_the_textbook_one() {
        let g = diamond_square(&mut ChaCha8Rng::seed_from_u64(9), 1, 2, ROUGHNESS);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut d = || -> f64 { rng.random_range(-1.0..1.0) };
        let (c00, c20, c02, c22) = (d(), d(), d(), d());
        let centre = (c00 + c20 + c02 + c22) * 0.25 + 0.5 * d();
        // Row 0: (1, 0); row 1: (0, 1) then (2, 1); row 2: (1, 2).
        let top = (c00 + c20 + centre) / 3.0 + 0.5 * d();
        let left = (c00 + centre + c02) / 3.0 + 0.5 * d();
        let right = (centre + c20 + c22) / 3.0 + 0.5 * d();
        let bottom = (c02 + c22 + centre) / 3.0 + 0.5 * d();
        let want = [c00, top, c20, left, centre, right, c02, bottom, c22];
        for (i, (a, b)) in g.iter().zip(want).enumerate() {
            assert!((a - b).abs() < 1e-15, "cell {i}: {a} vs {b}");
        }
    }

    #[test]
    fn every_lattice_point_is_set_and_the_relief_is_exact() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let t = terrain(&mut rng, 900, 1200.0);
        assert_eq!(t.len(), 900 * 900);
        let lo = t.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = t.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        assert_eq!((lo, hi), (0.0, 1200.0));
        // A relief float32 cannot hold is not exceeded.
        let t = terrain(&mut ChaCha8Rng::seed_from_u64(1), 33, 0.1);
        let hi = t.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        assert!(f64::from(hi) <= 0.1 && f64::from(hi) > 0.1 - 1e-8, "{hi}");
    }

    #[test]
    fn the_same_seed_gives_the_same_terrain_and_another_seed_another() {
        let a = terrain(&mut ChaCha8Rng::seed_from_u64(5), 129, 500.0);
        let b = terrain(&mut ChaCha8Rng::seed_from_u64(5), 129, 500.0);
        let c = terrain(&mut ChaCha8Rng::seed_from_u64(6), 129, 500.0);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    /// The fractal's own invariant: with the displacement shrinking by
    /// 2^-H per halving of the step, the mean squared increment at lag 2d
    /// over that at lag d is about 2^(2H). Measured over seeds and lags 4
    /// to 16 (below the coarse lattice's 128; below 4 the interpolation
    /// bends it), the exponent is within 0.15 of H for H = 0.6 and 0.9
    /// (diamond-square falls a little short of it), and follows H.
    #[test]
    fn increments_grow_with_the_lag_as_the_hurst_exponent_says() {
        let side = 513;
        let msi = |t: &[f64], lag: usize| -> f64 {
            let mut sum = 0.0;
            let mut count = 0.0;
            for y in 0..side {
                for x in 0..side - lag {
                    let dx = t[y * side + x + lag] - t[y * side + x];
                    sum += dx * dx;
                    count += 1.0;
                }
            }
            sum / count
        };
        let measured = |hurst: f64| -> f64 {
            let mut ratios = Vec::new();
            for seed in 0..8 {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let t = diamond_square(&mut rng, 9, COARSE, 2f64.powf(-hurst));
                for lag in [4, 8, 16] {
                    ratios.push(msi(&t, 2 * lag) / msi(&t, lag));
                }
            }
            let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
            mean.log2() / 2.0
        };
        let (smooth, rough) = (measured(0.9), measured(0.6));
        assert!((smooth - 0.9).abs() < 0.15, "H 0.9 measured {smooth}");
        assert!((rough - 0.6).abs() < 0.15, "H 0.6 measured {rough}");
        assert!(smooth - rough > 0.15, "{smooth} vs {rough}");
    }
}
