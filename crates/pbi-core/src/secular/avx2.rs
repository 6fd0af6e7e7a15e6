//! [`pole_sums`] and [`repulsion`] in AVX2 and FMA intrinsics, four poles or roots per
//! register: the compiler's own vectorisation of the portable versions spills their seven
//! accumulators. The padding adds exactly nothing (see [`PADDING`]), so the only lane mask is
//! the skipped index. The same sums in the same order within and across lanes as the portable
//! versions, with fused multiply-adds; the portable versions are the reference of the tests.

use super::{C64, LANES, Problem, Roots, Sums};
use std::arch::x86_64::*;

/// `[Σa, Σb, Σc, Σd]`, each in the order `(l0 + l1) + (l2 + l3)` of the portable versions.
#[target_feature(enable = "avx2,fma")]
fn sum4(a: __m256d, b: __m256d, c: __m256d, d: __m256d) -> [f64; LANES] {
    let ab = _mm256_hadd_pd(a, b); // [a0 + a1, b0 + b1, a2 + a3, b2 + b3]
    let cd = _mm256_hadd_pd(c, d);
    let low = _mm256_permute2f128_pd::<0x20>(ab, cd); // [a0 + a1, b0 + b1, c0 + c1, d0 + d1]
    let high = _mm256_permute2f128_pd::<0x31>(ab, cd);
    lanes(_mm256_add_pd(low, high))
}

#[target_feature(enable = "avx2,fma")]
fn lanes(v: __m256d) -> [f64; LANES] {
    let mut a = [0.0; LANES];
    // SAFETY: `a` holds four f64.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    a
}

#[target_feature(enable = "avx2,fma")]
pub(super) fn pole_sums(problem: &Problem, skip: usize, z: C64) -> Sums {
    let (zr, zi) = (_mm256_set1_pd(z.re), _mm256_set1_pd(z.im));
    let ar = _mm256_set1_pd(z.re * z.re - z.im * z.im);
    let ai = _mm256_set1_pd(2.0 * z.re * z.im);
    let (two_zr, ei) = (_mm256_set1_pd(2.0 * z.re), _mm256_set1_pd(2.0 * z.im));
    let (one, sign) = (_mm256_set1_pd(1.0), _mm256_set1_pd(-0.0));
    // usize::MAX (no pole skipped) is no index as f64 either.
    let skip = _mm256_set1_pd(skip as f64);
    let step = _mm256_set1_pd(LANES as f64);
    let zero = _mm256_setzero_pd();
    let mut j = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    let (mut s_r, mut s_i, mut ds_r, mut ds_i) = (zero, zero, zero, zero);
    let (mut lp_r, mut lp_i, mut abs) = (zero, zero, zero);
    let (mut best, mut at) = (zero, _mm256_set1_pd(-1.0));
    for base in (0..problem.omega2.len()).step_by(LANES) {
        // SAFETY: the pole data are padded to whole lanes.
        let (om2, dmp, psi2) = unsafe {
            (
                _mm256_loadu_pd(problem.omega2.as_ptr().add(base)),
                _mm256_loadu_pd(problem.damping.as_ptr().add(base)),
                _mm256_loadu_pd(problem.psi2.as_ptr().add(base)),
            )
        };
        // δ = z² + d z + ω², δ' = 2z + d, 1/δ = conj(δ)/|δ|².
        let dr = _mm256_add_pd(_mm256_fmadd_pd(dmp, zr, ar), om2);
        let di = _mm256_fmadd_pd(dmp, zi, ai);
        let er = _mm256_add_pd(two_zr, dmp);
        let inv = _mm256_div_pd(one, _mm256_fmadd_pd(dr, dr, _mm256_mul_pd(di, di)));
        let closeness = _mm256_mul_pd(_mm256_fmadd_pd(er, er, _mm256_mul_pd(ei, ei)), inv);
        let closer = _mm256_cmp_pd::<_CMP_GT_OQ>(closeness, best);
        best = _mm256_blendv_pd(best, closeness, closer);
        at = _mm256_blendv_pd(at, j, closer);
        let r = _mm256_andnot_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(j, skip), inv);
        j = _mm256_add_pd(j, step);
        let (ir, ii) = (
            _mm256_mul_pd(dr, r),
            _mm256_xor_pd(_mm256_mul_pd(di, r), sign),
        );
        // t = ψ²/δ, u = δ'/δ.
        let (tr, ti) = (_mm256_mul_pd(psi2, ir), _mm256_mul_pd(psi2, ii));
        let ur = _mm256_fmsub_pd(er, ir, _mm256_mul_pd(ei, ii));
        let ui = _mm256_fmadd_pd(er, ii, _mm256_mul_pd(ei, ir));
        s_r = _mm256_add_pd(s_r, tr);
        s_i = _mm256_add_pd(s_i, ti);
        ds_r = _mm256_sub_pd(ds_r, _mm256_fmsub_pd(tr, ur, _mm256_mul_pd(ti, ui)));
        ds_i = _mm256_sub_pd(ds_i, _mm256_fmadd_pd(tr, ui, _mm256_mul_pd(ti, ur)));
        lp_r = _mm256_add_pd(lp_r, ur);
        lp_i = _mm256_add_pd(lp_i, ui);
        abs = _mm256_add_pd(
            abs,
            _mm256_add_pd(_mm256_andnot_pd(sign, tr), _mm256_andnot_pd(sign, ti)),
        );
    }
    let [s_r, s_i, ds_r, ds_i] = sum4(s_r, s_i, ds_r, ds_i);
    let [lp_r, lp_i, abs, _] = sum4(lp_r, lp_i, abs, zero);
    Sums {
        terms: [
            C64::new(s_r, s_i),
            C64::new(ds_r, ds_i),
            C64::new(lp_r, lp_i),
        ],
        magnitude: abs,
        nearest: nearest_of_lanes(best, at),
    }
}

