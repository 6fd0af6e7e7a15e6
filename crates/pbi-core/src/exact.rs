//! Exact propagation of `ẋ = A x + b` between events.
//!
//! With `x = x_eq + x̃`, `x̃(t) = e^{A t} x̃(0)`. Two ways:
//!
//! * [`Modal`]: the eigen-decomposition `A = V Λ V⁻¹` (computed once per configuration). In
//!   modal coordinates `q = V⁻¹ x̃` the state moves as `q ← q ⊙ e^{λΔt}` a sample, and an
//!   output channel `c·x` is `Σ Re(gⱼ qⱼ)` with `g = c V`. Of each complex-conjugate pair only
//!   one member is kept, with weight 2. Output channels are formed directly in modal
//!   coordinates, O(states) per channel and sample: each term `Re(gⱼ qⱼ)` follows a real
//!   two-term recurrence, two flops a sample ([`ModalChannel`]).
//! * [`Dense`]: the matrix exponential `Φ = e^{AΔt}` (nalgebra's Padé scaling-and-squaring),
//!   O(states²) per sample: the reference, and the fallback where the eigenvectors are
//!   ill-conditioned.

use nalgebra::{Complex, DMatrix, DVector};

mod update;
pub use update::RankTwo;

type C64 = Complex<f64>;

/// Largest accepted residual of the eigen-decomposition, relative (see [`Modal::new`]).
pub const EIGEN_TOLERANCE: f64 = 1e-9;

/// The eigen-decomposition of one configuration's A.
#[derive(Debug, Clone)]
pub struct Modal {
    /// Kept eigenvalues λ [1/s]: one per conjugate pair (Im > 0) and the real ones.
    pub lambda: Vec<C64>,
    /// 2 for a pair, 1 for a real eigenvalue.
    pub weight: Vec<f64>,
    /// Right eigenvectors of the kept eigenvalues, column j at `v[j·N..(j+1)·N]`.
    v: Split,
    /// Rows of V⁻¹ for the kept eigenvalues, row j at `w[j·N..(j+1)·N]`.
    w: Split,
    /// Size N of the state.
    size: usize,
    /// Largest of ‖Avⱼ − λⱼvⱼ‖/(|λⱼ| ‖vⱼ‖) over the eigenpairs and ‖V V⁻¹ − I‖ (max norms,
    /// scaled coordinates).
    pub residual: f64,
}

