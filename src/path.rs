//! Path encodings: how a particle's flat vector of decision variables becomes
//! the interior nodes of a path. An [`Encoding`] knows its variable bounds and
//! decodes into nodes `(x, y, h)` (horizontal position in frame units, height
//! above ground in metres); the [`NavEncoding`] of the paper is the
//! navigation-variable chain (eqs. pathN, TranspositionMatrix, CartPosition).
//! A Cartesian encoding (eq. pathX) slots in beside it for the baselines.

use crate::fastmath::clamp;
pub use crate::types::{Bounds, Point};
use nalgebra::Vector3;

/// The decision space of an optimiser and its map onto path nodes.
pub trait Encoding: Sync {
    /// Short name, written into front files ("nav", "cartesian").
    fn name(&self) -> &'static str;
    /// Lower bound of every variable.
    fn lower(&self) -> &[f64];
    /// Upper bound of every variable.
    fn upper(&self) -> &[f64];
    /// Number of interior nodes a vector decodes to.
    fn nodes(&self) -> usize;
    /// Decode `x` (length `lower().len()`) into `nodes()` interior nodes.
    fn decode(&self, x: &[f64], out: &mut [Point]);
    /// Number of decision variables.
    fn dim(&self) -> usize {
        self.lower().len()
    }
    /// Turn a vector drawn uniformly within the bounds into an initial
    /// position; the default keeps it as drawn.
    fn arrange(&self, _x: &mut [f64]) {}
    /// [`Encoding::arrange`] steering the path into the middle of the
    /// altitude band where the encoding can, whatever it was built for
    /// ([`NavEncoding::steered`]); the default is `arrange`.
    fn arrange_in_band(&self, x: &mut [f64]) {
        self.arrange(x);
    }
}

/// Navigation variables: `n` triples `(r, theta, psi)` laid out as
/// `[r_1, theta_1, psi_1, r_2, ...]`, chained from a start frame that looks
/// at the goal. The chain runs in `(x, y, h)` space, so paths follow the
/// terrain (SPEC section 1).
#[derive(Debug, Clone)]
pub struct NavEncoding {
    start: [f64; 3],
    /// Row-major `Rz(yaw) Ry(-pitch)` of the start frame.
    start_rotation: [[f64; 3]; 3],
    bounds: Bounds,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Whether initial positions steer the chain into the middle of the
    /// altitude band ([`Encoding::arrange`]).
    steer: bool,
}

/// Position of the segment length within a navigation triple.
pub const R: usize = 0;
/// Position of the climb angle within a navigation triple.
pub const THETA: usize = 1;
/// Position of the turn angle within a navigation triple.
pub const PSI: usize = 2;

/// `[r_min, r_max]` of a path of `n` segments from `start` to `goal` (both
/// `(x, y, h)`): `r_max = 3 |goal - start| / n`, `r_min = r_max / 9`. F1 uses
/// the same `r_min` as its shortest admissible segment.
pub fn segment_limits(start: Point, goal: Point, n: usize) -> [f64; 2] {
    let d = Vector3::from(goal) - Vector3::from(start);
    let r_max = 3.0 * d.norm() / n.max(1) as f64;
    [r_max / 9.0, r_max]
}

/// `Rz(psi) Ry(-theta)` multiplied out, row-major, one matrix product per step.
/// Sines and cosines from [`crate::fastmath::sin_cos`] (within an ulp of
/// std's), for the start frame's arbitrary yaw and pitch too: one function
/// for every rotation of the chain, so a reference only has to call it.
#[inline]
fn turn_then_climb(psi: f64, theta: f64) -> [[f64; 3]; 3] {
    let (sp, cp) = crate::fastmath::sin_cos(psi);
    let (st, ct) = crate::fastmath::sin_cos(theta);
    rotation_of(sp, cp, st, ct)
}

/// Nodes decoded together by [`NavEncoding`]'s `decode`: their angles'
/// sines and cosines are taken in one batch.
const BATCH: usize = 16;

/// [`turn_then_climb`] from the sines and cosines of `psi` and `theta`.
#[inline(always)]
fn rotation_of(sp: f64, cp: f64, st: f64, ct: f64) -> [[f64; 3]; 3] {
    [
        [cp * ct, -sp, -cp * st],
        [sp * ct, cp, -sp * st],
        [st, 0.0, ct],
    ]
}

