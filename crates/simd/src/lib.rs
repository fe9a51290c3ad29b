//! Run-time choice of the instruction set for the hot kernels of the workspace.
//!
//! The workspace builds for the baseline target (x86-64: SSE2), so a binary runs on any CPU of
//! its architecture. A kernel declared with [`dispatched!`] is built once more for each
//! instruction set [`pulp`] knows (x86-64-v3: AVX2, four lanes and three-operand instructions)
//! and each call runs the build of [`arch`]: the best this CPU has. Rust never fuses a multiply
//! and an add by itself, and vectorizing independent lanes keeps every operation and its order,
//! so every build gives the same bits (the crates that use it test this with [`with_arch`]).
//!
//! ```
//! simd::dispatched! {
//!     /// `y += a x`.
//!     pub fn axpy['a][](y: &'a mut [f64], a: f64, x: &'a [f64]) {
//!         for (yi, xi) in y.iter_mut().zip(x) {
//!             *yi += a * xi;
//!         }
//!     }
//! }
//! let mut y = [1.0, 2.0];
//! axpy(&mut y, 2.0, &[3.0, 4.0]);
//! let mut z = [1.0, 2.0];
//! simd::with_arch(simd::baseline(), || axpy(&mut z, 2.0, &[3.0, 4.0]));
//! assert_eq!(y, [7.0, 10.0]);
//! assert_eq!(y, z);
//! ```

use std::cell::Cell;
use std::sync::OnceLock;

pub use pulp;

thread_local! {
    /// [`with_arch`]'s choice on this thread, if any.
    static OVERRIDE: Cell<Option<pulp::Arch>> = const { Cell::new(None) };
}

/// The instruction set of the dispatched kernels on this thread: [`with_arch`]'s if it is
/// running, else the best this CPU has, or the baseline when the environment variable
/// `DUALTRACK_SIMD` is `baseline` (read once; to compare the builds of whole programs).
#[inline]
pub fn arch() -> pulp::Arch {
    if let Some(a) = OVERRIDE.with(Cell::get) {
        return a;
    }
    static DETECTED: OnceLock<pulp::Arch> = OnceLock::new();
    *DETECTED.get_or_init(|| {
        if std::env::var_os("DUALTRACK_SIMD").is_some_and(|v| v == "baseline") {
            baseline()
        } else {
            pulp::Arch::new()
        }
    })
}

/// The baseline instruction set (what the target is built for).
pub fn baseline() -> pulp::Arch {
    pulp::Arch::Scalar
}

/// Whether [`arch`] has chosen anything but the baseline.
pub fn is_accelerated() -> bool {
    !matches!(arch(), pulp::Arch::Scalar)
}

/// Runs `f` with the dispatched kernels on this thread built for `arch` (threads `f` starts
/// keep the default); the previous choice is restored afterwards, also if `f` panics.
pub fn with_arch<R>(arch: pulp::Arch, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<pulp::Arch>);
    impl Drop for Restore {
        fn drop(&mut self) {
            OVERRIDE.with(|o| o.set(self.0));
        }
    }
    let _restore = Restore(OVERRIDE.with(|o| o.replace(Some(arch))));
    f()
}

/// Declares a function whose body is built for each instruction set and run in the build of
/// [`arch`] (a call costs a thread-local read, a load of the detected choice and a call that is
/// not inlined: a few nanoseconds, too much for kernels of a few dozen operations).
///
/// `fn name[lifetimes][const parameters](args) -> ret { body }`: the lifetimes the argument
/// types borrow with (named: `&'a mut [f64]`), then the `const N: usize` parameters (no type
/// parameters). Everything the body calls must be inlined into it (`#[inline(always)]`, or
/// small) to take the instruction set; a function that is called instead runs its own baseline
/// build.
///
/// Built with debug assertions (the `dev` and `test` profiles) the function is the baseline
/// build alone, whatever [`arch`] says; the tests that compare the builds bit for bit run in
/// optimized builds (`cargo test --release`).
#[macro_export]
macro_rules! dispatched {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident[$($lt:lifetime),*][$(const $c:ident: $ct:ty),*](
            $($arg:ident: $ty:ty),* $(,)?
        ) $(-> $ret:ty)? $body:block
    ) => {
        $(#[$meta])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name<$($lt,)* $(const $c: $ct),*>($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn body<$($lt,)* $(const $c: $ct),*>($($arg: $ty),*) $(-> $ret)? $body
            // Debug builds (the tests' profiles) build the baseline only: the builds per
            // instruction set are an optimization, and each is another copy of the derivative
            // passes for LLVM (most of `cargo test`'s time from a clean checkout).
            #[cfg(debug_assertions)]
            let out = body::<$($c),*>($($arg),*);
            #[cfg(not(debug_assertions))]
            let out = {
                struct Call<$($lt,)* $(const $c: $ct),*> {
                    $($arg: $ty,)*
                }
                impl<$($lt,)* $(const $c: $ct),*> $crate::pulp::WithSimd
                    for Call<$($lt,)* $($c),*>
                {
                    type Output = $crate::dispatched!(@ret $($ret)?);
                    #[inline(always)]
                    fn with_simd<S: $crate::pulp::Simd>(self, _: S) -> Self::Output {
                        body::<$($c),*>($(self.$arg),*)
                    }
                }
                $crate::arch().dispatch(Call::<$($c),*> { $($arg),* })
            };
            out
        }
    };
    (@ret) => { () };
    (@ret $ret:ty) => { $ret };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `with_arch` sets the choice on this thread only, nests, and restores the previous one
    /// when its closure returns or panics.
    #[test]
    fn with_arch_is_scoped_to_its_closure_and_thread() {
        let default = arch();
        with_arch(baseline(), || {
            assert!(!is_accelerated());
            let other = std::thread::spawn(|| matches!(arch(), pulp::Arch::Scalar))
                .join()
                .unwrap();
            assert_eq!(other, matches!(default, pulp::Arch::Scalar));
            with_arch(default, || {
                assert_eq!(is_accelerated(), !matches!(default, pulp::Arch::Scalar))
            });
            assert!(!is_accelerated());
        });
        let caught = std::panic::catch_unwind(|| with_arch(baseline(), || panic!("inside")));
        assert!(caught.is_err());
        assert_eq!(
            matches!(arch(), pulp::Arch::Scalar),
            matches!(default, pulp::Arch::Scalar)
        );
    }
}