impl Modal {
    /// Decomposes `a`, in the coordinates scaled by `scale` (`x_s = S x`, `S = diag(scale)`),
    /// where a well-balanced `S A S⁻¹` is decomposed accurately: `V = S⁻¹ V_s`, `V⁻¹ = V_s⁻¹ S`.
    /// `None` when the decomposition fails or its residual exceeds [`EIGEN_TOLERANCE`] (nearly
    /// defective A): the caller then uses [`Dense`].
    pub fn new(a: &DMatrix<f64>, scale: &DVector<f64>) -> Option<Modal> {
        let n = a.nrows();
        let a = &DMatrix::from_fn(n, n, |i, j| a[(i, j)] * scale[i] / scale[j]);
        let evd = fe_beam::dense::faer_view(a).eigen().ok()?;
        let (u, s) = (evd.U(), evd.S().column_vector());
        let vinv = u.partial_piv_lu();
        let winv = faer::linalg::solvers::DenseSolveCore::inverse(&vinv);
        let norm_a = a
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let ac = faer::Mat::from_fn(n, n, |i, j| faer::c64::new(a[(i, j)], 0.0));
        let av = &ac * u;
        let vv = u * &winv;
        // The largest moduli, compared squared (a square root per entry cost 8 % of a crowd's
        // run).
        let (mut av_residual, mut vv_residual) = (0.0f64, 0.0f64);
        // Each eigenpair against its own eigenvalue (u's columns have unit norm; floored at
        // 1e-6 ‖A‖): against ‖A‖ alone, near-defective pairs of identical walkers' slow modes
        // passed with errors of 1e-8 of their own, and a crowd's response was 6.5e-8 of its
        // peak from the matrix exponential's (`benches/examples/identical.rs`).
        for j in 0..n {
            let magnitude = s[j].norm_sqr().max((1e-6 * norm_a).powi(2));
            for i in 0..n {
                let r = av[(i, j)] - u[(i, j)] * s[j];
                av_residual = av_residual.max(r.norm_sqr() / magnitude);
                let e = vv[(i, j)] - faer::c64::new(f64::from(i == j), 0.0);
                vv_residual = vv_residual.max(e.norm_sqr());
            }
        }
        let residual = av_residual.sqrt().max(vv_residual.sqrt());
        fe_beam::simd::clear_upper_state();
        if !(residual <= EIGEN_TOLERANCE) {
            return None;
        }
        let lambda_max = s.iter().fold(0.0f64, |m, l| m.max(l.norm()));
        let tol = 1e-12 * lambda_max;
        let positive = (0..n).filter(|&j| s[j].im > tol).count();
        let negative = (0..n).filter(|&j| s[j].im < -tol).count();
        let pair_up = positive == negative;
        let kept: Vec<usize> = (0..n).filter(|&j| !pair_up || s[j].im >= -tol).collect();
        let mut modal = Modal {
            lambda: Vec::with_capacity(kept.len()),
            weight: Vec::with_capacity(kept.len()),
            v: Split::with_capacity(kept.len() * n),
            w: Split::with_capacity(kept.len() * n),
            size: n,
            residual,
        };
        for &j in &kept {
            modal.lambda.push(C64::new(s[j].re, s[j].im));
            modal
                .weight
                .push(if pair_up && s[j].im > tol { 2.0 } else { 1.0 });
            let v: Vec<C64> = (0..n)
                .map(|i| C64::new(u[(i, j)].re, u[(i, j)].im) / scale[i])
                .collect();
            let w: Vec<C64> = (0..n)
                .map(|i| C64::new(winv[(j, i)].re, winv[(j, i)].im) * scale[i])
                .collect();
            modal.v.extend_from_slice(&v);
            modal.w.extend_from_slice(&w);
        }
        Some(modal)
    }

    /// An empty decomposition of a state of `size`, to be filled by [`Modal::push`].
    pub(crate) fn with_capacity(size: usize, kept: usize) -> Modal {
        Modal {
            lambda: Vec::with_capacity(kept),
            weight: Vec::with_capacity(kept),
            v: Split::with_capacity(kept * size),
            w: Split::with_capacity(kept * size),
            size,
            residual: 0.0,
        }
    }

    /// Adds a kept eigenvalue with its right eigenvector and its row of V⁻¹.
    pub(crate) fn push(&mut self, lambda: C64, weight: f64, v: &[C64], w: &[C64]) {
        self.lambda.push(lambda);
        self.weight.push(weight);
        self.v.extend_from_slice(v);
        self.w.extend_from_slice(w);
    }

    /// An empty decomposition of a state of `size` whose storage for `kept` eigenvalues is
    /// zeroed at once, to be filled by [`Modal::push_zeroed`].
    pub(crate) fn zeroed(size: usize, kept: usize) -> Modal {
        let zeros = || Split {
            re: vec![0.0; kept * size],
            im: vec![0.0; kept * size],
        };
        Modal {
            lambda: Vec::with_capacity(kept),
            weight: Vec::with_capacity(kept),
            v: zeros(),
            w: zeros(),
            size,
            residual: 0.0,
        }
    }

    /// Adds a kept eigenvalue and returns its right eigenvector and its row of V⁻¹ to be
    /// filled in place, as real and imaginary parts `[v_re, v_im, w_re, w_im]` (zeroed: by
    /// [`Modal::zeroed`] or here).
    pub(crate) fn push_zeroed(&mut self, lambda: C64, weight: f64) -> [&mut [f64]; 4] {
        let start = self.lambda.len() * self.size;
        let end = start + self.size;
        self.lambda.push(lambda);
        self.weight.push(weight);
        for part in [
            &mut self.v.re,
            &mut self.v.im,
            &mut self.w.re,
            &mut self.w.im,
        ] {
            if part.len() < end {
                part.resize(end, 0.0);
            }
        }
        [
            &mut self.v.re[start..end],
            &mut self.v.im[start..end],
            &mut self.w.re[start..end],
            &mut self.w.im[start..end],
        ]
    }

