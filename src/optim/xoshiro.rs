//! xoshiro256++ (Blackman and Vigna, <https://prng.di.unimi.it>), the
//! generator of every random stream of a run ([`super::Stream`]), seeded
//! from a 64-bit key by SplitMix64 as the `rand_xoshiro` crate seeds it:
//! the same streams, draw for draw (a test holds it to that crate). Written
//! here so that [`uniforms_in_lanes`] can advance four streams at once in
//! vector lanes, for NMOPSO's move, which draws two uniforms per variable
//! of every particle.

use rand::RngCore;

/// One xoshiro256++ stream.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256 {
    s: [u64; 4],
}

/// `rand`'s `f64` uniform (`StandardUniform`): the top 53 bits of a draw
/// times 2^-53.
const UNIT: f64 = 1.0 / (1u64 << 53) as f64;

impl Xoshiro256 {
    /// The stream of `key`: its state the first four outputs of SplitMix64
    /// started at `key`, as `rand_xoshiro`'s `seed_from_u64` makes it (an
    /// all-zero state, which xoshiro cannot leave, is replaced by key 0's
    /// there too).
    pub fn from_key(key: u64) -> Xoshiro256 {
        // SplitMix64's k-th output from `key` is its step from key + k PHI.
        let s = std::array::from_fn(|k| {
            super::splitmix64(key.wrapping_add(super::PHI.wrapping_mul(k as u64)))
        });
        if s == [0; 4] {
            return Xoshiro256::from_key(0);
        }
        Xoshiro256 { s }
    }
}

impl RngCore for Xoshiro256 {
    #[inline]
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    #[inline]
    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    #[inline]
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand::rand_core::impls::fill_bytes_via_next(self, dst);
    }
}

/// `out[k]` filled with `random::<f64>()` of `streams[k]` from where it
/// stands, each stream moved past its draws: what drawing from each stream
/// alone gives, bit for bit. Where the CPU has AVX2 and the four are as
/// long, the streams advance together, one in each 64-bit lane
/// (`uniforms_avx2`).
pub fn uniforms_in_lanes(streams: &mut [Xoshiro256; 4], out: [&mut [f64]; 4]) {
    #[cfg(target_arch = "x86_64")]
    if crate::fastmath::avx2() && out.iter().all(|o| o.len() == out[0].len()) {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { uniforms_avx2(streams, out) };
    }
    for (stream, out) in streams.iter_mut().zip(out) {
        for u in out {
            *u = rand::Rng::random(stream);
        }
    }
}

