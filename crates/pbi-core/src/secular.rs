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
    /// m_p [kg].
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

/// Sums over the poles j < `poles`, j ≠ `skip`, at z: `[S, S', Σ δ'/δ]` as (re, im) pairs and
/// `Σ |ψ²/δ|₁`, with `S = Σ ψ²/δ`, `S' = −Σ ψ² δ'/δ²`.
#[inline(always)]
fn pole_sums(problem: &Problem, skip: usize, z: C64) -> ([C64; 3], f64) {
    let (zr, zi) = (z.re, z.im);
    let (ar, ai) = (zr * zr - zi * zi, 2.0 * zr * zi);
    let mut acc = [[0.0f64; LANES]; 7];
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
            let n2 = dr * dr + di * di;
            let r = if j != skip && j < problem.poles {
                1.0 / n2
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
    (
        [
            C64::new(sum(&acc[0]), sum(&acc[1])),
            C64::new(sum(&acc[2]), sum(&acc[3])),
            C64::new(sum(&acc[4]), sum(&acc[5])),
        ],
        sum(&acc[6]),
    )
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn pole_sums_avx2(problem: &Problem, skip: usize, z: C64) -> ([C64; 3], f64) {
    pole_sums(problem, skip, z)
}

/// `|δⱼ|² / |δⱼ'|²` at z for every (padded) pole: the squared Newton distance to the pole's
/// roots.
#[inline(always)]
fn pole_distances(problem: &Problem, z: C64, out: &mut [f64]) {
    let (zr, zi) = (z.re, z.im);
    let (ar, ai) = (zr * zr - zi * zi, 2.0 * zr * zi);
    for ((o, om2), dmp) in out.iter_mut().zip(&problem.omega2).zip(&problem.damping) {
        let (dr, di) = (ar + dmp * zr + om2, ai + dmp * zi);
        let (er, ei) = (2.0 * zr + dmp, 2.0 * zi);
        *o = (dr * dr + di * di) / (er * er + ei * ei);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn pole_distances_avx2(problem: &Problem, z: C64, out: &mut [f64]) {
    pole_distances(problem, z, out)
}

/// Poles handled on the stack by [`Problem::nearest_pole`]; more use the heap.
const STACK_POLES: usize = 64;

impl Problem {
    /// The pole nearest z by its Newton distance `|δ/δ'|` (ties and NaN to the lowest index);
    /// `None` without poles.
    fn nearest_pole(&self, z: C64) -> Option<usize> {
        let mut stack = [0.0; STACK_POLES];
        let mut heap = Vec::new();
        let out = if self.omega2.len() <= STACK_POLES {
            &mut stack[..self.omega2.len()]
        } else {
            heap.resize(self.omega2.len(), 0.0);
            &mut heap[..]
        };
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the features the function is compiled for were just detected.
            unsafe { pole_distances_avx2(self, z, out) };
        } else {
            pole_distances(self, z, out);
        }
        #[cfg(not(target_arch = "x86_64"))]
        pole_distances(self, z, out);
        let mut nearest = None;
        let mut best = f64::INFINITY;
        for (j, &d) in out[..self.poles].iter().enumerate() {
            if d < best {
                (best, nearest) = (d, Some(j));
            }
        }
        nearest.or((self.poles > 0).then_some(0))
    }

    fn new(omega: &[f64], damping: &[f64], walker: &WalkerCoupling) -> Problem {
        let poles = omega.len();
        let padded = poles.div_ceil(LANES) * LANES;
        let pad = |v: Vec<f64>, fill: f64| {
            let mut v = v;
            v.resize(padded, fill);
            v
        };
        Problem {
            poles,
            omega2: pad(omega.iter().map(|o| o * o).collect(), 1.0),
            damping: pad(damping.to_vec(), 0.0),
            psi2: pad(walker.psi.iter().map(|p| p * p).collect(), 0.0),
            walker: (
                1.0 / walker.mass_kg,
                walker.damping_n_s_per_m,
                walker.stiffness_n_per_m,
            ),
        }
    }

    fn sums(&self, skip: usize, z: C64) -> ([C64; 3], f64) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the features the function is compiled for were just detected.
            return unsafe { pole_sums_avx2(self, skip, z) };
        }
        pole_sums(self, skip, z)
    }

    fn evaluate(&self, z: C64) -> Evaluation {
        let (inv_m, c, k) = self.walker;
        let z2 = z * z;
        let g = C64::new(k, 0.0) + z * c;
        let h = z2 * g;
        let dh = z * g * 2.0 + z2 * c;
        let nearest = self.nearest_pole(z);
        let ([s, ds, log_poles], s_abs) = self.sums(nearest.unwrap_or(usize::MAX), z);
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
        Some(w) => {
            let problem = Problem::new(omega, damping, &w);
            let mut roots = Vec::with_capacity(omega.len() + 2);
            for j in 0..omega.len() {
                push_quadratic_roots(1.0, damping[j], problem.omega2[j], &mut roots);
            }
            push_quadratic_roots(
                w.mass_kg,
                w.damping_n_s_per_m,
                w.stiffness_n_per_m,
                &mut roots,
            );
            // Coupling can merge two real roots into a complex pair (or split one), which the
            // representatives held to the real axis cannot follow: then all roots again, free.
            let uncoupled = roots.clone();
            if aberth(&problem, &mut roots).is_none() {
                roots = free_roots(&uncoupled);
                aberth(&problem, &mut roots)?;
                roots = pair_up(&roots)?;
            }
            with_walker(&problem, w, &roots, scale)
        }
    }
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

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn repulsion_avx2(roots: &Roots, i: usize, z: C64) -> C64 {
    repulsion(roots, i, z)
}

fn repel(roots: &Roots, i: usize, z: C64) -> C64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the features the function is compiled for were just detected.
        return unsafe { repulsion_avx2(roots, i, z) };
    }
    repulsion(roots, i, z)
}

