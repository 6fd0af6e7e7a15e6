//! A decomposition carried over a rank-two change of the state matrix, in O(N²) for the
//! eigenvalues and two real matrix products for the eigenvectors, instead of a new
//! eigen-decomposition's O(N³) with the large constant of the QR algorithm.
//!
//! A footfall moves one walker's contact: its participation ψ changes, and with it the
//! bridge rows' coupling to that walker (a column pair scaled by k_p and c_p) and that
//! walker's acceleration row, so that `A' = A + u₁y₁ᵀ + u₂y₂ᵀ` (see [`RankTwo::between`]).
//! In the old modal coordinates `A = V Λ V⁻¹` becomes `Λ + B Γᵀ` with `B = V⁻¹ U` and
//! `Γᵀ = Yᵀ V` (N × 2 each), and
//!
//! ```text
//! det(μ − A') = Πᵢ (μ − λᵢ) · det F(μ),   F(μ) = I₂ − Σᵢ γᵢ βᵢᵀ / (μ − λᵢ)
//! ```
//!
//! over all N old eigenvalues (a conjugate pair's terms are conjugates). The new eigenvalues
//! are the roots of this characteristic polynomial, found by Aberth–Ehrlich iteration from the
//! old ones with `P'/P` evaluated in O(N), each root held as its nearest old eigenvalue plus
//! the distance to it (formed as `(λ₀ − λᵢ) + t`), so that a root the change barely moves
//! keeps that distance, on which its eigenvector depends, to full relative precision (and a
//! root is converged only once its correction is small against that distance). Near an
//! old eigenvalue `λ₀` the polynomial is
//! evaluated with its factor multiplied in: `t det F = t det F₀ − tr(adj F₀ · γ₀β₀ᵀ)` with
//! `t = μ − λ₀` and `F₀` without λ₀'s term, which has no singularity (the rank-one term's
//! `1/t²` cancels in the 2 × 2 determinant), so a root on an old eigenvalue (an eigenvector
//! the change does not touch) is found exactly.
//!
//! Eigenvectors are closed form in the old modal coordinates: with `F(μ) z = 0` and
//! `sᵀ F(μ) = 0`, the right one is `rᵢ = βᵢ·z / (μ − λᵢ)`, the left one `lᵢ = sᵀγᵢ / (μ − λᵢ)`,
//! scaled so that `lᵀr = 1`. The new `V = V_old R` and `V⁻¹ = L V_old⁻¹`, with the conjugate
//! halves of a pair's columns folded in: four real products of N × N/2 by N/2 × N/2 each.
//!
//! Close eigenvalues (walkers alike) leave the closed-form left vectors less accurate than the
//! right ones; Newton–Schulz steps then restore `V⁻¹`. Beside a cluster of such eigenvalues,
//! some right vectors keep residuals of 1e-10 to 1e-7 (mostly bridge modes the change barely
//! moves); when the check finds one, every vector above 1e-12 takes one Newton step, the
//! decomposition itself inverting `A − λ` on the others (O(N²) a vector). Errors accumulate along a chain of
//! updates, so each result is checked as a new decomposition is (`A'V z = VΛ z` and
//! `V V⁻¹ x = x` for fixed pseudo-random vectors) and refused above [`UPDATE_TOLERANCE`],
//! tighter than a fresh one's [`EIGEN_TOLERANCE`](super::EIGEN_TOLERANCE): the caller then
//! decomposes afresh.

mod poles;

use super::{C64, Modal, Split};
use nalgebra::{DMatrix, DVector};
use poles::{Secular, Term, aberth};

/// Most Aberth sweeps before giving up.
const MAX_SWEEPS: usize = 60;

/// A root is converged once its correction is below this share of its distance from its
/// nearest old eigenvalue (the next error is about its cube).
const CONVERGED: f64 = 1e-8;

/// A root is converged as well once its correction is below this share of its magnitude (a
/// root on its pole, whose distance is zero), or below [`CONVERGED`] of it and no longer
/// falling (in a tight cluster, rounding bounds the distance's accuracy: without this, 399 of
/// the 2121 configurations of the identical stream of `benches/examples/identical.rs` failed
/// to converge).
const ROUNDING: f64 = 1e-13;

/// Above this reconstruction error the inverse is refined (Newton–Schulz steps).
const REFINE_ABOVE: f64 = 1e-12;