/// [`uniforms_in_lanes`] in AVX2: [`Xoshiro256::next_u64`] lane by lane
/// (rotations as two shifts and an or), and the top 53 bits of each draw
/// to `f64` exactly: as `h 2^-21 + l 2^-53` of their high 21 and low 32
/// bits, each made exact by the `2^52` exponent trick. Both products are
/// exact and so is their sum, which is the draw's `k 2^-53`, the value of
/// `rand`'s uniform.
///
/// Four rounds at a time are transposed (each vector then holds four
/// draws of one stream) and stored whole; the last few go one by one.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn uniforms_avx2(streams: &mut [Xoshiro256; 4], out: [&mut [f64]; 4]) {
    use std::arch::x86_64::*;
    let word = |w: usize| {
        let s = |k: usize| streams[k].s[w] as i64;
        _mm256_set_epi64x(s(3), s(2), s(1), s(0))
    };
    let (mut s0, mut s1, mut s2, mut s3) = (word(0), word(1), word(2), word(3));
    let exponent = _mm256_set1_epi64x(0x4330_0000_0000_0000);
    let two_52 = _mm256_set1_pd(4_503_599_627_370_496.0);
    let low_32 = _mm256_set1_epi64x(0xFFFF_FFFF);
    let (high_unit, low_unit) = (
        _mm256_set1_pd(1.0 / (1u64 << 21) as f64),
        _mm256_set1_pd(UNIT),
    );
    let mut next = || {
        let sum = _mm256_add_epi64(s0, s3);
        let rotated = _mm256_or_si256(_mm256_slli_epi64::<23>(sum), _mm256_srli_epi64::<41>(sum));
        let result = _mm256_add_epi64(rotated, s0);
        let t = _mm256_slli_epi64::<17>(s1);
        s2 = _mm256_xor_si256(s2, s0);
        s3 = _mm256_xor_si256(s3, s1);
        s1 = _mm256_xor_si256(s1, s2);
        s0 = _mm256_xor_si256(s0, s3);
        s2 = _mm256_xor_si256(s2, t);
        s3 = _mm256_or_si256(_mm256_slli_epi64::<45>(s3), _mm256_srli_epi64::<19>(s3));
        let top = _mm256_srli_epi64::<11>(result);
        let exact = |bits: __m256i| {
            _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(bits, exponent)), two_52)
        };
        let high = exact(_mm256_srli_epi64::<32>(top));
        let low = exact(_mm256_and_si256(top, low_32));
        _mm256_add_pd(_mm256_mul_pd(high, high_unit), _mm256_mul_pd(low, low_unit))
    };
    let [o0, o1, o2, o3] = out;
    let length = o0.len();
    let mut i = 0;
    while i + 4 <= length {
        let (u0, u1, u2, u3) = (next(), next(), next(), next());
        // Rounds by lane to streams by lane: a 4 x 4 transpose.
        let (l01, h01) = (_mm256_unpacklo_pd(u0, u1), _mm256_unpackhi_pd(u0, u1));
        let (l23, h23) = (_mm256_unpacklo_pd(u2, u3), _mm256_unpackhi_pd(u2, u3));
        let stream0 = _mm256_permute2f128_pd::<0x20>(l01, l23);
        let stream1 = _mm256_permute2f128_pd::<0x20>(h01, h23);
        let stream2 = _mm256_permute2f128_pd::<0x31>(l01, l23);
        let stream3 = _mm256_permute2f128_pd::<0x31>(h01, h23);
        for (o, v) in [&mut *o0, &mut *o1, &mut *o2, &mut *o3]
            .into_iter()
            .zip([stream0, stream1, stream2, stream3])
        {
            // SAFETY: i + 4 <= length, the length of every `o`.
            unsafe { _mm256_storeu_pd(o.as_mut_ptr().add(i), v) };
        }
        i += 4;
    }
    while i < length {
        let mut lanes = [0.0; 4];
        // SAFETY: `lanes` is four f64s.
        unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), next()) };
        (o0[i], o1[i], o2[i], o3[i]) = (lanes[0], lanes[1], lanes[2], lanes[3]);
        i += 1;
    }
    for (w, word) in [s0, s1, s2, s3].into_iter().enumerate() {
        let mut lanes = [0u64; 4];
        // SAFETY: `lanes` is 32 bytes.
        unsafe { _mm256_storeu_si256(lanes.as_mut_ptr().cast(), word) };
        for (stream, lane) in streams.iter_mut().zip(lanes) {
            stream.s[w] = lane;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The streams are `rand_xoshiro`'s, draw for draw, through every way
    /// the crate draws: 64 and 32 bits, bytes, floats and ranges.
    #[test]
    fn streams_are_rand_xoshiros() {
        let keys = (0..2000u64).map(|k| k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ k);
        for key in keys.chain([0, 1, u64::MAX]) {
            let (mut ours, mut theirs) = (
                Xoshiro256::from_key(key),
                Xoshiro256PlusPlus::seed_from_u64(key),
            );
            for _ in 0..20 {
                assert_eq!(ours.next_u64(), theirs.next_u64(), "key {key}");
                assert_eq!(ours.next_u32(), theirs.next_u32(), "key {key}");
                let (a, b): (f64, f64) = (ours.random(), theirs.random());
                assert_eq!(a.to_bits(), b.to_bits(), "key {key}");
                assert_eq!(ours.random_range(0..7usize), theirs.random_range(0..7usize));
                let (mut x, mut y) = ([0u8; 13], [0u8; 13]);
                ours.fill_bytes(&mut x);
                theirs.fill_bytes(&mut y);
                assert_eq!(x, y, "key {key}");
            }
        }
    }

    /// Four streams in lanes draw what each draws alone, and are left where
    /// each would be: the draws after them agree too.
    #[test]
    fn uniforms_in_lanes_are_each_streams_own() {
        for first in (0..400u64).step_by(4) {
            // Whole transposed rounds, a remainder, and none.
            for length in [0, 1, 2, 3, 4, 7, 60, 61] {
                let mut lanes: [Xoshiro256; 4] =
                    std::array::from_fn(|k| Xoshiro256::from_key(first + k as u64));
                let mut alone = lanes.clone();
                let mut out = vec![vec![0.0; length]; 4];
                let [a, b, c, d] = &mut out[..] else {
                    unreachable!()
                };
                uniforms_in_lanes(&mut lanes, [a, b, c, d]);
                for (k, stream) in alone.iter_mut().enumerate() {
                    for (i, draw) in out[k].iter().enumerate() {
                        let u: f64 = stream.random();
                        assert_eq!(draw.to_bits(), u.to_bits(), "{first} {k} {i}");
                    }
                    assert_eq!(stream.next_u64(), lanes[k].next_u64(), "{first} {k}");
                }
            }
        }
    }
}
