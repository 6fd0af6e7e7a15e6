//! The secular equation of a rank-two update: the old eigenvalues' terms, their sums
//! (portable and AVX2), and the Aberth–Ehrlich iteration for the new eigenvalues.

use super::super::C64;
use super::{CONVERGED, MAX_SWEEPS, ROUNDING};

/// The rank-one term of one old eigenvalue in `F`: `γᵢβᵢᵀ` as `[γ₁β₁, γ₁β₂, γ₂β₁, γ₂β₂]`.
pub(super) type Term = [C64; 4];

/// The old eigenvalues (all N: the kept ones, then their conjugates) and their terms.
pub(super) struct Secular {
    pub(super) poles: Vec<C64>,
    pub(super) terms: Vec<Term>,
    /// The same apart, for the vectorised sums: the poles' real and imaginary parts, then
    /// each term's four entries' real and imaginary parts; padded to whole lanes with poles
    /// so far out that `1/|μ − λ|²` is exactly 0, and zero terms.
    pub(super) split: [Vec<f64>; 10],
    /// `1/(μ − λᵢ)` and its square, real and imaginary parts, at the latest evaluation.
    pub(super) inverses: [Vec<f64>; 4],
}

/// Lanes of the vectorised sums.
pub(super) const LANES: usize = 4;

/// Partial sums of [`Secular::near`], one per lane: `Σ 1/(μ−λ)` (rows 0–1), `Σ term/(μ−λ)`
/// (rows 2–9) and `Σ term/(μ−λ)²` (rows 10–17), real and imaginary parts; a row's lanes are
/// one SIMD register.
pub(super) type Sums = [[f64; LANES]; 18];