/// Most Newton–Schulz steps on an updated V⁻¹.
const MAX_REFINEMENTS: usize = 4;

/// Largest accepted residual of an updated decomposition: tighter than a fresh one's
/// [`EIGEN_TOLERANCE`](super::EIGEN_TOLERANCE), since errors accumulate along a chain of updates and each link must
/// leave room for the next.
const UPDATE_TOLERANCE: f64 = 1e-10;

/// Above this residual an updated right eigenvector is refined by a Newton step
/// ([`Modal::refine_columns`]).
const REFINE_COLUMN: f64 = 1e-12;

/// A rank-two change `A' − A = u₁y₁ᵀ + u₂y₂ᵀ` of a state matrix.
#[derive(Debug, Clone)]
pub struct RankTwo {
    /// Column vectors u₁, u₂.
    pub u: [DVector<f64>; 2],
    /// Row vectors y₁, y₂.
    pub y: [DVector<f64>; 2],
}

impl RankTwo {
    /// The change from `a` to `a_new` when only the columns `columns` change outside row
    /// `row`, each by a multiple of one vector (`weights`: the multiples), and row `row`
    /// changes freely: one walker's contact moving, with its `w`/`ẇ` columns, weighted by
    /// `k_p`/`c_p`, and its `ẇ` row. `None` when the difference has another form (checked to
    /// rounding).
    pub fn between(
        a: &DMatrix<f64>,
        a_new: &DMatrix<f64>,
        columns: [usize; 2],
        weights: [f64; 2],
        row: usize,
    ) -> Option<RankTwo> {
        let n = a.nrows();
        if a.shape() != a_new.shape() || weights[0] == 0.0 {
            return None;
        }
        let mut u1 = DVector::from_fn(n, |i, _| {
            (a_new[(i, columns[0])] - a[(i, columns[0])]) / weights[0]
        });
        u1[row] = 0.0;
        let mut y1 = DVector::zeros(n);
        y1[columns[0]] = weights[0];
        y1[columns[1]] = weights[1];
        let mut u2 = DVector::zeros(n);
        u2[row] = 1.0;
        let y2 = DVector::from_fn(n, |j, _| a_new[(row, j)] - a[(row, j)]);
        // Every entry against the rank-two form, in one pass over both matrices (in lanes:
        // a running maximum through one register is a chain of dependent comparisons).
        let (mut scale, mut rest) = ([0.0f64; 4], [0.0f64; 4]);
        for j in 0..n {
            let (old, new) = (a.column(j), a_new.column(j));
            let (old, new) = (old.as_slice(), new.as_slice());
            let (c1, c2) = (y1[j], y2[j]);
            for i in (0..n).step_by(4) {
                for l in 0..4.min(n - i) {
                    let r = i + l;
                    let expected = old[r] + u1[r] * c1 + u2[r] * c2;
                    rest[l] = rest[l].max((new[r] - expected).abs());
                    scale[l] = scale[l].max(old[r].abs()).max(new[r].abs());
                }
            }
        }
        let largest = |v: [f64; 4]| v[0].max(v[1]).max(v[2]).max(v[3]);
        let (rest, scale) = (largest(rest), largest(scale));
        (rest <= 1e-13 * scale).then_some(RankTwo {
            u: [u1, u2],
            y: [y1, y2],
        })
    }
}

