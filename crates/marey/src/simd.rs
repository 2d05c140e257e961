//! The instruction set of the hot loops, chosen at run time: on x86-64 CPUs with AVX2 and FMA
//! (checked once, then cached by the standard library) the runtime's per-frame work (sampling,
//! forward kinematics) runs in an AVX2 build of the same code, elsewhere in the baseline build.
//!
//! The two builds give bit for bit the same results: Rust never fuses a multiplication and an
//! addition on its own, so enabling FMA only changes the encoding (three-operand instructions,
//! broadcasts from memory), not the arithmetic. The tests check it by running both.

use std::sync::atomic::{AtomicBool, Ordering};

static PORTABLE: AtomicBool = AtomicBool::new(false);

/// Forces the baseline build (`true`) or lets the CPU choose again (`false`), for every thread:
/// for tests that compare the two builds, and for measuring what the wider instructions bring.
#[doc(hidden)]
pub fn force_portable(on: bool) {
    PORTABLE.store(on, Ordering::Relaxed);
}

/// Runs `f` in the AVX2 build where the CPU has it (the Python bindings use it too). `f` should
/// be `#[inline(always)]` (as should what it calls) so that its body is compiled into that build.
#[inline(always)]
pub fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma")]
        unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        if !PORTABLE.load(Ordering::Relaxed)
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports AVX2 and FMA, checked just above.
            return unsafe { avx2(f) };
        }
    }
    f()
}
