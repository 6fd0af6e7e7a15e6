//! The eigen-decomposition of a configuration with at most one walker on a bridge whose modal
//! damping is diagonal (proportional damping: none, Rayleigh, modal ratios), in O(k²) instead
//! of the O(k³) of a general eigen-solver.
//!
//! In the bridge's modal coordinates the coupled system is diagonal plus the walker's border.
//! With `e^{λt}` and `w = 1`, each mode follows the walker, `ηⱼ = ψⱼ g(λ) / δⱼ(λ)`, where
//! `g = k_p + c_p λ` and `δⱼ = λ² + dⱼ λ + ωⱼ²`, and the body equation becomes the secular
//! equation
//!
//! ```text
//! f(λ) = λ² + g(λ)/m_p + λ² g(λ) Σⱼ ψⱼ²/δⱼ(λ) = 0,
//! ```
//!
//! whose numerator `P(λ) = f(λ) Πⱼ δⱼ(λ)` is a monic polynomial of degree 2k + 2: the
//! characteristic polynomial of A. Its roots are found by Aberth–Ehrlich iteration (all roots
//! at once, each repelled from the others, cubic convergence) started from the uncoupled
//! bridge and walker roots, using only `P'/P`, which is O(k) to evaluate. Near a pole, `P'/P`
//! is evaluated with that pole's factor multiplied in (`δⱼ f`), which has no singularity, so a
//! root sitting on a pole (a mode with a node at the contact) is found exactly.
//!
//! Eigenvectors are then closed form. Left eigenvectors follow from the symmetry of the
//! second-order form in the coordinates `[η, u]` with `u = w + ψᵀη` the absolute body
//! displacement: `M = diag(I, m_p)`, `K = [[Ω² + k_p ψψᵀ, −k_p ψ], [−k_p ψᵀ, k_p]]` and `C`
//! alike with `D` and `c_p`; for `(λ²M + λC + K) x = 0` the left eigenvector of the first-order
//! form is `[(λM + C) x; M x]` and its product with the right one is `xᵀ(2λM + C) x`.
//!
//! Every decomposition is checked before use: the backward error of each root, and the
//! reconstruction `V V⁻¹ x = x` of a fixed pseudo-random state (which a missing or doubled root
//! fails). A decomposition that fails returns `None` and the caller uses the general solver.

use crate::exact::Modal;
use nalgebra::{Complex, DVector};

type C64 = Complex<f64>;

/// One walker's coupling to the bridge modes.
#[derive(Debug, Clone, Copy)]
pub struct WalkerCoupling<'a> {
    /// Modal participation ψ of the contact point [1/√kg].
    pub psi: &'a [f64],
    /// m_p \[kg\].
    pub mass_kg: f64,
    /// c_p [N·s/m].
    pub damping_n_s_per_m: f64,
    /// k_p [N/m].
    pub stiffness_n_per_m: f64,
}

/// Most Aberth sweeps before giving up.
const MAX_SWEEPS: usize = 60;

/// A root is converged once its correction is below this share of its magnitude: the next
/// error is then about the cube of it, far below rounding. (Looser thresholds save few
/// evaluations: with 1e-4, 27 instead of 42 for the 21 roots of the default bridge, but a
/// strongly coupled root's error then reaches 6e-9 of the spectral radius.)
const CONVERGED: f64 = 1e-8;

/// Largest accepted backward error of a root and reconstruction error, relative.
const TOLERANCE: f64 = 1e-10;

/// What a root approximation stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// The upper member of a complex-conjugate pair (the conjugate is implicit).
    Pair,
    /// A root held on the real axis.
    Real,
    /// A root free in the complex plane, without implicit partner.
    Free,
}