impl Modal {
    /// The decomposition of `a_new = A + change` from this one of A; `None` when this one has
    /// real eigenvalues (kept apart from pairs), when the iteration does not converge, or when
    /// the result fails its checks (the caller then decomposes `a_new` afresh). `scale` is the
    /// state's similarity scaling, in which the checks measure errors.
    pub fn updated(
        &self,
        a_new: &DMatrix<f64>,
        change: &RankTwo,
        scale: &DVector<f64>,
    ) -> Option<Modal> {
        let (n, kept) = (self.size, self.len());
        if n != 2 * kept || a_new.nrows() != n || self.weight.iter().any(|&w| w != 2.0) {
            return None;
        }
        let beta: [Vec<C64>; 2] = [
            self.w.dots(n, change.u[0].as_slice()),
            self.w.dots(n, change.u[1].as_slice()),
        ];
        let gamma: [Vec<C64>; 2] = [
            self.v.dots(n, change.y[0].as_slice()),
            self.v.dots(n, change.y[1].as_slice()),
        ];
        let term = |i: usize| -> Term {
            [
                gamma[0][i] * beta[0][i],
                gamma[0][i] * beta[1][i],
                gamma[1][i] * beta[0][i],
                gamma[1][i] * beta[1][i],
            ]
        };
        let mut secular = Secular {
            poles: Vec::with_capacity(n),
            terms: Vec::with_capacity(n),
            split: Default::default(),
            inverses: Default::default(),
        };
        for i in 0..kept {
            secular.poles.push(self.lambda[i]);
            secular.terms.push(term(i));
        }
        for i in 0..kept {
            secular.poles.push(self.lambda[i].conj());
            secular.terms.push(term(i).map(|c| c.conj()));
        }
        secular.split_apart();
        let roots = aberth(&mut secular, kept)?;

        // The eigenvectors' coefficients in the old modal coordinates: column μ of R1 (the
        // kept old vectors) and R2 (their conjugates), and of L1ᵀ, L2ᵀ alike.
        let mut r = [Split::zeros(kept * kept), Split::zeros(kept * kept)];
        let mut l = [Split::zeros(kept * kept), Split::zeros(kept * kept)];
        // β and γ over all N old eigenvalues (the conjugate half conjugated), apart, for the
        // vectorised loops: β₁, β₂, γ₁, γ₂, real then imaginary parts.
        let coef: [Vec<f64>; 8] = std::array::from_fn(|k| {
            let source = if k < 4 {
                &beta[k / 2]
            } else {
                &gamma[(k - 4) / 2]
            };
            let imaginary = k % 2 == 1;
            (0..n)
                .map(|i| {
                    let c = source[i % kept];
                    match (imaginary, i < kept) {
                        (false, _) => c.re,
                        (true, true) => c.im,
                        (true, false) => -c.im,
                    }
                })
                .collect()
        });
        let mut rv = [vec![0.0; n], vec![0.0; n]];
        let mut lv = [vec![0.0; n], vec![0.0; n]];
        let mut lambda = Vec::with_capacity(kept);
        for (m, &(origin, t)) in roots.iter().enumerate() {
            let e = secular.near(origin, t);
            let mu = secular.poles[origin] + t;
            lambda.push(mu);
            let g = secular.scaled_f(&e);
            let z = null_right(&g);
            let s = null_left(&g);
            // rᵢ = (βᵢ·z)/(μ − λᵢ), lᵢ = (s·γᵢ)/(μ − λᵢ), with 1/(μ − λᵢ) from the evaluation
            // just made (zero at its origin, whose term is formed from t below).
            let [ir, ii, ..] = &secular.inverses;
            let (ir, ii) = (&ir[..n], &ii[..n]);
            let [b0r, b0i, b1r, b1i, g0r, g0i, g1r, g1i] = &coef;
            let [rr, ri] = &mut rv;
            let [lr, li] = &mut lv;
            for i in 0..n {
                let xr = b0r[i] * z[0].re - b0i[i] * z[0].im + b1r[i] * z[1].re - b1i[i] * z[1].im;
                let xi = b0r[i] * z[0].im + b0i[i] * z[0].re + b1r[i] * z[1].im + b1i[i] * z[1].re;
                let yr = g0r[i] * s[0].re - g0i[i] * s[0].im + g1r[i] * s[1].re - g1i[i] * s[1].im;
                let yi = g0r[i] * s[0].im + g0i[i] * s[0].re + g1r[i] * s[1].im + g1i[i] * s[1].re;
                rr[i] = xr * ir[i] - xi * ii[i];
                ri[i] = xr * ii[i] + xi * ir[i];
                lr[i] = yr * ir[i] - yi * ii[i];
                li[i] = yr * ii[i] + yi * ir[i];
            }
            let o = e.nearest;
            let inv = e.t.inv();
            let x = C64::new(b0r[o], b0i[o]) * z[0] + C64::new(b1r[o], b1i[o]) * z[1];
            let y = s[0] * C64::new(g0r[o], g0i[o]) + s[1] * C64::new(g1r[o], g1i[o]);
            let (x, y) = (x * inv, y * inv);
            (rr[o], ri[o], lr[o], li[o]) = (x.re, x.im, y.re, y.im);
            let (mut largest, mut dot_re, mut dot_im) = (0.0f64, 0.0, 0.0);
            for i in 0..n {
                largest = largest.max(rr[i] * rr[i] + ri[i] * ri[i]);
                dot_re += rr[i] * lr[i] - ri[i] * li[i];
                dot_im += rr[i] * li[i] + ri[i] * lr[i];
            }
            if !(largest > 0.0 && largest.is_finite()) {
                return None;
            }
            let rscale = 1.0 / largest.sqrt();
            let dot = C64::new(dot_re, dot_im) * rscale;
            if !(dot.norm() > 0.0) || !dot.re.is_finite() {
                return None;
            }
            // l scaled by 1/(lᵀr) as a complex factor.
            let lscale = dot.inv();
            let column = m * kept..(m + 1) * kept;
            for half in 0..2 {
                let from = half * kept..(half + 1) * kept;
                let (rr, ri) = (&rr[from.clone()], &ri[from.clone()]);
                let (lr, li) = (&lr[from.clone()], &li[from]);
                let (r, l) = (&mut r[half], &mut l[half]);
                for i in 0..kept {
                    r.re[column.start + i] = rr[i] * rscale;
                    r.im[column.start + i] = ri[i] * rscale;
                    l.re[column.start + i] = lr[i] * lscale.re - li[i] * lscale.im;
                    l.im[column.start + i] = lr[i] * lscale.im + li[i] * lscale.re;
                }
            }
        }
        let v = combine(&self.v, n, kept, &r);
        let w = combine(&self.w, n, kept, &l);
        let mut updated = Modal {
            lambda,
            weight: vec![2.0; kept],
            v,
            w,
            size: n,
            residual: 0.0,
        };
        // Close eigenvalues (walkers alike) leave the closed-form left vectors less
        // accurate than the right ones: Newton–Schulz steps restore V⁻¹ then.
        updated.refine_inverse_while_needed(scale);
        let residual = updated.eigen_residual(a_new, scale)?;
        if residual <= UPDATE_TOLERANCE {
            return updated.finish_checked(scale, residual, UPDATE_TOLERANCE);
        }
        // Beside a cluster of close eigenvalues (identical walkers), some right vectors keep
        // residuals up to 1e-7: each such vector takes one Newton step, then V⁻¹ is refined
        // again.
        if !updated.refine_columns(a_new, scale) {
            return None;
        }
        updated.refine_inverse_while_needed(scale);
        updated.checked_against(a_new, scale)
    }

