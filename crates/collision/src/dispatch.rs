//! Which compiled batch kernel runs: the one built for AVX2 where the processor has it, chosen at
//! run time, else the portable one.
//!
//! The workspace builds for baseline x86-64 (SSE2), so a `wide::f64x8` is four 128-bit
//! registers and every step of a kernel four instructions. The same kernel compiled for AVX2
//! does each step in two 256-bit instructions. Two things make that possible without `unsafe`
//! in this crate:
//!
//! - **A lane type the compiler vectorizes itself**, [`Flat`]: `N` plain `f64`s with every
//!   operation a loop over the lanes (as `cspace_arm::sin_cos_lanes` is written). `wide`'s types
//!   are chosen by `cfg(target_feature)` when the crate is compiled, so inside a function
//!   compiled for AVX2 they would still be SSE2 pairs; plain lanes become whatever vectors the
//!   enclosing function's target features allow (checked in the disassembly: `vmulpd`,
//!   `vdivpd`, `vcmplepd` on `ymm` registers in the AVX2 copy).
//! - **A safe dispatcher**, `pulp`'s x86-64-v3 token ([`pulp::x86::V3`]): `V3::try_new`
//!   detects the features once (cached) and `V3::vectorize` calls our kernel inside a function
//!   compiled with `target_feature(enable = "avx2", "fma", …)`; the kernel is
//!   `#[inline(always)]` down to its arithmetic, so all of it is compiled for AVX2 there. The
//!   `unsafe` of calling a target-feature function stays inside `pulp`, behind the token that
//!   proves the features present.
//!
//! # Same verdicts in every copy
//! The AVX2 copy runs the same operations per lane as the portable copy and the scalar path:
//! IEEE addition, multiplication, division and comparisons are correctly rounded element by
//! element whatever the vector width, and Rust never contracts `a * b + c` into a fused
//! multiply-add (it has no fast-math flags; an FMA happens only where `mul_add` is written, and
//! no kernel writes it), so FMA being enabled changes no bit. The batch tests run every kernel,
//! the dispatched one included, against `collides` (`batch_tests.rs`).

use crate::batch::{self, Lanes};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

/// `N` lanes of `f64` as plain numbers: every operation is a loop over the lanes, which the
/// compiler turns into the widest vector instructions the enclosing function is compiled for
/// (SSE2 pairs in the portable build, 256-bit AVX registers in the copy [`run`] picks on an
/// AVX2 processor). Masks are lanes of all-ones or all-zero bits, as `wide`'s.
///
/// `AVX2` tells apart the copy used only inside the AVX2 function: a type of its own, so that
/// every generic function and closure of the kernel instantiated with it has that one caller
/// and the compiler inlines it there (shared with the portable copy, the kernel's closures
/// were left out of line and compiled without AVX2).
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
pub(crate) struct Flat<const N: usize, const AVX2: bool = false>([f64; N]);

impl<const N: usize, const A: bool> Flat<N, A> {
    /// Lane `i` is `f(a[i], b[i])`.
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = [0.0; N];
        for (i, r) in r.iter_mut().enumerate() {
            *r = f(self.0[i], o.0[i]);
        }
        Flat(r)
    }

    /// Lane `i` is the mask of `f(a[i], b[i])`.
    #[inline(always)]
    fn mask(self, o: Self, f: impl Fn(f64, f64) -> bool) -> Self {
        self.zip(o, |a, b| f64::from_bits(if f(a, b) { u64::MAX } else { 0 }))
    }

    /// Lane `i` is `f(a[i], b[i])` on the bits.
    #[inline(always)]
    fn bitwise(self, o: Self, f: impl Fn(u64, u64) -> u64) -> Self {
        self.zip(o, |a, b| f64::from_bits(f(a.to_bits(), b.to_bits())))
    }
}

macro_rules! flat_arith {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl<const N: usize, const A: bool> $tr for Flat<N, A> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    )*};
}

flat_arith!(Add add +, Sub sub -, Mul mul *, Div div /);

impl<const N: usize, const A: bool> BitOr for Flat<N, A> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        self.bitwise(o, |a, b| a | b)
    }
}