/// The uncoupled roots of `a λ² + b λ + c` as representatives: the upper member of a complex
/// pair, or the two real roots.
fn push_quadratic_roots(a: f64, b: f64, c: f64, out: &mut Vec<(C64, Kind)>) {
    let half = -0.5 * b / a;
    let disc = half * half - c / a;
    if disc < 0.0 {
        out.push((C64::new(half, (-disc).sqrt()), Kind::Pair));
    } else {
        // Real roots, computed without cancellation (nudged apart when double).
        let s = disc.sqrt().max(1e-7 * half.abs());
        let big = if half < 0.0 { half - s } else { half + s };
        let small = if big != 0.0 { c / a / big } else { 0.0 };
        out.push((C64::new(big, 0.0), Kind::Real));
        out.push((C64::new(small, 0.0), Kind::Real));
    }
}

/// Lanes of the vectorised sums.
const LANES: usize = 4;

/// `values` then `fill` up to `len`, allocated once.
fn padded_to(values: impl Iterator<Item = f64>, len: usize, fill: f64) -> Vec<f64> {
    let mut v = Vec::with_capacity(len);
    v.extend(values);
    v.resize(len, fill);
    v
}

/// Where the padding of the poles (ω²) and of the roots (real part) to whole lanes sits: so
/// far out that `1/|δ|²` and `1/|z − zⱼ|²` are exactly 0 there, and every term it would add
/// is 0 (its ψ² and pair flags are 0 as well).
const PADDING: f64 = 1e300;

/// The secular equation at one λ.
struct Evaluation {
    /// Index of the pole nearest λ (its factor is multiplied into f).
    nearest: Option<usize>,
    /// `f` without the nearest pole's term: `λ² + g/m + h Σ_{j≠j₀} ψⱼ²/δⱼ` (`h = λ² g`).
    f_rest: C64,
    /// The Newton correction `P/P'`, as `value / (value Σ_{j≠j₀} δⱼ'/δⱼ + value')` with
    /// `value = δ_{j₀} f` (zero, not NaN, on an exact root).
    newton: C64,
    /// Sum of the magnitudes of the terms of `f_rest`.
    f_scale: f64,
    /// δ_{j₀}(λ), and the sum of the magnitudes of its terms.
    delta: C64,
    delta_scale: f64,
    /// `|δ_{j₀} f|` relative to the sum of the magnitudes of its terms: the backward error.
    backward_error: f64,
}

/// The bridge's poles and the walker, with the pole data padded to whole lanes.
struct Problem {
    poles: usize,
    omega2: Vec<f64>,
    damping: Vec<f64>,
    psi2: Vec<f64>,
    /// (1/m, c, k) of the walker.
    walker: (f64, f64, f64),
}

/// The pole sums at one z (see [`pole_sums`]).
struct Sums {
    /// `[S, S', Σ δ'/δ]`, with `S = Σ ψ²/δ`, `S' = −Σ ψ² δ'/δ²`, over the poles but `skip`.
    terms: [C64; 3],
    /// `Σ |ψ²/δ|₁` over the same poles.
    magnitude: f64,
    /// The pole nearest z by its Newton distance `|δⱼ/δⱼ'|` over all poles, found as the
    /// largest `|δⱼ'|²/|δⱼ|²` (ties to the lowest index, NaN never); `None` when there is no
    /// pole or every such ratio is 0 or NaN.
    nearest: Option<usize>,
}