    /// The largest of `‖A (V z) − V (Λ z)‖` (scaled coordinates, max norm) over two probes,
    /// modal coordinates `zⱼ = ξⱼ / (|λⱼ| ‖vⱼ‖)` with `ξⱼ` of modulus 1 at fixed pseudo-random
    /// phases and the same turned by 90° (|λⱼ| floored at 1e-6 of the largest). Each pair's
    /// term `V Λ z` has size 1, so each pair's residual counts against its own eigenvalue at
    /// full weight, whatever the others: a sum of errors of random phases, which cancel only by
    /// chance. (Against ‖A‖, an error of 1e-8 of a walker pair at 2.5 Hz hid in a check of
    /// 1e-11 on a deck whose modes reach 435 Hz; with weights of random size and the error
    /// divided by the size of the whole sum, a single pair passed at 2e-9.)
    fn eigen_residual(&self, a: &DMatrix<f64>, scale: &DVector<f64>) -> Option<f64> {
        let n = self.size;
        let fastest = self.lambda.iter().fold(0.0f64, |m, l| m.max(l.norm()));
        let weights: Vec<C64> = (0..self.len())
            .map(|j| {
                let phase =
                    std::f64::consts::TAU * ((j as f64 + 1.0) * 0.754_877_666_246_692_7).fract();
                let size = (0..n)
                    .fold(0.0f64, |m, i| {
                        let v = C64::new(self.v.re[j * n + i], self.v.im[j * n + i]) * scale[i];
                        m.max(v.norm_sqr())
                    })
                    .sqrt();
                C64::from_polar(1.0, phase) / (self.lambda[j].norm().max(1e-6 * fastest) * size)
            })
            .collect();
        let mut residual = 0.0f64;
        for turn in [C64::new(1.0, 0.0), C64::new(0.0, 1.0)] {
            let z: Vec<C64> = weights.iter().map(|w| w * turn).collect();
            let vz = self.from_modal(&z);
            let lz: Vec<C64> = z.iter().zip(&self.lambda).map(|(z, l)| z * l).collect();
            let error = (a * &vz - self.from_modal(&lz)).component_mul(scale);
            residual = residual.max(error.amax());
        }
        residual.is_finite().then_some(residual)
    }
}