/// Aberth–Ehrlich iteration on the representatives (Gauss–Seidel order); conjugates of the
/// complex representatives are the implicit other roots. `None` when it does not converge.
fn aberth(problem: &Problem, roots: &mut [(C64, Kind)]) -> Option<()> {
    let n = roots.len();
    let padded = n.div_ceil(LANES) * LANES;
    let mut soa = Roots {
        re: roots.iter().map(|r| r.0.re).collect(),
        im: roots.iter().map(|r| r.0.im).collect(),
        pair: roots
            .iter()
            .map(|r| f64::from(u8::from(r.1 == Kind::Pair)))
            .collect(),
        len: n,
    };
    soa.re.resize(padded, 0.0);
    soa.im.resize(padded, 0.0);
    soa.pair.resize(padded, 0.0);
    let mut converged = vec![false; n];
    for _ in 0..MAX_SWEEPS {
        let mut all = true;
        for i in 0..n {
            if converged[i] {
                continue;
            }
            let (z, kind) = roots[i];
            let e = problem.evaluate(z);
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

/// Eigenvectors and left eigenvectors of the coupled roots.
fn with_walker(
    problem: &Problem,
    walker: WalkerCoupling,
    roots: &[(C64, Kind)],
    scale: &DVector<f64>,
) -> Option<Modal> {
    let k = problem.poles;
    let size = 2 * k + 2;
    let (m, c, kp) = (
        walker.mass_kg,
        walker.damping_n_s_per_m,
        walker.stiffness_n_per_m,
    );
    let psi = walker.psi;
    let mut modal = Modal::with_capacity(size, roots.len());
    let mut eta = vec![C64::new(0.0, 0.0); k];
    let mut v = vec![C64::new(0.0, 0.0); size];
    let mut row = vec![C64::new(0.0, 0.0); size];
    let mut backward = 0.0f64;
    for &(lambda, kind) in roots {
        let e = problem.evaluate(lambda);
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
                for j in 0..k {
                    eta[j] = if j == j0 {
                        eta0
                    } else {
                        let d = z2 + lambda * problem.damping[j] + problem.omega2[j];
                        g * w * psi[j] / d
                    };
                }
                w
            }
            None => C64::new(1.0, 0.0),
        };
        // Symmetric coordinates: u = w + ψᵀη.
        let psi_eta: C64 = eta.iter().zip(psi).map(|(e, p)| e * *p).sum();
        let u = w + psi_eta;
        // a = (λM + C)x, b = Mx, norm = xᵀ(2λM + C)x.
        let a_u = lambda * m * u + w * c;
        let b_u = u * m;
        let mut norm = lambda * 2.0 * (u * u * m) + w * w * c;
        for j in 0..k {
            norm += eta[j] * eta[j] * (lambda * 2.0 + problem.damping[j]);
        }
        let inv = norm.inv();
        if !(inv.re.is_finite() && inv.im.is_finite()) {
            return None;
        }
        for j in 0..k {
            let a_eta = (lambda + problem.damping[j]) * eta[j] - w * (c * psi[j]);
            row[j] = (a_eta + a_u * psi[j]) * inv;
            row[k + j] = (eta[j] + b_u * psi[j]) * inv;
            v[j] = eta[j];
            v[k + j] = lambda * eta[j];
        }
        row[2 * k] = a_u * inv;
        row[2 * k + 1] = b_u * inv;
        v[2 * k] = w;
        v[2 * k + 1] = lambda * w;
        modal.push(lambda, weight(kind), &v, &row);
    }
    modal.finish_checked(scale, backward, TOLERANCE)
}