/// Sums over the poles j < `poles`, j ≠ `skip`, at z, and the nearest pole (in the same pass,
/// from the same `1/|δ|²`, so that finding it costs no division of its own).
#[inline(always)]
fn pole_sums(problem: &Problem, skip: usize, z: C64) -> Sums {
    let (zr, zi) = (z.re, z.im);
    let (ar, ai) = (zr * zr - zi * zi, 2.0 * zr * zi);
    let mut acc = [[0.0f64; LANES]; 7];
    let mut best = [0.0f64; LANES];
    let mut at = [usize::MAX; LANES];
    let chunks = problem.omega2.len() / LANES;
    for ch in 0..chunks {
        let base = ch * LANES;
        let om2 = &problem.omega2[base..base + LANES];
        let dmp = &problem.damping[base..base + LANES];
        let psi2 = &problem.psi2[base..base + LANES];
        for l in 0..LANES {
            let j = base + l;
            // δ = z² + d z + ω², δ' = 2z + d, 1/δ = conj(δ)/|δ|².
            let (dr, di) = (ar + dmp[l] * zr + om2[l], ai + dmp[l] * zi);
            let (er, ei) = (2.0 * zr + dmp[l], 2.0 * zi);
            let inv = 1.0 / (dr * dr + di * di);
            let closeness = (er * er + ei * ei) * inv;
            if j < problem.poles && closeness > best[l] {
                (best[l], at[l]) = (closeness, j);
            }
            let r = if j != skip && j < problem.poles {
                inv
            } else {
                0.0
            };
            let (ir, ii) = (dr * r, -di * r);
            // t = ψ²/δ, u = δ'/δ.
            let (tr, ti) = (psi2[l] * ir, psi2[l] * ii);
            let (ur, ui) = (er * ir - ei * ii, er * ii + ei * ir);
            acc[0][l] += tr;
            acc[1][l] += ti;
            acc[2][l] -= tr * ur - ti * ui;
            acc[3][l] -= tr * ui + ti * ur;
            acc[4][l] += ur;
            acc[5][l] += ui;
            acc[6][l] += tr.abs() + ti.abs();
        }
    }
    let sum = |a: &[f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
    Sums {
        terms: [
            C64::new(sum(&acc[0]), sum(&acc[1])),
            C64::new(sum(&acc[2]), sum(&acc[3])),
            C64::new(sum(&acc[4]), sum(&acc[5])),
        ],
        magnitude: sum(&acc[6]),
        nearest: nearest_of_lanes(&best, &at),
    }
}

/// The lanes' nearest poles combined: the largest closeness, ties to the lowest index.
#[inline(always)]
fn nearest_of_lanes(best: &[f64; LANES], at: &[usize; LANES]) -> Option<usize> {
    let mut nearest: Option<(f64, usize)> = None;
    for l in 0..LANES {
        if at[l] == usize::MAX {
            continue;
        }
        nearest = match nearest {
            Some((b, a)) if b > best[l] || (b == best[l] && a < at[l]) => Some((b, a)),
            _ => Some((best[l], at[l])),
        };
    }
    nearest.map(|(_, a)| a)
}

#[cfg(target_arch = "x86_64")]
use avx2::{pole_sums as pole_sums_avx2, repulsion as repulsion_avx2};

impl Problem {
    fn new(omega: &[f64], damping: &[f64], walker: &WalkerCoupling) -> Problem {
        let poles = omega.len();
        let padded_len = poles.div_ceil(LANES) * LANES;
        Problem {
            poles,
            omega2: padded_to(omega.iter().map(|o| o * o), padded_len, PADDING),
            damping: padded_to(damping.iter().copied(), padded_len, 0.0),
            psi2: padded_to(walker.psi.iter().map(|p| p * p), padded_len, 0.0),
            walker: (
                1.0 / walker.mass_kg,
                walker.damping_n_s_per_m,
                walker.stiffness_n_per_m,
            ),
        }
    }

    fn sums(&self, skip: usize, z: C64) -> Sums {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2_fma() {
            // SAFETY: `simd` runs it only where the processor has the features it is compiled for.
            return unsafe { pole_sums_avx2(self, skip, z) };
        }
        pole_sums(self, skip, z)
    }

    /// The secular equation at z; `guess` is the pole expected nearest (the one of the last
    /// evaluation nearby): when it is not, the sums are formed again without the nearest.
    #[inline(always)]
    fn evaluate(&self, z: C64, guess: usize) -> Evaluation {
        let (inv_m, c, k) = self.walker;
        let z2 = z * z;
        let g = C64::new(k, 0.0) + z * c;
        let h = z2 * g;
        let dh = z * g * 2.0 + z2 * c;
        let mut sums = self.sums(guess, z);
        // Every Newton distance NaN: pole 0, as good as any.
        let nearest = sums.nearest.or((self.poles > 0).then_some(0));
        let skip = nearest.unwrap_or(usize::MAX);
        if skip != guess {
            sums = self.sums(skip, z);
        }
        let ([s, ds, log_poles], s_abs) = (sums.terms, sums.magnitude);
        let f_rest = z2 + g * inv_m + h * s;
        let df_rest = z * 2.0 + C64::new(c * inv_m, 0.0) + dh * s + h * ds;
        // Scales for the backward error, in the 1-norm |re| + |im| (no square roots).
        let f_scale = z2.l1_norm() + (g * inv_m).l1_norm() + h.l1_norm() * s_abs;
        let (delta, delta_scale) = match nearest {
            Some(j) => (
                z2 + z * self.damping[j] + self.omega2[j],
                z2.l1_norm() + (z * self.damping[j]).l1_norm() + self.omega2[j],
            ),
            None => (C64::new(1.0, 0.0), 1.0),
        };
        let (value, derivative, scale) = match nearest {
            Some(j) => {
                let p2 = self.psi2[j];
                (
                    delta * f_rest + h * p2,
                    (z * 2.0 + self.damping[j]) * f_rest + delta * df_rest + dh * p2,
                    delta_scale * f_rest.l1_norm() + delta.l1_norm() * f_scale + h.l1_norm() * p2,
                )
            }
            None => (f_rest, df_rest, f_scale),
        };
        Evaluation {
            nearest,
            f_rest,
            f_scale,
            delta,
            delta_scale,
            newton: value / (value * log_poles + derivative),
            backward_error: value.l1_norm() / scale.max(f64::MIN_POSITIVE),
        }
    }
}

/// Decomposes the system of a bridge with circular frequencies `omega` [rad/s] and diagonal
/// modal damping `damping` [1/s] (the `dⱼ = 2ζⱼωⱼ`), with one walker or none, in the state
/// layout of [`crate::system::CoupledSystem`]; `scale` is its state scaling (used for the
/// reconstruction check). `None` when a check fails.
pub fn decompose(
    omega: &[f64],
    damping: &[f64],
    walker: Option<WalkerCoupling>,
    scale: &DVector<f64>,
) -> Option<Modal> {
    match walker {
        None => bridge_only(omega, damping, scale),
        Some(w) => with_one_walker(omega, damping, w, scale, with_walker),
    }
}

/// [`decompose`] with one walker, its eigenvectors formed by `eigenvectors` (the dispatching
/// [`with_walker`], or one kernel in the parity tests).
fn with_one_walker(
    omega: &[f64],
    damping: &[f64],
    w: WalkerCoupling,
    scale: &DVector<f64>,
    eigenvectors: fn(&Converged, &DVector<f64>) -> Option<Modal>,
) -> Option<Modal> {
    let problem = Problem::new(omega, damping, &w);
    let mut roots = Vec::with_capacity(omega.len() + 2);
    // Each root's expected nearest pole: its own mode's to begin with.
    let mut nearest = Vec::with_capacity(omega.len() + 2);
    for j in 0..omega.len() {
        push_quadratic_roots(1.0, damping[j], problem.omega2[j], &mut roots);
        nearest.resize(roots.len(), j);
    }
    push_quadratic_roots(
        w.mass_kg,
        w.damping_n_s_per_m,
        w.stiffness_n_per_m,
        &mut roots,
    );
    nearest.resize(roots.len(), 0);
    // Coupling can merge two real roots into a complex pair (or split one), which the
    // representatives held to the real axis cannot follow: then all roots again, free
    // (the guesses of the nearest poles are then only hints).
    let uncoupled = roots.clone();
    if aberth(&problem, &mut roots, &mut nearest).is_none() {
        roots = free_roots(&uncoupled);
        nearest = vec![0; roots.len()];
        aberth(&problem, &mut roots, &mut nearest)?;
        roots = pair_up(&roots)?;
        nearest = vec![0; roots.len()];
    }
    let converged = Converged {
        problem: &problem,
        walker: w,
        roots: &roots,
        nearest: &nearest,
    };
    eigenvectors(&converged, scale)
}

/// Free approximations for every root: both members of each pair, and the real roots moved
/// off the axis, alternately up and down.
fn free_roots(roots: &[(C64, Kind)]) -> Vec<(C64, Kind)> {
    let mut out = Vec::with_capacity(2 * roots.len());
    let mut up = 1.0;
    for &(z, kind) in roots {
        match kind {
            Kind::Pair => out.extend([(z, Kind::Free), (z.conj(), Kind::Free)]),
            _ => {
                out.push((C64::new(z.re, up * 1e-3 * z.re.abs().max(1.0)), Kind::Free));
                up = -up;
            }
        }
    }
    out
}

/// The converged free roots as representatives: those within rounding of the real axis are
/// real, those above it stand for their pair; `None` unless the lower ones match the upper.
fn pair_up(roots: &[(C64, Kind)]) -> Option<Vec<(C64, Kind)>> {
    let tol = |z: C64| 1e-10 * z.norm();
    let upper = roots.iter().filter(|r| r.0.im > tol(r.0)).count();
    let lower = roots.iter().filter(|r| r.0.im < -tol(r.0)).count();
    (upper == lower).then(|| {
        roots
            .iter()
            .filter(|r| r.0.im >= -tol(r.0))
            .map(|&(z, _)| match z.im > tol(z) {
                true => (z, Kind::Pair),
                false => (C64::new(z.re, 0.0), Kind::Real),
            })
            .collect()
    })
}

/// The root approximations, padded to whole lanes: real and imaginary parts, and 1 for the
/// upper member of a complex pair (whose conjugate is the implicit partner), 0 for a real root.
struct Roots {
    re: Vec<f64>,
    im: Vec<f64>,
    pair: Vec<f64>,
    len: usize,
}

impl Roots {
    /// The approximations `(z, 1 for a pair's upper member else 0)`, padded to whole lanes.
    fn new(roots: impl ExactSizeIterator<Item = (C64, f64)> + Clone) -> Roots {
        let len = roots.len();
        let padded = len.div_ceil(LANES) * LANES;
        Roots {
            re: padded_to(roots.clone().map(|r| r.0.re), padded, PADDING),
            im: padded_to(roots.clone().map(|r| r.0.im), padded, 0.0),
            pair: padded_to(roots.map(|r| r.1), padded, 0.0),
            len,
        }
    }
}

/// `Σ_{j≠i} 1/(z − zⱼ) + pairⱼ/(z − z̄ⱼ)` over the other roots.
#[inline(always)]
fn repulsion(roots: &Roots, i: usize, z: C64) -> C64 {
    let mut acc = [[0.0f64; LANES]; 2];
    for ch in 0..roots.re.len() / LANES {
        let base = ch * LANES;
        for l in 0..LANES {
            let j = base + l;
            let (re, im, pair) = (roots.re[j], roots.im[j], roots.pair[j]);
            let active = j != i && j < roots.len;
            let (dr, di) = (z.re - re, z.im - im);
            let (cr, ci) = (dr, z.im + im);
            let r1 = if active {
                1.0 / (dr * dr + di * di)
            } else {
                0.0
            };
            let r2 = if active && pair != 0.0 {
                pair / (cr * cr + ci * ci)
            } else {
                0.0
            };
            acc[0][l] += dr * r1 + cr * r2;
            acc[1][l] -= di * r1 + ci * r2;
        }
    }
    let sum = |a: &[f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
    C64::new(sum(&acc[0]), sum(&acc[1]))
}

fn repel(roots: &Roots, i: usize, z: C64) -> C64 {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2_fma() {
        // SAFETY: `simd` runs it only where the processor has the features it is compiled for.
        return unsafe { repulsion_avx2(roots, i, z) };
    }
    repulsion(roots, i, z)
}

/// Aberth–Ehrlich iteration on the representatives (Gauss–Seidel order); conjugates of the
/// complex representatives are the implicit other roots; `nearest` holds each root's expected
/// nearest pole and is kept up to date. `None` when it does not converge.
fn aberth(problem: &Problem, roots: &mut [(C64, Kind)], nearest: &mut [usize]) -> Option<()> {
    let n = roots.len();
    let mut soa = Roots::new(
        roots
            .iter()
            .map(|r| (r.0, f64::from(u8::from(r.1 == Kind::Pair)))),
    );
    let mut converged = vec![false; n];
    for _ in 0..MAX_SWEEPS {
        let mut all = true;
        for i in 0..n {
            if converged[i] {
                continue;
            }
            let (z, kind) = roots[i];
            let e = problem.evaluate(z, nearest[i]);
            nearest[i] = e.nearest.unwrap_or(usize::MAX);
            let mut repulsion = repel(&soa, i, z);
            if kind == Kind::Pair {
                repulsion += (z - z.conj()).inv();
            }
            let newton = e.newton;
            let mut step = newton / (C64::new(1.0, 0.0) - newton * repulsion);
            if kind == Kind::Real {
                step.im = 0.0;
            }
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            let next = z - step;
            roots[i].0 = next;
            (soa.re[i], soa.im[i]) = (next.re, next.im);
            if step.norm_sqr() <= CONVERGED * CONVERGED * z.norm_sqr() {
                converged[i] = true;
            } else {
                all = false;
            }
        }
        if all {
            return Some(());
        }
    }
    None
}

/// A pair is kept once with weight 2 (`x = 2 Re(v q)`); a real root with weight 1.
fn weight(kind: Kind) -> f64 {
    match kind {
        Kind::Pair => 2.0,
        _ => 1.0,
    }
}

/// The decoupled bridge: each mode's two roots and unit eigenvectors.
fn bridge_only(omega: &[f64], damping: &[f64], scale: &DVector<f64>) -> Option<Modal> {
    let k = omega.len();
    let size = 2 * k;
    let mut modal = Modal::with_capacity(size, size);
    let mut roots = Vec::with_capacity(2);
    for j in 0..k {
        roots.clear();
        push_quadratic_roots(1.0, damping[j], omega[j] * omega[j], &mut roots);
        if roots.len() == 2 && roots[0].0 == roots[1].0 {
            return None; // critically damped: defective
        }
        for &(lambda, kind) in &roots {
            let norm = (lambda * 2.0 + damping[j]).inv();
            let mut v = vec![C64::new(0.0, 0.0); size];
            let mut w = vec![C64::new(0.0, 0.0); size];
            v[j] = C64::new(1.0, 0.0);
            v[k + j] = lambda;
            w[j] = (lambda + damping[j]) * norm;
            w[k + j] = norm;
            modal.push(lambda, weight(kind), &v, &w);
        }
    }
    modal.finish_checked(scale, 0.0, TOLERANCE)
}

/// `Σ aⱼ bⱼ` with four partial sums (one SIMD register).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    for (x, y) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for l in 0..LANES {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// The bridge part η of an eigenvector in [`with_walker`], over the padded poles, real and
/// imaginary parts apart.
struct Vectors {
    eta_re: Vec<f64>,
    eta_im: Vec<f64>,
}

/// `ηⱼ = gw ψⱼ / δⱼ(λ)` for every (padded) pole: the bridge part of the eigenvector of the
/// root λ with walker displacement w (`gw = g(λ) w`); zero on the padding (ψ = 0).
#[inline(always)]
fn bridge_part(problem: &Problem, psi: &[f64], lambda: C64, gw: C64, out: &mut Vectors) {
    let (lr, li) = (lambda.re, lambda.im);
    let (ar, ai) = (lr * lr - li * li, 2.0 * lr * li);
    let it = out.eta_re.iter_mut().zip(out.eta_im.iter_mut());
    let data = problem.omega2.iter().zip(&problem.damping).zip(psi);
    for ((er, ei), ((om2, dmp), p)) in it.zip(data) {
        let (dr, di) = (ar + dmp * lr + om2, ai + dmp * li);
        let n = 1.0 / (dr * dr + di * di);
        let (pr, pi) = (gw.re * p, gw.im * p);
        *er = (pr * dr + pi * di) * n;
        *ei = (pi * dr - pr * di) * n;
    }
}

/// Converged roots of a problem, each with its expected nearest pole.
struct Converged<'a> {
    problem: &'a Problem,
    walker: WalkerCoupling<'a>,
    roots: &'a [(C64, Kind)],
    nearest: &'a [usize],
}

/// Eigenvectors and left eigenvectors of the coupled roots, compiled for AVX2 and FMA where
/// the processor has them.
fn with_walker(converged: &Converged, scale: &DVector<f64>) -> Option<Modal> {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2_fma() {
        // SAFETY: `simd` runs it only where the processor has the features it is compiled for.
        return unsafe { with_walker_avx2(converged, scale) };
    }
    with_walker_body(converged, scale)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn with_walker_avx2(converged: &Converged, scale: &DVector<f64>) -> Option<Modal> {
    with_walker_body(converged, scale)
}

#[inline(always)]
fn with_walker_body(converged: &Converged, scale: &DVector<f64>) -> Option<Modal> {
    let &Converged {
        problem,
        walker,
        roots,
        nearest,
    } = converged;
    let k = problem.poles;
    let padded = problem.omega2.len();
    let size = 2 * k + 2;
    let (m, c, kp) = (
        walker.mass_kg,
        walker.damping_n_s_per_m,
        walker.stiffness_n_per_m,
    );
    let psi = padded_to(walker.psi.iter().copied(), padded, 0.0);
    let mut buf = Vectors {
        eta_re: vec![0.0; padded],
        eta_im: vec![0.0; padded],
    };
    let mut modal = Modal::zeroed(size, roots.len());
    let mut backward = 0.0f64;
    for (&(lambda, kind), &guess) in roots.iter().zip(nearest) {
        let e = problem.evaluate(lambda, guess);
        backward = backward.max(e.backward_error);
        if !(backward <= TOLERANCE) {
            return None;
        }
        let g = C64::new(kp, 0.0) + lambda * c;
        let z2 = lambda * lambda;
        // (η_{j₀}, w) spans the null space of the 2 × 2 system left after eliminating the
        // other modes, [[δ_{j₀}, −ψ_{j₀} g], [λ² ψ_{j₀}, f_rest]]: take the null vector of the
        // row whose diagonal term is computed with less cancellation (near the pole δ_{j₀} is
        // all rounding; at the walker's root of a decoupled contact f_rest is).
        let w = match e.nearest {
            Some(j0) => {
                let (eta0, w) =
                    if e.f_rest.l1_norm() * e.delta_scale >= e.delta.l1_norm() * e.f_scale {
                        (e.f_rest, -z2 * psi[j0])
                    } else {
                        (g * psi[j0], e.delta)
                    };
                let size = eta0.l1_norm().max(w.l1_norm());
                let (eta0, w) = (eta0 / size, w / size);
                bridge_part(problem, &psi, lambda, g * w, &mut buf);
                (buf.eta_re[j0], buf.eta_im[j0]) = (eta0.re, eta0.im);
                w
            }
            None => C64::new(1.0, 0.0),
        };
        let (er, ei) = (&buf.eta_re, &buf.eta_im);
        // Symmetric coordinates: u = w + ψᵀη.
        let u = w + C64::new(dot(er, &psi), dot(ei, &psi));
        // a = (λM + C)x, b = Mx, norm = xᵀ(2λM + C)x, with Σ ηⱼ² (2λ + dⱼ) over the modes.
        let a_u = lambda * m * u + w * c;
        let b_u = u * m;
        let mut acc = [[0.0; LANES]; 4];
        let chunks = er.chunks_exact(LANES).zip(ei.chunks_exact(LANES));
        for ((r, i), d) in chunks.zip(problem.damping.chunks_exact(LANES)) {
            for l in 0..LANES {
                let (sr, si) = (r[l] * r[l] - i[l] * i[l], 2.0 * r[l] * i[l]);
                acc[0][l] += sr;
                acc[1][l] += si;
                acc[2][l] += sr * d[l];
                acc[3][l] += si * d[l];
            }
        }
        let sum = |a: &[f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
        let eta2 = C64::new(sum(&acc[0]), sum(&acc[1]));
        let eta2_d = C64::new(sum(&acc[2]), sum(&acc[3]));
        let norm = lambda * 2.0 * (u * u * m) + w * w * c + lambda * 2.0 * eta2 + eta2_d;
        let inv = norm.inv();
        if !(inv.re.is_finite() && inv.im.is_finite()) {
            return None;
        }
        // Rows of V⁻¹: ((λ + dⱼ) ηⱼ − w c ψⱼ + a_u ψⱼ, ηⱼ + b_u ψⱼ, a_u, b_u) / norm; columns
        // of V: (ηⱼ, λ ηⱼ, w, λ w).
        let [v_re, v_im, row_re, row_im] = modal.push_zeroed(lambda, weight(kind));
        // In real arithmetic over equal-length slices, which the compiler vectorises.
        let (alpha, (lr, li), (ir, ii)) = (a_u - w * c, (lambda.re, lambda.im), (inv.re, inv.im));
        let (v_re, v_im) = (v_re.split_at_mut(k), v_im.split_at_mut(k));
        let (row_re, row_im) = (row_re.split_at_mut(k), row_im.split_at_mut(k));
        let (eta_re, eta_im, lambda_eta_re, lambda_eta_im) =
            (v_re.0, v_im.0, &mut v_re.1[..k], &mut v_im.1[..k]);
        let (a_re, a_im, b_re, b_im) = (row_re.0, row_im.0, &mut row_re.1[..k], &mut row_im.1[..k]);
        let (er, ei, d, p) = (&er[..k], &ei[..k], &problem.damping[..k], &psi[..k]);
        for j in 0..k {
            let (xr, xi) = (er[j], ei[j]);
            eta_re[j] = xr;
            eta_im[j] = xi;
            lambda_eta_re[j] = lr * xr - li * xi;
            lambda_eta_im[j] = lr * xi + li * xr;
            // a = (λ + dⱼ) ηⱼ + α ψⱼ, b = ηⱼ + b_u ψⱼ, both over the norm.
            let (sr, pj) = (lr + d[j], p[j]);
            let (ar, ai) = (
                sr * xr - li * xi + alpha.re * pj,
                sr * xi + li * xr + alpha.im * pj,
            );
            let (br, bi) = (xr + b_u.re * pj, xi + b_u.im * pj);
            a_re[j] = ar * ir - ai * ii;
            a_im[j] = ar * ii + ai * ir;
            b_re[j] = br * ir - bi * ii;
            b_im[j] = br * ii + bi * ir;
        }
        let (row_re, row_im) = (&mut row_re.1[k..], &mut row_im.1[k..]);
        let (v_re, v_im) = (&mut v_re.1[k..], &mut v_im.1[k..]);
        let (a, b) = (a_u * inv, b_u * inv);
        (row_re[0], row_im[0]) = (a.re, a.im);
        (row_re[1], row_im[1]) = (b.re, b.im);
        let lw = lambda * w;
        (v_re[0], v_im[0]) = (w.re, w.im);
        (v_re[1], v_im[1]) = (lw.re, lw.im);
    }
    modal.finish_checked(scale, backward, TOLERANCE)
}

// The kernels in intrinsics, beside the portable versions above (module docs).
#[cfg(target_arch = "x86_64")]
mod avx2;

#[cfg(test)]
mod tests;
