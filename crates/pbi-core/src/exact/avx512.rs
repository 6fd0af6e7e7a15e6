//! The sample loop in AVX-512 intrinsics for up to 32 eigenvalues: two lanes of four per
//! 512-bit register, all of them held in registers, with FMA. The lane sums are added in
//! another order than the AVX2 path's (rounding differs at 1e-16).

use super::{LANES, Lane, finish};
use std::arch::x86_64::*;

/// Pairs of lanes held in registers at most.
pub(super) const PAIRS: usize = 4;

#[target_feature(enable = "avx512f,avx2,fma")]
pub(super) fn run(lanes: &[Lane], acc: &mut [[f64; LANES]], offset: f64, out: &mut [f64]) {
    match lanes.len().div_ceil(2) {
        1 => pairs::<1>(lanes, acc),
        2 => pairs::<2>(lanes, acc),
        3 => pairs::<3>(lanes, acc),
        _ => pairs::<PAIRS>(lanes, acc),
    }
    finish(offset, acc, out);
}

/// Lanes 2p and 2p + 1 (zero when absent) of one field as one register.
#[target_feature(enable = "avx512f,avx2,fma")]
fn join(lo: &[f64; LANES], hi: Option<&[f64; LANES]>) -> __m512d {
    // SAFETY: each array holds four f64.
    unsafe {
        let lo = _mm256_loadu_pd(lo.as_ptr());
        let hi = hi.map_or(_mm256_setzero_pd(), |h| _mm256_loadu_pd(h.as_ptr()));
        _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo), hi)
    }
}

#[target_feature(enable = "avx512f,avx2,fma")]
fn pairs<const P: usize>(lanes: &[Lane], acc: &mut [[f64; LANES]]) {
    let zero = _mm512_setzero_pd();
    let (mut previous, mut current) = ([zero; P], [zero; P]);
    let (mut twice_re, mut norm2) = ([zero; P], [zero; P]);
    for p in 0..P {
        let (lo, hi) = (&lanes[2 * p], lanes.get(2 * p + 1));
        previous[p] = join(&lo.previous, hi.map(|h| &h.previous));
        current[p] = join(&lo.current, hi.map(|h| &h.current));
        twice_re[p] = join(&lo.twice_re, hi.map(|h| &h.twice_re));
        norm2[p] = join(&lo.norm2, hi.map(|h| &h.norm2));
    }
    for s in acc.iter_mut() {
        let mut sum = previous[0];
        for y in &previous[1..] {
            sum = _mm512_add_pd(sum, *y);
        }
        let half = _mm256_add_pd(
            _mm512_castpd512_pd256(sum),
            _mm512_extractf64x4_pd::<1>(sum),
        );
        // SAFETY: `s` holds four f64.
        unsafe { _mm256_storeu_pd(s.as_mut_ptr(), half) };
        for p in 0..P {
            let next = _mm512_fmsub_pd(
                twice_re[p],
                current[p],
                _mm512_mul_pd(norm2[p], previous[p]),
            );
            previous[p] = current[p];
            current[p] = next;
        }
    }
}