    /// Checks that `V V⁻¹ x = x` for a fixed pseudo-random state `x` of unit scaled size (a
    /// missing, doubled or inaccurate eigenpair fails it) and sets the residual to the larger
    /// of that error and `residual`; `None` above `tolerance`.
    pub(crate) fn finish_checked(
        mut self,
        scale: &DVector<f64>,
        residual: f64,
        tolerance: f64,
    ) -> Option<Modal> {
        // Storage zeroed for more eigenvalues than were pushed is not theirs.
        let filled = self.lambda.len() * self.size;
        for part in [
            &mut self.v.re,
            &mut self.v.im,
            &mut self.w.re,
            &mut self.w.im,
        ] {
            part.truncate(filled);
        }
        self.residual = residual.max(self.reconstruction_error(scale));
        (self.residual <= tolerance).then_some(self)
    }

    /// `‖V V⁻¹ x − x‖ / ‖x‖` in scaled coordinates (max norms) for a fixed pseudo-random
    /// state `x` (a Weyl sequence: deterministic, with no two entries alike).
    pub(crate) fn reconstruction_error(&self, scale: &DVector<f64>) -> f64 {
        let xs = DVector::from_fn(self.size, |i, _| {
            ((i as f64 + 1.0) * 0.618_033_988_749_894_9).fract() - 0.5
        });
        let x = xs.component_div(scale);
        let back = self.from_modal(&self.to_modal(&x));
        (back - &x)
            .component_mul(scale)
            .iter()
            .fold(0.0f64, |m, e| m.max(e.abs()))
            / xs.iter().fold(0.0f64, |m, e| m.max(e.abs()))
    }

    /// Number of kept eigenvalues.
    pub fn len(&self) -> usize {
        self.lambda.len()
    }

    /// `true` when no eigenvalue is kept.
    pub fn is_empty(&self) -> bool {
        self.lambda.is_empty()
    }

    /// Modal coordinates `q = V⁻¹ x̃` of the kept eigenvalues.
    pub fn to_modal(&self, x: &DVector<f64>) -> Vec<C64> {
        self.w.dots(self.size, x.as_slice())
    }

    /// The state `x̃ = Σ weightⱼ Re(vⱼ qⱼ)`.
    pub fn from_modal(&self, q: &[C64]) -> DVector<f64> {
        let mut x = vec![0.0; self.size];
        let columns = self
            .v
            .re
            .chunks_exact(self.size)
            .zip(self.v.im.chunks_exact(self.size));
        for (j, (re, im)) in columns.enumerate() {
            let qj = q[j] * self.weight[j];
            axpy2(&mut x, qj.re, re, -qj.im, im);
        }
        DVector::from_vec(x)
    }

    /// `q ← q ⊙ e^{λτ}`.
    pub fn advance(&self, q: &mut [C64], tau: f64) {
        for (qj, l) in q.iter_mut().zip(&self.lambda) {
            *qj *= (l * tau).exp();
        }
    }

    /// The modal weights `g = weight ⊙ (c V)` of an output row `c`, formed from the nonzero
    /// entries of `c` alone when they are few.
    pub fn output_weights(&self, c: &DVector<f64>) -> Vec<C64> {
        let nonzero: Vec<usize> = (0..self.size).filter(|&i| c[i] != 0.0).collect();
        let mut g = if 4 * nonzero.len() < self.size {
            (0..self.len())
                .map(|j| {
                    let (re, im) = (&self.v.re[j * self.size..], &self.v.im[j * self.size..]);
                    nonzero.iter().fold(C64::default(), |s, &i| {
                        s + C64::new(re[i] * c[i], im[i] * c[i])
                    })
                })
                .collect()
        } else {
            self.v.dots(self.size, c.as_slice())
        };
        for (g, w) in g.iter_mut().zip(&self.weight) {
            *g *= *w;
        }
        g
    }