/// The 3 x 3 product `a b`, each entry summed `a_i0 b_0j + a_i1 b_1j + a_i2 b_2j`
/// left to right: the order (and so the bits) of nalgebra's small-matrix
/// product, which this replaces on the hot path. The multiplication by the
/// structural zero of [`turn_then_climb`] is kept so signed zeros match too.
#[inline(always)]
fn product(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let row = |r: &[f64; 3]| {
        [
            r[0] * b[0][0] + r[1] * b[1][0] + r[2] * b[2][0],
            r[0] * b[0][1] + r[1] * b[1][1] + r[2] * b[2][1],
            r[0] * b[0][2] + r[1] * b[1][2] + r[2] * b[2][2],
        ]
    };
    [row(&a[0]), row(&a[1]), row(&a[2])]
}

impl NavEncoding {
    /// The chain from `start` towards `goal` (both `(x, y, h)`) with `n`
    /// segments whose lengths lie in [`segment_limits`].
    pub fn new(
        start: Point,
        goal: Point,
        n: usize,
        bounds: Bounds,
        theta_max: f64,
        psi_max: f64,
    ) -> Self {
        let s = Vector3::from(start);
        let d = Vector3::from(goal) - s;
        let yaw = d.y.atan2(d.x);
        let pitch = d.z.atan2(d.x.hypot(d.y));
        let [r_min, r_max] = segment_limits(start, goal, n);
        let mut lower = Vec::with_capacity(3 * n);
        let mut upper = Vec::with_capacity(3 * n);
        for _ in 0..n {
            lower.extend_from_slice(&[r_min, -theta_max, -psi_max]);
            upper.extend_from_slice(&[r_max, theta_max, psi_max]);
        }
        NavEncoding {
            start,
            start_rotation: turn_then_climb(yaw, pitch),
            bounds,
            lower,
            upper,
            steer: false,
        }
    }

    /// The same encoding, its initial positions steered into the middle half
    /// of the altitude band: for a problem checked along its segments, where
    /// a uniform draw of climb angles sends most nodes to the band's edges
    /// (the cumulative pitch of a chain of 45 degree climbs) and a segment
    /// between edge nodes leaves the band at the first rise of the ground.
    /// On christmas-3 with a 30..120 m band, 200,000 uniform paths held no
    /// feasible one.
    pub fn steered(mut self) -> Self {
        self.steer = true;
        self
    }
}

impl NavEncoding {
    /// The inverse of the chain: the navigation variables whose decoded
    /// nodes are `nodes` (`(x, y, h)`, as many as the encoding has), each
    /// variable clamped into its bounds. Where no clamp binds, decoding the
    /// result gives back `nodes` (to rounding); where one binds, the chain
    /// goes on from where the clamped step took it, so later nodes are
    /// aimed at from there. Segment k's direction `d` in the frame of the
    /// step before it, `u = R^T d / |d|`, gives `theta = asin(u_z)` and
    /// `psi = atan2(u_y, u_x)` (the first column of `Rz(psi) Ry(-theta)`).
    pub fn encode(&self, nodes: &[Point]) -> Vec<f64> {
        let mut x = Vec::with_capacity(self.lower.len());
        let mut rotation = self.start_rotation;
        let mut p = self.start;
        for (k, q) in nodes.iter().take(self.nodes()).enumerate() {
            let d = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let (theta, psi) = if r > 0.0 {
                let local: [f64; 3] = std::array::from_fn(|j| {
                    (rotation[0][j] * d[0] + rotation[1][j] * d[1] + rotation[2][j] * d[2]) / r
                });
                (local[2].clamp(-1.0, 1.0).asin(), local[1].atan2(local[0]))
            } else {
                (0.0, 0.0)
            };
            let bound = |v: f64, j: usize| v.clamp(self.lower[3 * k + j], self.upper[3 * k + j]);
            let nav = [bound(r, R), bound(theta, THETA), bound(psi, PSI)];
            rotation = product(&rotation, &turn_then_climb(nav[PSI], nav[THETA]));
            p = [
                p[0] + rotation[0][0] * nav[R],
                p[1] + rotation[1][0] * nav[R],
                p[2] + rotation[2][0] * nav[R],
            ];
            x.extend_from_slice(&nav);
        }
        x
    }
}

impl Encoding for NavEncoding {
    fn name(&self) -> &'static str {
        "nav"
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn nodes(&self) -> usize {
        self.lower.len() / 3
    }

    /// For a steered encoding ([`NavEncoding::steered`]): each uniform climb
    /// angle, read as a fraction t of its range, becomes the climb that takes
    /// the chain to height `h_min + (0.25 + 0.5 t) (h_max - h_min)` at the
    /// node (as near as the climb limit allows), so the initial nodes lie in
    /// the middle half of the band. Lengths and turns stay as drawn.
    fn arrange(&self, x: &mut [f64]) {
        if self.steer {
            self.arrange_in_band(x);
        }
    }

