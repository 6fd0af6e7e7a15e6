//! A guard against the SSE/AVX transition penalty.
//!
//! faer's kernels (runtime-dispatched AVX2/AVX-512) can return with the upper halves of the
//! vector registers dirty. The rest of the workspace is compiled for the baseline x86-64 target
//! (SSE2), and every SSE instruction executed in that state pays a penalty: measured here, a
//! moving-force run took 40 ms instead of 8 ms. Functions that call faer call
//! [`clear_upper_state`] before returning.

/// Executes `vzeroupper` where the processor has AVX (a no-op elsewhere).
#[inline]
pub fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        #[target_feature(enable = "avx")]
        fn zero_upper() {
            std::arch::x86_64::_mm256_zeroupper();
        }
        // SAFETY: AVX was detected at run time.
        unsafe { zero_upper() };
    }
}
