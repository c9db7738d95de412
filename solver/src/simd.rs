//! Loops compiled for AVX2 where the CPU has it, chosen at run time.
//!
//! The crate is built for the baseline x86-64 target (SSE2: two f64 lanes),
//! so that one binary runs on every x86-64 machine. [`avx2_variant!`]
//! defines a function that runs an `#[inline(always)]` function compiled
//! with AVX2 enabled (four f64 lanes) when the CPU supports it, and as the
//! baseline code otherwise. FMA is *not* enabled: a vectorised loop then
//! rounds every operation as the scalar code does (IEEE multiplications,
//! additions, divisions, square roots and min/max lane by lane; the compiler
//! does not reassociate), so both paths give the same bits. The multigrid
//! kernels and `elementary`'s batch ln/exp use explicit AVX2 intrinsics
//! instead; this is for plain loops over slices that the compiler
//! vectorises by itself.

/// `avx2_variant!(vis fn name = body(arg: Type, ...) -> Ret);` defines `name`
/// with `body`'s arguments: it calls `body` (which must be
/// `#[inline(always)]`, so that it is compiled into each caller) from a
/// function compiled with AVX2 where the CPU has it (one cached detection
/// per call), else directly.
macro_rules! avx2_variant {
    ($(#[$attr:meta])* $vis:vis fn $name:ident = $body:ident ($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)?) => {
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                /// `body` compiled with AVX2 (no FMA).
                ///
                /// # Safety
                /// The CPU must support AVX2.
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx2($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU supports AVX2 (checked just above).
                    return unsafe { avx2($($arg),*) };
                }
            }
            $body($($arg),*)
        }
    };
}
pub(crate) use avx2_variant;

/// `avx2_fn! { vis fn name(arg: Type, ...) -> Ret { body } }` defines `name`
/// with that body, run as [`avx2_variant!`] runs its function: compiled with
/// AVX2 where the CPU has it. For a function whose arguments are plain
/// names, so that its signature is written once.
macro_rules! avx2_fn {
    ($(#[$attr:meta])* $vis:vis fn $name:ident ($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn body($($arg: $ty),*) $(-> $ret)? $body
            $crate::simd::avx2_variant!(fn dispatched = body($($arg: $ty),*) $(-> $ret)?);
            dispatched($($arg),*)
        }
    };
}
pub(crate) use avx2_fn;

#[cfg(test)]
mod tests {
    /// A loop of multiplications, additions, divisions, square roots and
    /// maxima.
    #[inline(always)]
    fn kernel(x: &[f64], y: &[f64], out: &mut [f64]) {
        let n = out.len();
        let (x, y) = (&x[..n], &y[..n]);
        for i in 0..n {
            out[i] = ((x[i] * y[i] + 0.3) / y[i]).max(x[i]).abs().sqrt() - y[i] * 1.7;
        }
    }

    avx2_variant!(fn kernel_dispatched = kernel(x: &[f64], y: &[f64], out: &mut [f64]));

    /// The AVX2 path (where the CPU has it) gives the baseline code's bits.
    #[test]
    fn the_avx2_path_rounds_as_the_baseline() {
        let mut rng = crate::random::SplitMix64::new(3);
        let x: Vec<f64> = (0..1003).map(|_| rng.uniform() * 10.0 - 3.0).collect();
        let y: Vec<f64> = (0..1003).map(|_| rng.uniform() + 0.1).collect();
        let mut plain = vec![0.0; x.len()];
        kernel(&x, &y, &mut plain);
        let mut vector = vec![0.0; x.len()];
        kernel_dispatched(&x, &y, &mut vector);
        let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&plain), bits(&vector));
    }
}