    /// The modal weights of the row `rᵀA`, the rate of the state row `r`: `A V = V Λ` makes
    /// them `weight ⊙ (r V) ⊙ λ`, from the few entries of r rather than the dense `rᵀA`.
    pub fn rate_weights(&self, r: &DVector<f64>) -> Vec<C64> {
        let mut g = self.output_weights(r);
        for (g, l) in g.iter_mut().zip(&self.lambda) {
            *g *= *l;
        }
        g
    }
}

/// Complex vectors stored as their real and imaginary parts apart, so that products with real
/// vectors run in SIMD lanes.
#[derive(Debug, Clone, Default)]
struct Split {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Split {
    /// The products with `x` of each `size`-long vector (AVX2 where the processor has it).
    fn dots(&self, size: usize, x: &[f64]) -> Vec<C64> {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2_fma() {
            // SAFETY: `simd` runs it only where the processor has the features it is compiled for.
            return unsafe { dots_avx2(&self.re, &self.im, size, x) };
        }
        dots_lanes(&self.re, &self.im, size, x)
    }

    fn zeros(n: usize) -> Split {
        Split {
            re: vec![0.0; n],
            im: vec![0.0; n],
        }
    }

    fn with_capacity(n: usize) -> Split {
        Split {
            re: Vec::with_capacity(n),
            im: Vec::with_capacity(n),
        }
    }
}

impl Split {
    fn extend_from_slice(&mut self, z: &[C64]) {
        self.re.extend(z.iter().map(|z| z.re));
        self.im.extend(z.iter().map(|z| z.im));
    }
}

/// `x ← x + α a + β b` (AVX2 where the processor has it).
fn axpy2(x: &mut [f64], alpha: f64, a: &[f64], beta: f64, b: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2_fma() {
        // SAFETY: `simd` runs it only where the processor has the features it is compiled for.
        return unsafe { axpy2_avx2(x, alpha, a, beta, b) };
    }
    axpy2_lanes(x, alpha, a, beta, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn axpy2_avx2(x: &mut [f64], alpha: f64, a: &[f64], beta: f64, b: &[f64]) {
    axpy2_lanes(x, alpha, a, beta, b)
}

#[inline(always)]
fn axpy2_lanes(x: &mut [f64], alpha: f64, a: &[f64], beta: f64, b: &[f64]) {
    let n = x.len();
    let (a, b) = (&a[..n], &b[..n]);
    for i in 0..n {
        x[i] += alpha * a[i] + beta * b[i];
    }
}

/// The products `(re_j · x, im_j · x)` of each `size`-long vector j with `x`, with four
/// partial sums each (which the compiler keeps in SIMD registers).
#[inline(always)]
fn dots_lanes(re: &[f64], im: &[f64], size: usize, x: &[f64]) -> Vec<C64> {
    let x = &x[..size];
    let split = size - size % 4;
    let count = re.len() / size;
    let mut out = Vec::with_capacity(count);
    for j in 0..count {
        let (re, im) = (&re[j * size..(j + 1) * size], &im[j * size..(j + 1) * size]);
        let (mut ar, mut ai) = ([0.0; 4], [0.0; 4]);
        let mut c = 0;
        while c < split {
            for l in 0..4 {
                ar[l] += re[c + l] * x[c + l];
                ai[l] += im[c + l] * x[c + l];
            }
            c += 4;
        }
        let (mut tr, mut ti) = (0.0, 0.0);
        for i in split..size {
            tr += re[i] * x[i];
            ti += im[i] * x[i];
        }
        out.push(C64::new(
            (ar[0] + ar[1]) + (ar[2] + ar[3]) + tr,
            (ai[0] + ai[1]) + (ai[2] + ai[3]) + ti,
        ));
    }
    out
}

/// [`dots_lanes`] in AVX2 intrinsics (the compiler's own vectorisation of it shuffles and
/// spills); the same products and sums in the same order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dots_avx2(re: &[f64], im: &[f64], size: usize, x: &[f64]) -> Vec<C64> {
    use std::arch::x86_64::*;
    let x = &x[..size];
    let split = size - size % 4;
    let count = re.len() / size;
    assert!(re.len() == count * size && im.len() == count * size);
    let sum = |v: __m256d| {
        let mut a = [0.0; 4];
        // SAFETY: `a` holds four f64.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
        (a[0] + a[1]) + (a[2] + a[3])
    };
    let mut out = Vec::with_capacity(count);
    for j in 0..count {
        let (re, im) = (&re[j * size..(j + 1) * size], &im[j * size..(j + 1) * size]);
        let (mut ar, mut ai) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for c in (0..split).step_by(4) {
            // SAFETY: c + 4 ≤ split ≤ size, the length of `re`, `im` and `x`.
            let (r, i, xv) = unsafe {
                (
                    _mm256_loadu_pd(re.as_ptr().add(c)),
                    _mm256_loadu_pd(im.as_ptr().add(c)),
                    _mm256_loadu_pd(x.as_ptr().add(c)),
                )
            };
            ar = _mm256_add_pd(ar, _mm256_mul_pd(r, xv));
            ai = _mm256_add_pd(ai, _mm256_mul_pd(i, xv));
        }
        let (mut tr, mut ti) = (0.0, 0.0);
        for c in split..size {
            tr += re[c] * x[c];
            ti += im[c] * x[c];
        }
        out.push(C64::new(sum(ar) + tr, sum(ai) + ti));
    }
    out
}

/// Lanes of the sample kernel.
const LANES: usize = 4;

/// Four eigenvalues' worth of the sample recurrence: the terms `yₛ₋₁`, `yₛ` and its
/// coefficients `2 Re μ`, `|μ|²` (see [`ModalChannel`]).
#[derive(Debug, Clone, Copy, Default)]
struct Lane {
    previous: [f64; LANES],
    current: [f64; LANES],
    twice_re: [f64; LANES],
    norm2: [f64; LANES],
}

/// One output channel in modal coordinates, laid out for the sample loop: `zⱼ = gⱼ qⱼ(t)`, the
/// per-sample factors `μⱼ = e^{λⱼ Δt}` and the output `offset + Σⱼ Re(zⱼ μⱼˢ)`.
///
/// Within a block of 512 samples each term `yₛ = Re(zⱼ μⱼˢ)` follows the real
/// recurrence `yₛ₊₁ = 2 Re(μⱼ) yₛ − |μⱼ|² yₛ₋₁` (whose characteristic roots are μⱼ and its
/// conjugate): two flops a term and sample instead of a complex product's four. A rounding
/// error made at sample m reaches sample s multiplied by `|μ|^{s−m} sin((s−m)θ)/sin θ`
/// (θ = arg μ), at most `s − m`, so each block starts again from the complex `zⱼ`, carried from
/// block to block by `μⱼ⁵¹²`: the error stays below about 512² roundings of the terms'
/// size whatever the record's length and the modes' frequencies (tested).
#[derive(Debug, Clone, Default)]
pub struct ModalChannel {
    lanes: Vec<Lane>,
    z: Vec<C64>,
    mu: Vec<C64>,
    /// `μ^BLOCK`.
    leap: Vec<C64>,
    acc: Vec<[f64; LANES]>,
}

impl ModalChannel {
    /// Prepares `z = g ⊙ q` and `μ`; the buffers are reused between calls.
    pub fn load(&mut self, g: &[C64], q: &[C64], mu: &[C64]) {
        self.z.clear();
        self.z.extend(g.iter().zip(q).map(|(g, q)| g * q));
        self.mu.clear();
        self.mu.extend_from_slice(&mu[..g.len()]);
        self.leap.clear();
        // μ^BLOCK by squaring (BLOCK is a power of two).
        self.leap.extend(
            self.mu
                .iter()
                .map(|&m| (0..BLOCK.trailing_zeros()).fold(m, |p, _| p * p)),
        );
        self.lanes.clear();
        self.lanes.resize(g.len().div_ceil(LANES), Lane::default());
        for (j, m) in self.mu.iter().enumerate() {
            let lane = &mut self.lanes[j / LANES];
            lane.twice_re[j % LANES] = 2.0 * m.re;
            lane.norm2[j % LANES] = m.norm_sqr();
        }
    }

    /// Writes `offset + Σ Re(zⱼ μⱼˢ)` to the element s of `out`, and leaves `z` advanced to the
    /// start of the block after the last (call [`ModalChannel::load`] before each run). No
    /// allocation once the buffers have grown; O(states) per sample. Uses AVX-512 or AVX2/FMA
    /// where the processor has them (detected at run time).
    pub fn run(&mut self, offset: f64, out: &mut [f64]) {
        let kernel = Kernel::available(self.lanes.len(), crate::simd::in_use())
            .next()
            .unwrap_or(Kernel::Portable);
        self.run_with(kernel, offset, out);
    }

    /// [`ModalChannel::run`] with this kernel, one of [`Kernel::available`].
    fn run_with(&mut self, kernel: Kernel, offset: f64, out: &mut [f64]) {
        // Block by block through a block-sized accumulator, which stays in the L1 cache (one
        // for the whole record would be 32 bytes a sample, fresh pages on a cold run); every
        // element is written by the first group of lanes before it is read.
        self.acc.resize(BLOCK.min(out.len()), [0.0; LANES]);
        for chunk in out.chunks_mut(BLOCK) {
            for (j, (z, m)) in self.z.iter().zip(&self.mu).enumerate() {
                let lane = &mut self.lanes[j / LANES];
                lane.previous[j % LANES] = z.re;
                lane.current[j % LANES] = z.re * m.re - z.im * m.im;
            }
            let acc = &mut self.acc[..chunk.len()];
            match kernel {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `available` lists it only where the processor has its features.
                Kernel::Avx512 => unsafe { avx512::run(&self.lanes, acc, offset, chunk) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above.
                Kernel::Avx2 => unsafe { run_avx2(&self.lanes, acc, offset, chunk) },
                Kernel::Portable => {
                    run_block::<false>(&self.lanes, acc);
                    finish(offset, acc, chunk);
                }
            }
            for (z, leap) in self.z.iter_mut().zip(&self.leap) {
                *z *= leap;
                if z.re.abs() < FLUSH && z.im.abs() < FLUSH {
                    *z = C64::new(0.0, 0.0);
                }
            }
        }
    }
}

/// The sample loop's instruction set, chosen at run time.
#[derive(Debug, Clone, Copy)]
enum Kernel {
    #[cfg(target_arch = "x86_64")]
    Avx512,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    Portable,
}

impl Kernel {
    /// The kernels these instruction sets can run for this many lanes, fastest first (the
    /// portable one always, last).
    fn available(lanes: usize, sets: crate::simd::InstructionSets) -> impl Iterator<Item = Kernel> {
        #[cfg(target_arch = "x86_64")]
        let fast = {
            let avx512 = (1..=2 * avx512::PAIRS).contains(&lanes) && sets.avx512;
            let avx2 = sets.avx2_fma;
            [
                avx512.then_some(Kernel::Avx512),
                avx2.then_some(Kernel::Avx2),
            ]
        };
        #[cfg(not(target_arch = "x86_64"))]
        let fast: [Option<Kernel>; 0] = {
            let _ = (lanes, sets);
            []
        };
        fast.into_iter().flatten().chain([Kernel::Portable])
    }
}

/// `out[s] = offset + Σ_lanes acc[s]`.
#[inline(always)]
fn finish(offset: f64, acc: &[[f64; LANES]], out: &mut [f64]) {
    for (o, a) in out.iter_mut().zip(acc) {
        *o = offset + ((a[0] + a[1]) + (a[2] + a[3]));
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2(lanes: &[Lane], acc: &mut [[f64; LANES]], offset: f64, out: &mut [f64]) {
    run_block::<true>(lanes, acc);
    finish(offset, acc, out);
}

/// Values below this magnitude are flushed to zero between blocks of samples: a fast, lightly
/// damped mode decays through the subnormal range over a long free vibration, and subnormal
/// arithmetic is two orders of magnitude slower (measured: 80 DOFs ran 11× slower than 40).
const FLUSH: f64 = 1e-280;

/// Samples per block: between restarts of the recurrence from the complex state, and between
/// flushes. A power of two.
const BLOCK: usize = 512;

/// Lanes in flight in the sample loop: the recurrences of up to this many lanes are
/// interleaved, so that their latency is hidden and the loop is bound by throughput.
const GROUP: usize = 6;

/// The sample loop over groups of up to [`GROUP`] lanes.
#[inline(always)]
fn run_block<const FMA: bool>(lanes: &[Lane], acc: &mut [[f64; LANES]]) {
    if lanes.is_empty() {
        acc.fill([0.0; LANES]);
    }
    let mut first = true;
    for group in lanes.chunks(GROUP) {
        match group.len() {
            1 => run_group::<1, FMA>(group, acc, first),
            2 => run_group::<2, FMA>(group, acc, first),
            3 => run_group::<3, FMA>(group, acc, first),
            4 => run_group::<4, FMA>(group, acc, first),
            5 => run_group::<5, FMA>(group, acc, first),
            _ => run_group::<GROUP, FMA>(group, acc, first),
        }
        first = false;
    }
}

/// `acc[s] (=|+=) Σ_g y_g`, then `y_g ← 2 Re μ_g y_g − |μ_g|² y_g,previous`, for each sample
/// s, with the `G` lanes' terms held in registers; `first` overwrites `acc` instead of adding
/// to it.
#[inline(always)]
fn run_group<const G: usize, const FMA: bool>(
    group: &[Lane],
    acc: &mut [[f64; LANES]],
    first: bool,
) {
    let mut previous = [[0.0; LANES]; G];
    let mut current = [[0.0; LANES]; G];
    let mut twice_re = [[0.0; LANES]; G];
    let mut norm2 = [[0.0; LANES]; G];
    for (g, lane) in group.iter().enumerate() {
        (previous[g], current[g]) = (lane.previous, lane.current);
        (twice_re[g], norm2[g]) = (lane.twice_re, lane.norm2);
    }
    for s in acc.iter_mut() {
        let mut sum = [0.0; LANES];
        for g in 0..G {
            for l in 0..LANES {
                sum[l] += previous[g][l];
                let next = if FMA {
                    twice_re[g][l].mul_add(current[g][l], -(norm2[g][l] * previous[g][l]))
                } else {
                    twice_re[g][l] * current[g][l] - norm2[g][l] * previous[g][l]
                };
                previous[g][l] = current[g][l];
                current[g][l] = next;
            }
        }
        for l in 0..LANES {
            s[l] = if first { sum[l] } else { s[l] + sum[l] };
        }
    }
}

// The kernels in intrinsics, beside the portable versions above (module docs).
#[cfg(target_arch = "x86_64")]
mod avx512;

/// Dense propagation by the matrix exponential, in scaled coordinates
/// (`e^{Aτ} = S⁻¹ e^{S A S⁻¹ τ} S`).
#[derive(Debug, Clone)]
pub struct Dense {
    /// e^{S A S⁻¹ Δt} for the output step Δt.
    pub phi_step: DMatrix<f64>,
    scaled_a: DMatrix<f64>,
    scale: DVector<f64>,
    step_s: f64,
}

impl Dense {
    /// Exponentiates `a` over the output step `step_s` \[s\].
    pub fn new(a: &DMatrix<f64>, scale: &DVector<f64>, step_s: f64) -> Dense {
        let n = a.nrows();
        let scaled_a = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * scale[i] / scale[j]);
        Dense {
            phi_step: (&scaled_a * step_s).exp(),
            scaled_a,
            scale: scale.clone(),
            step_s,
        }
    }

    /// `x̃ ← e^{Aτ} x̃` (the cached Φ when τ is the output step).
    pub fn advance(&self, x: &mut DVector<f64>, tau: f64) {
        if tau == 0.0 {
            return;
        }
        let xs = x.component_mul(&self.scale);
        let next = if tau == self.step_s {
            &self.phi_step * xs
        } else {
            (&self.scaled_a * tau).exp() * xs
        };
        x.copy_from(&next.component_div(&self.scale));
    }
}

#[cfg(test)]
mod tests;
