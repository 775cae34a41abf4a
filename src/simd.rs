//! Runtime choice of the vector width of the block kernels.
//!
//! The kernels are written once, as loops over the [`LANES`](crate::state::LANES) lanes of a
//! block; [`simd_kernel!`](crate::simd_kernel) compiles each one three times (baseline x86-64,
//! AVX2, AVX-512) and picks the widest the CPU supports at run time. The choice never changes a
//! result: Rust does not contract `a·b + c` into fused multiply-adds on its own, IEEE addition,
//! multiplication, division and square root round identically in every lane width, and the
//! fused multiply-adds the kernels ask for (`f64::mul_add`) round once at every level (an FMA
//! instruction on the AVX2 and AVX-512 levels, which therefore also require FMA, and the C
//! library's correctly rounded `fma` on the baseline). So all levels give the same bits (tested
//! in `tests/simd_levels.rs`). `MONOLAYER_SIMD=baseline|avx2|avx512`
//! caps the level.

use std::sync::atomic::{AtomicU8, Ordering};

/// Vector instruction set used by the kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SimdLevel {
    /// The target's baseline (SSE2 on x86-64; anything on other architectures).
    Baseline = 1,
    /// AVX2 with FMA (x86-64 only).
    Avx2 = 2,
    /// AVX-512 F/DQ/VL with FMA (x86-64 only).
    Avx512 = 3,
}

static LEVEL: AtomicU8 = AtomicU8::new(0);

fn supported() -> SimdLevel {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512dq")
            && is_x86_feature_detected!("avx512vl")
            && is_x86_feature_detected!("fma")
        {
            return SimdLevel::Avx512;
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return SimdLevel::Avx2;
        }
    }
    SimdLevel::Baseline
}

/// The level in use: the widest supported one, capped by `MONOLAYER_SIMD` or [`set_level`].
#[inline]
pub fn level() -> SimdLevel {
    match LEVEL.load(Ordering::Relaxed) {
        1 => SimdLevel::Baseline,
        2 => SimdLevel::Avx2,
        3 => SimdLevel::Avx512,
        _ => {
            let cap = match std::env::var("MONOLAYER_SIMD").as_deref() {
                Ok("baseline") | Ok("sse2") => SimdLevel::Baseline,
                Ok("avx2") => SimdLevel::Avx2,
                _ => SimdLevel::Avx512,
            };
            set_level(cap)
        }
    }
}

/// Caps the level at `cap` (never above what the CPU supports) and returns the level now in use.
pub fn set_level(cap: SimdLevel) -> SimdLevel {
    let l = cap.min(supported());
    LEVEL.store(l as u8, Ordering::Relaxed);
    l
}

/// Defines a kernel function compiled for every [`SimdLevel`] and dispatched at run time.
#[macro_export]
#[doc(hidden)]
macro_rules! simd_kernel {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($a:ident : $t:ty),* $(,)?) $(-> $r:ty)? $body:block) => {
        $(#[$m])*
        #[inline]
        $vis fn $name($($a: $t),*) $(-> $r)? {
            #[inline(always)]
            fn imp($($a: $t),*) $(-> $r)? $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
                unsafe fn avx512($($a: $t),*) $(-> $r)? { imp($($a),*) }
                #[target_feature(enable = "avx2,fma")]
                unsafe fn avx2($($a: $t),*) $(-> $r)? { imp($($a),*) }
                match $crate::simd::level() {
                    // SAFETY: `level()` never reports a feature the running CPU lacks.
                    $crate::simd::SimdLevel::Avx512 => return unsafe { avx512($($a),*) },
                    // SAFETY: as above.
                    $crate::simd::SimdLevel::Avx2 => return unsafe { avx2($($a),*) },
                    $crate::simd::SimdLevel::Baseline => {}
                }
            }
            imp($($a),*)
        }
    };
}
