//! Which instruction set the hot kernels use, decided once per process.
//!
//! The fast kernels (the modal sample loop in [`crate::exact`], the secular equation's pole
//! sums, repulsion and eigenvectors in [`crate::secular`], the projections' dot products) each
//! sit beside the portable version they must equal, and each has a parity test against it.
//! They are chosen here, from what the processor has (detected once, at the first call), unless
//! the environment variable `PBI_SIMD=portable` forces the portable path, which the tests use
//! to run the whole solver without intrinsics (`.ci/run` runs every test both ways).

use std::sync::OnceLock;

/// The instruction sets the kernels can use on this machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InstructionSets {
    /// AVX2 with FMA.
    pub avx2_fma: bool,
    /// AVX-512F (with AVX2 and FMA).
    pub avx512: bool,
}

impl InstructionSets {
    /// Only the portable kernels.
    pub const PORTABLE: InstructionSets = InstructionSets {
        avx2_fma: false,
        avx512: false,
    };

    /// What this processor has.
    pub fn detected() -> InstructionSets {
        #[cfg(target_arch = "x86_64")]
        {
            let avx2_fma = std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma");
            InstructionSets {
                avx2_fma,
                avx512: avx2_fma && std::arch::is_x86_feature_detected!("avx512f"),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        InstructionSets::PORTABLE
    }
}

/// The instruction sets the kernels use in this process: the detected ones, or none when
/// `PBI_SIMD=portable` (any other value of `PBI_SIMD` is ignored, as is its absence).
pub fn in_use() -> InstructionSets {
    static CHOSEN: OnceLock<InstructionSets> = OnceLock::new();
    *CHOSEN.get_or_init(|| match std::env::var("PBI_SIMD").as_deref() {
        Ok("portable") => InstructionSets::PORTABLE,
        _ => InstructionSets::detected(),
    })
}

/// Whether the AVX2 + FMA kernels run.
#[inline]
pub(crate) fn avx2_fma() -> bool {
    in_use().avx2_fma
}