/// Adds the terms of every pole but `skip` at `μ = origin + t` to `sums`: first
/// `1/(μ − λ)` and its square for every pole into `inverses` (the skipped one's set to zero),
/// then each sum in LANES partial sums (a pass per sum keeps its accumulators in registers).
#[inline(always)]
pub(super) fn add_terms(
    split: &[Vec<f64>; 10],
    inverses: &mut [Vec<f64>; 4],
    skip: usize,
    (origin, t): (C64, C64),
    sums: &mut Sums,
) {
    let n = split[0].len();
    let [ir, ii, i2r, i2i] = inverses;
    let (pr, pi) = (&split[0][..n], &split[1][..n]);
    let (ir, ii, i2r, i2i) = (&mut ir[..n], &mut ii[..n], &mut i2r[..n], &mut i2i[..n]);
    for j in 0..n {
        let dr = (origin.re - pr[j]) + t.re;
        let di = (origin.im - pi[j]) + t.im;
        let inv_d2 = 1.0 / (dr * dr + di * di);
        let (a, b) = (dr * inv_d2, -di * inv_d2);
        ir[j] = a;
        ii[j] = b;
        i2r[j] = a * a - b * b;
        i2i[j] = 2.0 * a * b;
    }
    ir[skip] = 0.0;
    ii[skip] = 0.0;
    i2r[skip] = 0.0;
    i2i[skip] = 0.0;
    #[inline(always)]
    pub(super) fn lanes(x: &[f64]) -> [f64; LANES] {
        let mut acc = [0.0; LANES];
        for chunk in x.chunks_exact(LANES) {
            for l in 0..LANES {
                acc[l] += chunk[l];
            }
        }
        acc
    }
    /// `Σ (re + i im)(x + i y)` in lanes.
    #[inline(always)]
    pub(super) fn products(
        re: &[f64],
        im: &[f64],
        x: &[f64],
        y: &[f64],
    ) -> ([f64; LANES], [f64; LANES]) {
        let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
        let chunks = re
            .chunks_exact(LANES)
            .zip(im.chunks_exact(LANES))
            .zip(x.chunks_exact(LANES).zip(y.chunks_exact(LANES)));
        for ((a, b), (u, v)) in chunks {
            for l in 0..LANES {
                ar[l] += a[l] * u[l] - b[l] * v[l];
                ai[l] += a[l] * v[l] + b[l] * u[l];
            }
        }
        (ar, ai)
    }
    sums[0] = lanes(ir);
    sums[1] = lanes(ii);
    // 1/(μ−λ) for rows 2..10, its square for rows 10..18.
    for c in 0..4 {
        let (re, im) = (&split[2 + 2 * c], &split[3 + 2 * c]);
        (sums[2 + 2 * c], sums[3 + 2 * c]) = products(re, im, ir, ii);
        (sums[10 + 2 * c], sums[11 + 2 * c]) = products(re, im, i2r, i2i);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) fn add_terms_avx2(
    split: &[Vec<f64>; 10],
    inverses: &mut [Vec<f64>; 4],
    skip: usize,
    at: (C64, C64),
    sums: &mut Sums,
) {
    add_terms(split, inverses, skip, at, sums)
}

/// `F₀ = I − Σ_{i≠i₀} termᵢ/(μ − λᵢ)`, its derivative, the pole's `t = μ − λ_{i₀}` and the
/// polynomial's logarithmic derivative without λ_{i₀} and F.
pub(super) struct Evaluation {
    pub(super) f: Term,
    pub(super) df: Term,
    pub(super) t: C64,
    pub(super) pole_sum: C64,
    pub(super) nearest: usize,
}

impl Secular {
    pub(super) fn split_apart(&mut self) {
        let padded = self.poles.len().div_ceil(LANES) * LANES;
        let s = &mut self.split;
        for part in s.iter_mut() {
            part.reserve(padded);
        }
        for (p, t) in self.poles.iter().zip(&self.terms) {
            s[0].push(p.re);
            s[1].push(p.im);
            for c in 0..4 {
                s[2 + 2 * c].push(t[c].re);
                s[3 + 2 * c].push(t[c].im);
            }
        }
        for (k, part) in s.iter_mut().enumerate() {
            part.resize(padded, if k == 0 { 1e300 } else { 0.0 });
        }
        self.inverses = std::array::from_fn(|_| vec![0.0; padded]);
    }

    /// The old eigenvalue nearest `λ_origin + t`, and the distance to it, each difference
    /// formed as `(λ_origin − λᵢ) + t` (exact for the origin itself).
    pub(super) fn locate(&self, origin: usize, t: C64) -> (usize, C64) {
        let o = self.poles[origin];
        let (mut nearest, mut best) = (origin, t.norm_sqr());
        for (i, p) in self.poles.iter().enumerate() {
            let d = ((o - p) + t).norm_sqr();
            if d < best {
                best = d;
                nearest = i;
            }
        }
        if nearest == origin {
            (origin, t)
        } else {
            (nearest, (o - self.poles[nearest]) + t)
        }
    }

    /// The evaluation at `μ = λ_{nearest} + t`, with `t` held apart (so that a root very close
    /// to an old eigenvalue keeps its distance to it to full relative precision).
    pub(super) fn near(&mut self, nearest: usize, t: C64) -> Evaluation {
        let at = (self.poles[nearest], t);
        let mut sums: Sums = [[0.0; LANES]; 18];
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2_fma() {
            // SAFETY: `simd` runs it only where the processor has the features it is compiled
            // for.
            unsafe { add_terms_avx2(&self.split, &mut self.inverses, nearest, at, &mut sums) };
        } else {
            add_terms(&self.split, &mut self.inverses, nearest, at, &mut sums);
        }
        #[cfg(not(target_arch = "x86_64"))]
        add_terms(&self.split, &mut self.inverses, nearest, at, &mut sums);
        let total = |row: usize| {
            let r = &sums[row];
            (r[0] + r[1]) + (r[2] + r[3])
        };
        let pole_sum = C64::new(total(0), total(1));
        let mut f = [C64::default(); 4];
        let mut df = [C64::default(); 4];
        for c in 0..4 {
            f[c] = -C64::new(total(2 + 2 * c), total(3 + 2 * c));
            df[c] = C64::new(total(10 + 2 * c), total(11 + 2 * c));
        }
        f[0] += 1.0;
        f[3] += 1.0;
        Evaluation {
            f,
            df,
            t,
            pole_sum,
            nearest,
        }
    }

    /// `h = t det F` and its derivative: the characteristic polynomial without the other
    /// old eigenvalues' factors.
    pub(super) fn h(&self, e: &Evaluation) -> (C64, C64) {
        let (f, df, r, t) = (&e.f, &e.df, &self.terms[e.nearest], e.t);
        let det = f[0] * f[3] - f[1] * f[2];
        let ddet = df[0] * f[3] + f[0] * df[3] - df[1] * f[2] - f[1] * df[2];
        // tr(adj F₀ · r) and its derivative.
        let adj = f[3] * r[0] - f[1] * r[2] - f[2] * r[1] + f[0] * r[3];
        let dadj = df[3] * r[0] - df[1] * r[2] - df[2] * r[1] + df[0] * r[3];
        (t * det - adj, det + t * ddet - dadj)
    }

    /// `G = t F(μ) = t F₀ − term₀`: bounded at the pole, singular at a root.
    pub(super) fn scaled_f(&self, e: &Evaluation) -> Term {
        let r = &self.terms[e.nearest];
        [
            e.t * e.f[0] - r[0],
            e.t * e.f[1] - r[1],
            e.t * e.f[2] - r[2],
            e.t * e.f[3] - r[3],
        ]
    }

    /// The Newton correction `P/P'` at μ (zero on an exact root).
    pub(super) fn newton(&self, e: &Evaluation) -> C64 {
        let (h, dh) = self.h(e);
        if h == C64::default() {
            C64::default()
        } else {
            h / (dh + e.pole_sum * h)
        }
    }
}

/// The new eigenvalues (the upper members of the pairs) by Aberth–Ehrlich iteration from the
/// old ones, each held as its nearest old eigenvalue and the distance to it (so that a root
/// that barely moves keeps that distance, on which its eigenvector depends, to full relative
/// precision); `None` without convergence or when a root reaches the real axis.
pub(super) fn aberth(secular: &mut Secular, kept: usize) -> Option<Vec<(usize, C64)>> {
    let mut roots: Vec<(usize, C64)> = (0..kept).map(|k| (k, C64::default())).collect();
    let mut z: Vec<C64> = secular.poles[..kept].to_vec();
    let mut done = vec![false; kept];
    // Each root's last correction, squared (for stagnation).
    let mut last = vec![f64::INFINITY; kept];
    let mut converged = 0;
    for _ in 0..MAX_SWEEPS {
        for k in 0..kept {
            if done[k] {
                continue;
            }
            let (origin, t) = secular.locate(roots[k].0, roots[k].1);
            let e = secular.near(origin, t);
            let newton = secular.newton(&e);
            let mut repulsion = (z[k] - z[k].conj()).inv();
            for (l, zl) in z.iter().enumerate() {
                if l != k {
                    repulsion += (z[k] - zl).inv() + (z[k] - zl.conj()).inv();
                }
            }
            let step = newton / (C64::new(1.0, 0.0) - newton * repulsion);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            let (mut origin, mut t) = (origin, t - step);
            z[k] = secular.poles[origin] + t;
            if z[k].im < 0.0 {
                // The conjugate: the other member of the origin's pair.
                origin = (origin + kept) % (2 * kept);
                t = t.conj();
                z[k] = z[k].conj();
            }
            roots[k] = (origin, t);
            // Relative to the distance from its pole as well, on which its eigenvector
            // depends: a root the change barely moves is otherwise done after one step.
            // Or, small against its magnitude, once it no longer falls (rounding: in a tight
            // cluster the distance is known only to that).
            let size = step.norm_sqr();
            let small = size <= CONVERGED * CONVERGED * z[k].norm_sqr();
            if size <= CONVERGED * CONVERGED * t.norm_sqr()
                || size <= ROUNDING * ROUNDING * z[k].norm_sqr()
                || (small && size > 0.25 * last[k])
            {
                done[k] = true;
                converged += 1;
            }
            last[k] = size;
        }
        if converged == kept {
            let tiny = 1e-12 * z.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            return z.iter().all(|z| z.im > tiny).then_some(roots);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 build of the secular sums against the portable one (the same arithmetic in
    /// the same order, bar FMA), on every length from none to past two blocks of lanes and
    /// every skipped pole.
    #[test]
    fn secular_sums_match_the_portable_kernel() {
        if !crate::simd::avx2_fma() {
            return;
        }
        for n in 1usize..=11 {
            let padded = n.div_ceil(LANES) * LANES;
            let split: [Vec<f64>; 10] = std::array::from_fn(|k| {
                (0..padded)
                    .map(|j| {
                        if j >= n {
                            if k == 0 { 1e300 } else { 0.0 }
                        } else {
                            ((j * 7 + k * 3) as f64 * 0.37).sin() * (1.0 + k as f64)
                        }
                    })
                    .collect()
            });
            for skip in 0..n {
                let at = (C64::new(0.3, 2.0), C64::new(1e-3, -2e-4));
                let (mut a, mut b) = ([[0.0; LANES]; 18], [[0.0; LANES]; 18]);
                let mut scratch: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; padded]);
                add_terms(&split, &mut scratch, skip, at, &mut a);
                // SAFETY: checked above that the processor has AVX2 and FMA.
                unsafe { add_terms_avx2(&split, &mut scratch, skip, at, &mut b) };
                for (ra, rb) in a.iter().zip(&b) {
                    for (x, y) in ra.iter().zip(rb) {
                        assert!(
                            (x - y).abs() <= 1e-13 * (1.0 + x.abs()),
                            "{n} {skip}: {x} {y}"
                        );
                        assert!(x.is_finite());
                    }
                }
            }
        }
    }
}