    /// The steering of [`NavEncoding::steered`], steered or not.
    fn arrange_in_band(&self, x: &mut [f64]) {
        let [lo, hi] = self.bounds.h;
        let mut rotation = self.start_rotation;
        let mut p = self.start;
        for (k, nav) in x.chunks_exact_mut(3).enumerate() {
            let (t_lo, t_hi) = (self.lower[3 * k + THETA], self.upper[3 * k + THETA]);
            let t = if t_hi > t_lo {
                (nav[THETA] - t_lo) / (t_hi - t_lo)
            } else {
                0.5
            };
            let target = lo + (0.25 + 0.5 * t) * (hi - lo);
            let r = nav[R];
            // The pitch the segment has with no climb of its own, and the
            // one that reaches the target.
            let level = product(&rotation, &turn_then_climb(nav[PSI], 0.0));
            let pitch = level[2][0].clamp(-1.0, 1.0).asin();
            let wanted = if r > 0.0 {
                ((target - p[2]) / r).clamp(-1.0, 1.0).asin()
            } else {
                pitch
            };
            nav[THETA] = (wanted - pitch).clamp(t_lo, t_hi);
            rotation = product(&rotation, &turn_then_climb(nav[PSI], nav[THETA]));
            p = [
                p[0] + rotation[0][0] * r,
                p[1] + rotation[1][0] * r,
                p[2] + rotation[2][0] * r,
            ];
        }
    }

    /// `T_j = T_{j-1} Rz(psi_j) Ry(-theta_j) Tx(r_j)`; node j is the
    /// translation of `T_j`, clamped. The clamp changes the reported node
    /// only: the chain continues from the unclamped frame.
    ///
    /// Where the CPU has AVX2 ([`crate::fastmath::avx2`]), the frame moves
    /// in its vector registers (`Avx2Frame`); the operations are those
    /// of `Frame`, in the same order, so the bits are the same.
    fn decode(&self, x: &[f64], out: &mut [Point]) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = crate::fastmath::Avx2::detect() {
            // SAFETY: the token proves the CPU has AVX2.
            return unsafe { self.chain_avx2(avx2, x, out) };
        }
        self.chain::<Frame>((), x, out);
    }
}

impl NavEncoding {
    /// [`NavEncoding::chain`] with the frame in AVX2 registers.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn chain_avx2(&self, avx2: crate::fastmath::Avx2, x: &[f64], out: &mut [Point]) {
        self.chain::<Avx2Frame>(avx2, x, out);
    }

    /// [`Encoding::decode`]'s chain, its frame an `F` made with `token`.
    #[inline(always)]
    fn chain<F: Moving>(&self, token: F::Token, x: &[f64], out: &mut [Point]) {
        let mut frame = F::start(token, &self.start_rotation, self.start, &self.bounds);
        // By blocks of nodes: the sines and cosines of the block's turns
        // and climbs first (independent of each other, so in vector lanes),
        // then the chain through them.
        let navs = x.as_chunks::<3>().0;
        let count = navs.len().min(out.len());
        let mut start = 0;
        while start < count {
            let n = (count - start).min(BATCH);
            let (block, nodes) = (&navs[start..start + n], &mut out[start..start + n]);
            let mut angles = [0.0; 2 * BATCH];
            let (psi, theta) = angles.split_at_mut(n);
            for ((nav, psi), theta) in block.iter().zip(psi).zip(theta) {
                (*psi, *theta) = (nav[PSI], nav[THETA]);
            }
            let (mut sin, mut cos) = ([0.0; 2 * BATCH], [0.0; 2 * BATCH]);
            crate::fastmath::sin_cos_slice(&angles[..2 * n], &mut sin[..2 * n], &mut cos[..2 * n]);
            let ((sin_psi, sin_theta), (cos_psi, cos_theta)) =
                (sin[..2 * n].split_at(n), cos[..2 * n].split_at(n));
            let psi = sin_psi.iter().zip(cos_psi);
            let theta = sin_theta.iter().zip(cos_theta);
            for ((nav, node), ((&sp, &cp), (&st, &ct))) in
                block.iter().zip(nodes).zip(psi.zip(theta))
            {
                *node = frame.advance(&rotation_of(sp, cp, st, ct), nav[R]);
            }
            start += n;
        }
    }
}