/// [`super::nearest_of_lanes`] in registers: the largest closeness over the lanes, then the
/// lowest index among the lanes that hold it. A lane holds an index exactly when its
/// closeness is above 0.
#[target_feature(enable = "avx2,fma")]
fn nearest_of_lanes(best: __m256d, at: __m256d) -> Option<usize> {
    let swap_pairs = |v| _mm256_permute4x64_pd::<0b01_00_11_10>(v);
    let swap_neighbours = |v| _mm256_permute_pd::<0b0101>(v);
    let most = _mm256_max_pd(best, swap_pairs(best));
    let most = _mm256_max_pd(most, swap_neighbours(most));
    let holders = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_EQ_OQ>(best, most),
        _mm256_cmp_pd::<_CMP_GT_OQ>(best, _mm256_setzero_pd()),
    );
    let index = _mm256_blendv_pd(_mm256_set1_pd(f64::INFINITY), at, holders);
    let index = _mm256_min_pd(index, swap_pairs(index));
    let index = _mm256_min_pd(index, swap_neighbours(index));
    let index = _mm256_cvtsd_f64(index);
    // Indices are small whole numbers, exact as f64.
    index.is_finite().then_some(index as usize)
}

#[target_feature(enable = "avx2,fma")]
pub(super) fn repulsion(roots: &Roots, i: usize, z: C64) -> C64 {
    let (zr, zi) = (_mm256_set1_pd(z.re), _mm256_set1_pd(z.im));
    let one = _mm256_set1_pd(1.0);
    let own = _mm256_set1_pd(i as f64);
    let step = _mm256_set1_pd(LANES as f64);
    let zero = _mm256_setzero_pd();
    let mut j = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    let (mut acc_r, mut acc_i) = (zero, zero);
    for base in (0..roots.re.len()).step_by(LANES) {
        // SAFETY: the roots are padded to whole lanes.
        let (re, im, pair) = unsafe {
            (
                _mm256_loadu_pd(roots.re.as_ptr().add(base)),
                _mm256_loadu_pd(roots.im.as_ptr().add(base)),
                _mm256_loadu_pd(roots.pair.as_ptr().add(base)),
            )
        };
        let other = _mm256_cmp_pd::<_CMP_NEQ_OQ>(j, own);
        // Not only a zero numerator: z − z̄ⱼ is 0 where a free root meets its conjugate.
        let paired = _mm256_and_pd(other, _mm256_cmp_pd::<_CMP_NEQ_OQ>(pair, zero));
        j = _mm256_add_pd(j, step);
        // z − zⱼ and z − z̄ⱼ share the real part.
        let (dr, di, ci) = (
            _mm256_sub_pd(zr, re),
            _mm256_sub_pd(zi, im),
            _mm256_add_pd(zi, im),
        );
        let dr2 = _mm256_mul_pd(dr, dr);
        let r1 = _mm256_and_pd(_mm256_div_pd(one, _mm256_fmadd_pd(di, di, dr2)), other);
        let r2 = _mm256_and_pd(_mm256_div_pd(pair, _mm256_fmadd_pd(ci, ci, dr2)), paired);
        acc_r = _mm256_add_pd(acc_r, _mm256_fmadd_pd(dr, r1, _mm256_mul_pd(dr, r2)));
        acc_i = _mm256_sub_pd(acc_i, _mm256_fmadd_pd(di, r1, _mm256_mul_pd(ci, r2)));
    }
    let [re, im, _, _] = sum4(acc_r, acc_i, zero, zero);
    C64::new(re, im)
}