impl Modal {
    /// The decomposition with a decoupled walker's two states `[w, ẇ]` inserted at `at`
    /// (`ẅ = −(k/m) w − (c/m) ẇ`, `k_over_m` and `c_over_m` in 1/s² and 1/s): the old
    /// eigenvectors take zeros there, and the walker's own pair `λ² + (c/m) λ + k/m = 0` joins
    /// them, right vector `[1, λ]`, left `[λ̄, −1]/(λ̄ − λ)`. `None` for an over-damped walker
    /// (real eigenvalues, which the updates do not carry).
    pub fn with_walker_inserted(&self, at: usize, k_over_m: f64, c_over_m: f64) -> Option<Modal> {
        let half = -0.5 * c_over_m;
        let disc = k_over_m - half * half;
        if !(disc > 0.0) || self.weight.iter().any(|&w| w != 2.0) || at > self.size {
            return None;
        }
        let lambda = C64::new(half, disc.sqrt());
        let (n, m) = (self.size, self.size + 2);
        let kept = self.len() + 1;
        let mut out = Modal {
            lambda: self.lambda.clone(),
            weight: vec![2.0; kept],
            v: Split::zeros(kept * m),
            w: Split::zeros(kept * m),
            size: m,
            residual: self.residual,
        };
        for (from, to) in [(&self.v, &mut out.v), (&self.w, &mut out.w)] {
            for j in 0..self.len() {
                for (src, dst) in [(&from.re, &mut to.re), (&from.im, &mut to.im)] {
                    let column = &src[j * n..(j + 1) * n];
                    let target = &mut dst[j * m..(j + 1) * m];
                    target[..at].copy_from_slice(&column[..at]);
                    target[at + 2..].copy_from_slice(&column[at..]);
                }
            }
        }
        let j = kept - 1;
        out.lambda.push(lambda);
        let (v, w) = ([C64::new(1.0, 0.0), lambda], {
            let d = (lambda.conj() - lambda).inv();
            [lambda.conj() * d, -d]
        });
        for r in 0..2 {
            out.v.re[j * m + at + r] = v[r].re;
            out.v.im[j * m + at + r] = v[r].im;
            out.w.re[j * m + at + r] = w[r].re;
            out.w.im[j * m + at + r] = w[r].im;
        }
        Some(out)
    }

    /// The decomposition without the two states at `at`, of a walker decoupled from the rest
    /// (after an update to ψ = 0): its own pair, the eigenvector concentrated there, leaves,
    /// and the others lose those two entries. `None` unless one pair lives there (to rounding)
    /// and the others have little there (a share of their squared size below 1e-6); the caller
    /// checks the result.
    pub fn without_states(&self, at: usize, scale: &DVector<f64>) -> Option<Modal> {
        let (n, kept) = (self.size, self.len());
        if at + 2 > n || kept == 0 {
            return None;
        }
        // Each right vector's share on the two states, in scaled coordinates.
        let share = |j: usize| {
            let (mut inside, mut all) = (0.0, 0.0);
            for i in 0..n {
                let e = C64::new(self.v.re[j * n + i], self.v.im[j * n + i]) * scale[i];
                all += e.norm_sqr();
                if i == at || i == at + 1 {
                    inside += e.norm_sqr();
                }
            }
            inside / all
        };
        let shares: Vec<f64> = (0..kept).map(share).collect();
        let leaving = (0..kept).max_by(|&a, &b| shares[a].total_cmp(&shares[b]))?;
        let others = shares
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != leaving)
            .fold(0.0f64, |m, (_, s)| m.max(*s));
        // The others' entries there are dropped: in the decoupled system they are zero, and
        // what an update leaves there is the leaving pair's vector mixed in (identical
        // walkers' eigenvalues lie close to its own), which dropping removes. The check of
        // the result judges it.
        if !(shares[leaving] > 1.0 - 1e-12 && others < 1e-6) {
            return None;
        }
        let m = n - 2;
        let mut out = Modal {
            lambda: Vec::with_capacity(kept - 1),
            weight: vec![2.0; kept - 1],
            v: Split::with_capacity((kept - 1) * m),
            w: Split::with_capacity((kept - 1) * m),
            size: m,
            residual: self.residual,
        };
        for j in (0..kept).filter(|&j| j != leaving) {
            out.lambda.push(self.lambda[j]);
            for (from, to) in [(&self.v, &mut out.v), (&self.w, &mut out.w)] {
                for (src, dst) in [(&from.re, &mut to.re), (&from.im, &mut to.im)] {
                    let column = &src[j * n..(j + 1) * n];
                    dst.extend_from_slice(&column[..at]);
                    dst.extend_from_slice(&column[at + 2..]);
                }
            }
        }
        Some(out)
    }

    /// This decomposition (an update's, or the result of [`Modal::with_walker_inserted`] or
    /// [`Modal::without_states`]) checked against its system's `a`: `A V z = V Λ z` and
    /// `V V⁻¹ x = x`; `None` above 1e-10 (a chain's tolerance).
    pub fn checked_against(self, a: &DMatrix<f64>, scale: &DVector<f64>) -> Option<Modal> {
        let residual = self.eigen_residual(a, scale)?;
        self.finish_checked(scale, residual, UPDATE_TOLERANCE)
    }
}