impl<const N: usize, const A: bool> BitAnd for Flat<N, A> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        self.bitwise(o, |a, b| a & b)
    }
}

impl<const N: usize, const A: bool> Lanes for Flat<N, A> {
    const N: usize = N;
    const AVX2: bool = A;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Flat([x; N])
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Flat(std::array::from_fn(f))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self {
        self.mask(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self {
        self.mask(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self {
        self.mask(o, |a, b| a < b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self {
        self.mask(o, |a, b| a > b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self {
        self.mask(o, |a, b| a == b)
    }
    #[inline(always)]
    fn select(self, t: Self, f: Self) -> Self {
        let mut r = [0.0; N];
        for (i, r) in r.iter_mut().enumerate() {
            let m = self.0[i].to_bits();
            *r = f64::from_bits((m & t.0[i].to_bits()) | (!m & f.0[i].to_bits()));
        }
        Flat(r)
    }
    #[inline(always)]
    fn bits(self) -> u32 {
        let mut bits = 0;
        for i in 0..N {
            bits |= ((self.0[i].to_bits() >> 63) as u32) << i;
        }
        bits
    }
    // `a > b ? a : b`, as `wide`'s `max` (the SSE `maxpd`): the same number as `f64::max` for
    // the non-NaN lanes the kernels give it (up to the sign of a zero, which no kernel's
    // result depends on).
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    // An or of the lanes' bits, in halves (one vector `or` per step, then one test).
    #[inline(always)]
    fn any(self) -> bool {
        let bits = self.0.map(f64::to_bits);
        let mut v = bits;
        let mut n = N;
        while n > 1 {
            n /= 2;
            for i in 0..n {
                v[i] |= v[i + n];
            }
        }
        v[0] != 0
    }
    #[inline(always)]
    fn min_lane(self) -> f64 {
        batch::halving(self.0, |a, b| if b < a { b } else { a })
    }
    #[inline(always)]
    fn max_lane(self) -> f64 {
        batch::halving(self.0, |a, b| if b > a { b } else { a })
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = cspace_arm::sin_cos_lanes(self.0);
        (Flat(s), Flat(c))
    }
}

/// A back end's batch kernel, generic in its lane type (`collides_batch_with`).
pub(crate) trait Kernel {
    /// The verdicts of `configs` into `out` with lane groups of `L`.
    fn batch<L: Lanes>(&self, configs: &[f64], out: &mut [bool]);
}

/// Which compiled kernel a batch runs, for testing and measuring every one
/// (`collides_batch_kernel` of [`Exact`](crate::Exact) and [`CircleTree`](crate::CircleTree));
/// `collides_batch` runs [`BatchKernel::Best`].
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatchKernel {
    /// `wide::f64x2`, `f64x4` or `f64x8` lanes (2, 4 or 8; any other number is 8), compiled for
    /// the build's target (SSE2 on baseline x86-64).
    Wide(usize),
    /// [`Flat`] lanes (4 or 8; any other number is 8), compiled for the build's target.
    Flat(usize),
    /// [`Flat`] lanes (4 or 8; any other number is 8) compiled for x86-64-v3 (AVX2, FMA),
    /// where the processor has it; elsewhere the same as [`BatchKernel::Flat`].
    Avx2(usize),
    /// What `collides_batch` runs: the AVX2 kernel of [`AVX2_LANES`] lanes where the processor
    /// has AVX2, else the portable kernel of [`LANES`](crate::LANES) (in a build for AVX2,
    /// the portable kernel, which is then compiled for AVX2 itself).
    Best,
}

/// Lanes per group of the AVX2 kernel: eight, two 256-bit registers per vector. Measured
/// (`cargo run --release -p cspace-bench --example batch_lanes 20000 10`, interleaved, a
/// 2-core machine at load 13, ns per configuration; AVX2 4 / AVX2 8 lanes / portable
/// `f64x8` / one at a time): exact seed 24.6 / 17.9 / 26.7 / 39.7, clutter7 101.7 / 94.7 /
/// 131.7 / 414.8; the tree at depth 4 seed 23.6 / 17.9 / 27.0 / 47.1, clutter7 253.8 /
/// 258.6 / 352.3 / 522.0. Eight is best or level everywhere, as in the portable kernel. The
/// portable kernel keeps `wide`'s `f64x8` (the plain lanes compiled for SSE2 were slower: 29.2 and
/// 159.1 ns for exact).
pub const AVX2_LANES: usize = 8;

/// Whether this processor runs the AVX2 batch kernel (x86-64-v3: AVX2, FMA, BMI1/2, …);
/// detected once, then cached.
pub fn avx2_batches() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        pulp::x86::V3::try_new().is_some()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Work generic in its lane type, run by the compiled kernel a [`BatchKernel`] names
/// ([`run_job`]): a back end's batch ([`Kernel`]), or a rake along a line.
pub(crate) trait Job {
    /// What the work gives.
    type Output;
    /// The work with lanes `L`.
    fn run<L: Lanes>(self) -> Self::Output;
}

/// `kernel`'s batch of `configs` into `out`, as a [`Job`].
struct BatchJob<'a, K> {
    kernel: &'a K,
    configs: &'a [f64],
    out: &'a mut [bool],
}

impl<K: Kernel> Job for BatchJob<'_, K> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lanes>(self) {
        self.kernel.batch::<L>(self.configs, self.out);
    }
}

/// `job` with lanes `L`, called from inside a function compiled for x86-64-v3: `call` is
/// inlined into it, and so is the whole `#[inline(always)]` kernel.
#[cfg(target_arch = "x86_64")]
struct OnV3<J, L> {
    job: J,
    lanes: std::marker::PhantomData<L>,
}

#[cfg(target_arch = "x86_64")]
impl<J: Job, L: Lanes> pulp::NullaryFnOnce for OnV3<J, L> {
    type Output = J::Output;
    #[inline(always)]
    fn call(self) -> J::Output {
        self.job.run::<L>()
    }
}

/// `job` with `N` lanes compiled for x86-64-v3 if this processor has it, else with lanes `P`
/// compiled for the build's target.
#[inline(always)]
fn on_avx2<J: Job, const N: usize, P: Lanes>(job: J) -> J::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(v3) = pulp::x86::V3::try_new() {
        return v3.vectorize(OnV3::<J, Flat<N, true>> {
            job,
            lanes: std::marker::PhantomData,
        });
    }
    job.run::<P>()
}

/// What `collides_batch` runs. In a build for AVX2 already (`-C target-cpu=x86-64-v3` or
/// `native`), `wide`'s `f64x8` is two AVX registers and the whole kernel is compiled for them:
/// that kernel, with no detection (it measured faster than the dispatched [`Flat`] copy:
/// 15.6–15.9 against 16.8–18.2 ns per seed configuration, 80–81 against 100–111 ns on
/// clutter7, interleaved at load 8–9).
#[inline(always)]
fn best<J: Job>(job: J) -> J::Output {
    #[cfg(target_feature = "avx2")]
    return job.run::<batch::Lane>();
    #[cfg(not(target_feature = "avx2"))]
    on_avx2::<J, AVX2_LANES, batch::Lane>(job)
}

/// `kernel`'s batch by the compiled kernel `which`.
pub(crate) fn run<K: Kernel>(kernel: &K, configs: &[f64], out: &mut [bool], which: BatchKernel) {
    run_job(
        BatchJob {
            kernel,
            configs,
            out,
        },
        which,
    );
}

/// `job` by the compiled kernel `which`.
#[inline(always)]
pub(crate) fn run_job<J: Job>(job: J, which: BatchKernel) -> J::Output {
    match which {
        BatchKernel::Best => best(job),
        BatchKernel::Avx2(4) => on_avx2::<J, 4, Flat<4>>(job),
        BatchKernel::Avx2(_) => on_avx2::<J, 8, Flat<8>>(job),
        BatchKernel::Flat(4) => job.run::<Flat<4>>(),
        BatchKernel::Flat(_) => job.run::<Flat<8>>(),
        BatchKernel::Wide(2) => job.run::<wide::f64x2>(),
        BatchKernel::Wide(4) => job.run::<wide::f64x4>(),
        BatchKernel::Wide(_) => job.run::<batch::Lane>(),
    }
}
