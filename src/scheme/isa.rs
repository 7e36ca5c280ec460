//! Kernels compiled for the widest instruction set the processor has, chosen at run time.
//!
//! The default build targets baseline x86-64 (SSE2), so that a binary runs on any x86-64
//! processor. [`widest`] runs a kernel as code compiled for AVX2 where the processor has
//! it, and as baseline code elsewhere. The arithmetic is the same operation for
//! operation: Rust contracts no multiply–add and reorders no floating-point sum, so the
//! results are identical bit for bit on either path (the test of `scheme::line` compares
//! them). What changes is the encoding: three-operand instructions and 4-wide vectors
//! for the 13-component states (`docs/performance.md`, change 22).
//!
//! The kernel's work must be inlined into it to be compiled for AVX2: the sweep's parts
//! are `#[inline(always)]`, and whatever a kernel calls without inlining runs as
//! baseline code.

/// `kernel()`, compiled for AVX2 where the processor supports it.
#[inline(always)]
pub(crate) fn widest<R>(kernel: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor supports AVX2, checked just above.
        return unsafe { avx2(kernel) };
    }
    kernel()
}

/// `kernel()` compiled for AVX2.
///
/// # Safety
/// The processor must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn avx2<R>(kernel: impl FnOnce() -> R) -> R {
    kernel()
}
