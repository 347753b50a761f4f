//! Run-time choice of the instruction set for the hot kernels.
//!
//! The binaries are built for each target's baseline (on x86-64: SSE2), so that the CLI, the
//! Python module and the FMU load on any CPU of their platform. The few kernels the time
//! stepper spends its time in (the band solve, whose recurrences are chains of fused
//! multiply–adds, and the band products) have a second copy compiled for AVX2 + FMA, taken when
//! the CPU has both: the `multiversion` crate writes the copies and the dispatch (one cached
//! feature check a call) in safe code, which keeps `#![forbid(unsafe_code)]` (hand-written
//! `#[target_feature]` dispatch needs `unsafe`). Without hardware FMA, `f64::mul_add` is a call into the
//! runtime's exactly rounded software FMA: slower, but the same bits, so the two copies give
//! identical results. faer chooses its own kernels at run time the same way.
//!
//! VEX-encoded copies also keep the SSE/AVX transition penalty out of these loops: after faer's
//! AVX kernels, legacy-SSE code can pay for the dirty upper register state on some Intel CPUs.

/// Whether this x86-64 CPU has AVX2 and FMA (std caches the answer; one atomic load a call).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn fast_x86() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// The instruction-set extensions the hot kernels use on this CPU, for reports and benches.
pub fn kernels() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    {
        if fast_x86() {
            "AVX2+FMA"
        } else {
            "SSE2 (software FMA)"
        }
    }
    #[cfg(target_arch = "aarch64")]
    {
        "NEON+FMA"
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        "portable"
    }
}