/// The chain's moving frame: its rotation, its unclamped position, and the
/// bounds its nodes are clamped into.
trait Moving {
    /// What making one takes: nothing, or proof that the CPU can run it.
    type Token: Copy;
    /// The frame at the start.
    fn start(
        token: Self::Token,
        rotation: &[[f64; 3]; 3],
        position: Point,
        bounds: &Bounds,
    ) -> Self;
    /// Turn the frame by `turn`, move it `r` along its new first axis, and
    /// return the node: its position clamped into the bounds.
    fn advance(&mut self, turn: &[[f64; 3]; 3], r: f64) -> Point;
}

/// [`Moving`] in plain arithmetic.
struct Frame {
    rotation: [[f64; 3]; 3],
    p: Point,
    bounds: Bounds,
}

impl Moving for Frame {
    type Token = ();

    #[inline(always)]
    fn start((): (), rotation: &[[f64; 3]; 3], position: Point, bounds: &Bounds) -> Self {
        Frame {
            rotation: *rotation,
            p: position,
            bounds: *bounds,
        }
    }

    #[inline(always)]
    fn advance(&mut self, turn: &[[f64; 3]; 3], r: f64) -> Point {
        let (rotation, p, b) = (&mut self.rotation, &mut self.p, &self.bounds);
        *rotation = product(rotation, turn);
        *p = [
            p[0] + rotation[0][0] * r,
            p[1] + rotation[1][0] * r,
            p[2] + rotation[2][0] * r,
        ];
        [
            clamp(p[0], b.x[0], b.x[1]),
            clamp(p[1], b.y[0], b.y[1]),
            clamp(p[2], b.h[0], b.h[1]),
        ]
    }
}

/// [`Frame`] in AVX2 registers: the rotation by columns and the position,
/// each `(x, y, h)` in the low three of four lanes. Entry `(i, j)` of the
/// product is `a_i0 b_0j + a_i1 b_1j + a_i2 b_2j` left to right, as
/// [`product`] sums it; the clamp is `max` then `min` with the operands in
/// the order that keeps NaN, as [`clamp`] does. Making one takes an
/// [`Avx2`](crate::fastmath::Avx2) token, which it keeps: its intrinsics
/// are sound because the token exists.
#[cfg(target_arch = "x86_64")]
struct Avx2Frame {
    _avx2: crate::fastmath::Avx2,
    column: [std::arch::x86_64::__m256d; 3],
    p: std::arch::x86_64::__m256d,
    lower: std::arch::x86_64::__m256d,
    upper: std::arch::x86_64::__m256d,
}

#[cfg(target_arch = "x86_64")]
impl Moving for Avx2Frame {
    type Token = crate::fastmath::Avx2;

    #[inline(always)]
    fn start(avx2: Self::Token, rotation: &[[f64; 3]; 3], p: Point, b: &Bounds) -> Self {
        use std::arch::x86_64::_mm256_set_pd;
        let r = rotation;
        // SAFETY: the token proves the CPU has AVX2.
        unsafe {
            Avx2Frame {
                _avx2: avx2,
                column: std::array::from_fn(|j| _mm256_set_pd(0.0, r[2][j], r[1][j], r[0][j])),
                p: _mm256_set_pd(0.0, p[2], p[1], p[0]),
                lower: _mm256_set_pd(0.0, b.h[0], b.y[0], b.x[0]),
                upper: _mm256_set_pd(0.0, b.h[1], b.y[1], b.x[1]),
            }
        }
    }

    #[inline(always)]
    fn advance(&mut self, t: &[[f64; 3]; 3], r: f64) -> Point {
        use std::arch::x86_64::*;
        // SAFETY: the frame holds a token, which proves the CPU has AVX2.
        unsafe {
            let [a0, a1, a2] = self.column;
            let mut column = [a0; 3];
            for (j, c) in column.iter_mut().enumerate() {
                let s0 = _mm256_mul_pd(a0, _mm256_set1_pd(t[0][j]));
                let s1 = _mm256_mul_pd(a1, _mm256_set1_pd(t[1][j]));
                let s2 = _mm256_mul_pd(a2, _mm256_set1_pd(t[2][j]));
                *c = _mm256_add_pd(_mm256_add_pd(s0, s1), s2);
            }
            self.column = column;
            self.p = _mm256_add_pd(self.p, _mm256_mul_pd(column[0], _mm256_set1_pd(r)));
            // max(lower, p) is p where p is NaN, min(upper, .) likewise.
            let node = _mm256_min_pd(self.upper, _mm256_max_pd(self.lower, self.p));
            let mut lanes = [0.0; 4];
            _mm256_storeu_pd(lanes.as_mut_ptr(), node);
            [lanes[0], lanes[1], lanes[2]]
        }
    }
}