impl Modal {
    /// One Newton step on each right eigenvector whose residual `r = A v − λ v`, relative
    /// (`‖r‖ / (|λ| ‖v‖)`, scaled coordinates, max norms), exceeds [`REFINE_COLUMN`], with
    /// this decomposition itself for `(A − λ)⁻¹` on the other eigenvectors (all N, the
    /// conjugates too): `δλ = w r`, `δv = −Σᵢ vᵢ (wᵢ r) / (λᵢ − λ)` over i ≠ its own, O(N²) a
    /// vector. Its error is that of the decomposition times the residual's, so one step takes
    /// a vector of residual 1e-7 to rounding. Beside identical walkers' clustered
    /// eigenvalues, the closed form leaves some vectors (mostly bridge modes a footfall barely
    /// moves) at residuals of 1e-10 to 1e-7. V⁻¹ is refined by the caller after. `false` when
    /// no vector needs it, or when a step is not finite (some vectors may then have been
    /// changed: the caller refuses the update).
    fn refine_columns(&mut self, a: &DMatrix<f64>, scale: &DVector<f64>) -> bool {
        use faer::linalg::matmul::matmul;
        use faer::{Accum, Mat, Par};
        let (n, k) = (self.size, self.len());
        let sa = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale[i] / scale[j]);
        // The scaled right vectors, real and imaginary parts, and A V.
        let vr = Mat::from_fn(n, k, |i, j| self.v.re[j * n + i] * scale[i]);
        let vi = Mat::from_fn(n, k, |i, j| self.v.im[j * n + i] * scale[i]);
        let (mut avr, mut avi) = (Mat::<f64>::zeros(n, k), Mat::<f64>::zeros(n, k));
        matmul(&mut avr, Accum::Replace, &sa, &vr, 1.0, Par::Seq);
        matmul(&mut avi, Accum::Replace, &sa, &vi, 1.0, Par::Seq);
        // The residuals r = A v − λ v of the vectors above the bound, as columns.
        let mut bad: Vec<usize> = Vec::new();
        for j in 0..k {
            let lambda = self.lambda[j];
            let (mut error, mut size) = (0.0f64, 0.0f64);
            for i in 0..n {
                let v = C64::new(vr[(i, j)], vi[(i, j)]);
                let r = C64::new(avr[(i, j)], avi[(i, j)]) - lambda * v;
                error = error.max(r.norm_sqr());
                size = size.max(v.norm_sqr());
            }
            if error > (REFINE_COLUMN * lambda.norm()).powi(2) * size {
                bad.push(j);
            }
        }
        if bad.is_empty() {
            return false;
        }
        let b = bad.len();
        let residual = |part: usize| {
            Mat::from_fn(n, b, |i, q| {
                let j = bad[q];
                let v = C64::new(vr[(i, j)], vi[(i, j)]);
                let r = C64::new(avr[(i, j)], avi[(i, j)]) - self.lambda[j] * v;
                if part == 0 { r.re } else { r.im }
            })
        };
        let (rr, ri) = (residual(0), residual(1));
        // The scaled rows of V⁻¹ (w/S) against them: W r and W̄ r, from four real products.
        let wr = Mat::from_fn(k, n, |j, i| self.w.re[j * n + i] / scale[i]);
        let wi = Mat::from_fn(k, n, |j, i| self.w.im[j * n + i] / scale[i]);
        let product = |x: &Mat<f64>, y: &Mat<f64>| {
            let mut out = Mat::<f64>::zeros(x.nrows(), y.ncols());
            matmul(&mut out, Accum::Replace, x, y, 1.0, Par::Seq);
            out
        };
        let (wrr, wii, wri, wir) = (
            product(&wr, &rr),
            product(&wi, &ri),
            product(&wr, &ri),
            product(&wi, &rr),
        );
        // δv = −(V a + V̄ c), aₗ = (wₗ r)/(λₗ − λ) for l ≠ j, cₗ = (w̄ₗ r)/(λ̄ₗ − λ), as
        // δv_re = −(Vr P₁ − Vi Q₁), δv_im = −(Vr P₂ + Vi Q₂) with P = a + c, Q = a − c split.
        let (mut p1, mut p2) = (Mat::<f64>::zeros(k, b), Mat::<f64>::zeros(k, b));
        let (mut q1, mut q2) = (Mat::<f64>::zeros(k, b), Mat::<f64>::zeros(k, b));
        let mut shifts = Vec::with_capacity(b);
        for (q, &j) in bad.iter().enumerate() {
            let lambda = self.lambda[j];
            for l in 0..k {
                let own = C64::new(wrr[(l, q)] - wii[(l, q)], wri[(l, q)] + wir[(l, q)]);
                let conjugate = C64::new(wrr[(l, q)] + wii[(l, q)], wri[(l, q)] - wir[(l, q)]);
                let a = if l == j {
                    C64::default()
                } else {
                    own / (self.lambda[l] - lambda)
                };
                let c = conjugate / (self.lambda[l].conj() - lambda);
                (p1[(l, q)], p2[(l, q)]) = (a.re + c.re, a.im + c.im);
                (q1[(l, q)], q2[(l, q)]) = (a.im - c.im, a.re - c.re);
                if l == j {
                    shifts.push(lambda + own);
                }
            }
        }
        let mut dr = product(&vr, &p1);
        matmul(&mut dr, Accum::Add, &vi, &q1, -1.0, Par::Seq);
        let mut di = product(&vr, &p2);
        matmul(&mut di, Accum::Add, &vi, &q2, 1.0, Par::Seq);
        for (q, &j) in bad.iter().enumerate() {
            let lambda = shifts[q];
            let finite = (0..n).all(|i| dr[(i, q)].is_finite() && di[(i, q)].is_finite());
            if !(finite && lambda.re.is_finite() && lambda.im > 0.0) {
                return false;
            }
            self.lambda[j] = lambda;
            for i in 0..n {
                self.v.re[j * n + i] -= dr[(i, q)] / scale[i];
                self.v.im[j * n + i] -= di[(i, q)] / scale[i];
            }
        }
        true
    }

    /// Newton–Schulz steps on V⁻¹ while its reconstruction error exceeds [`REFINE_ABOVE`]
    /// and falls (each step squares an error below 1), at most [`MAX_REFINEMENTS`].
    fn refine_inverse_while_needed(&mut self, scale: &DVector<f64>) {
        let mut error = self.reconstruction_error(scale);
        for _ in 0..MAX_REFINEMENTS {
            if !(error > REFINE_ABOVE && error < 0.5) {
                return;
            }
            self.refine_inverse();
            let next = self.reconstruction_error(scale);
            if !(next < error) {
                return;
            }
            error = next;
        }
    }

    /// One Newton–Schulz step on the rows of V⁻¹, `W ← W − (W V_all − I) W_all` over all N
    /// eigenvectors (`V_all = [V V̄]`, `W_all = [W; W̄]`): the kept rows become
    /// `W − (WV − I) W − (W V̄) W̄`. Squares the error of an inverse already close.
    fn refine_inverse(&mut self) {
        use faer::linalg::matmul::matmul;
        use faer::{Accum, Mat, Par, c64};
        let (n, k) = (self.size, self.len());
        let v = Mat::from_fn(n, k, |i, j| {
            c64::new(self.v.re[j * n + i], self.v.im[j * n + i])
        });
        let w = Mat::from_fn(k, n, |j, i| {
            c64::new(self.w.re[j * n + i], self.w.im[j * n + i])
        });
        let mut e1 = Mat::<c64>::zeros(k, k);
        let mut e2 = Mat::<c64>::zeros(k, k);
        matmul(
            &mut e1,
            Accum::Replace,
            &w,
            &v,
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        matmul(
            &mut e2,
            Accum::Replace,
            &w,
            v.conjugate(),
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        for j in 0..k {
            e1[(j, j)] -= c64::new(1.0, 0.0);
        }
        let mut out = w.clone();
        matmul(&mut out, Accum::Add, &e1, &w, c64::new(-1.0, 0.0), Par::Seq);
        matmul(
            &mut out,
            Accum::Add,
            &e2,
            w.conjugate(),
            c64::new(-1.0, 0.0),
            Par::Seq,
        );
        for j in 0..k {
            for i in 0..n {
                self.w.re[j * n + i] = out[(j, i)].re;
                self.w.im[j * n + i] = out[(j, i)].im;
            }
        }
    }
}

/// A right null vector of a singular 2 × 2 `[g₀ g₁; g₂ g₃]`: the larger of its two candidates.
fn null_right(g: &Term) -> [C64; 2] {
    let a = [-g[1], g[0]];
    let b = [g[3], -g[2]];
    if a[0].norm_sqr() + a[1].norm_sqr() >= b[0].norm_sqr() + b[1].norm_sqr() {
        a
    } else {
        b
    }
}

/// A left null vector `sᵀ g = 0`.
fn null_left(g: &Term) -> [C64; 2] {
    let a = [-g[2], g[0]];
    let b = [g[3], -g[1]];
    if a[0].norm_sqr() + a[1].norm_sqr() >= b[0].norm_sqr() + b[1].norm_sqr() {
        a
    } else {
        b
    }
}

/// `X R₁ + conj(X) R₂` for X the `size × kept` split matrix `x` (column-major) and the
/// `kept × kept` split R₁, R₂: with `P = R₁ + R₂`, `Q = R₁ − R₂`, the real part
/// `Xr Pr − Xi Qi` and the imaginary `Xr Pi + Xi Qr`, four real products.
fn combine(x: &Split, size: usize, kept: usize, r: &[Split; 2]) -> Split {
    use faer::linalg::matmul::matmul;
    use faer::prelude::ReborrowMut;
    use faer::{Accum, MatMut, MatRef, Par};
    let p = Split {
        re: r[0].re.iter().zip(&r[1].re).map(|(a, b)| a + b).collect(),
        im: r[0].im.iter().zip(&r[1].im).map(|(a, b)| a + b).collect(),
    };
    let q = Split {
        re: r[0].re.iter().zip(&r[1].re).map(|(a, b)| a - b).collect(),
        im: r[0].im.iter().zip(&r[1].im).map(|(a, b)| a - b).collect(),
    };
    let mut out = Split::zeros(size * kept);
    let xr = MatRef::from_column_major_slice(&x.re, size, kept);
    let xi = MatRef::from_column_major_slice(&x.im, size, kept);
    fn view(s: &[f64], kept: usize) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(s, kept, kept)
    }
    {
        let mut re = MatMut::from_column_major_slice_mut(&mut out.re, size, kept);
        matmul(
            re.rb_mut(),
            Accum::Replace,
            xr,
            view(&p.re, kept),
            1.0,
            Par::Seq,
        );
        matmul(
            re.rb_mut(),
            Accum::Add,
            xi,
            view(&q.im, kept),
            -1.0,
            Par::Seq,
        );
    }
    {
        let mut im = MatMut::from_column_major_slice_mut(&mut out.im, size, kept);
        matmul(
            im.rb_mut(),
            Accum::Replace,
            xr,
            view(&p.im, kept),
            1.0,
            Par::Seq,
        );
        matmul(
            im.rb_mut(),
            Accum::Add,
            xi,
            view(&q.re, kept),
            1.0,
            Par::Seq,
        );
    }
    out
}
