//! Step-by-step integrators of `ẋ = A x + b`: Newmark-β on the second-order form and the
//! classic fourth-order Runge-Kutta scheme on the first-order form.

#![allow(non_snake_case)]

use crate::system::CoupledSystem;
use nalgebra::{Complex, DMatrix, DVector};
use pbi_types::ModelError;

/// Newmark-β for the coupled second-order system `M_c ü + C_c u̇ + K_c u = f` with
/// `u = [y, w₁, …, w_P]`:
///
/// ```text
/// M_c = [M_B 0; m_p r_pᵀ m_p],  C_c = [C_B −c_p r_p; 0 c_p],  K_c = [K_B −k_p r_p; 0 k_p]
/// ```
///
/// (the pedestrian row is `m_p (r_pᵀ ÿ + ẅ_p) + c_p ẇ_p + k_p w_p = −m_p g`). Its matrices
/// are read off `A` and `b`: `ü = A₂₁ u + A₂₂ u̇ + b₂`, so `M_c⁻¹ K_c = −A₂₁` etc. Integrating
/// `ü = A₂₁u + A₂₂u̇ + b₂` directly is the same scheme as for `M_c, C_c, K_c`, since Newmark is
/// invariant under left-multiplication of the equation.
#[derive(Debug, Clone)]
pub struct Newmark {
    beta: f64,
    gamma: f64,
    /// ü = −K̄ u − C̄ u̇ + f̄ with K̄ = −A₂₁, C̄ = −A₂₂.
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    f: DVector<f64>,
    /// Positions of u and u̇ in the first-order state.
    u_index: Vec<usize>,
    v_index: Vec<usize>,
    /// LU of the effective matrix for the nominal step.
    nominal: Option<(f64, nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>)>,
}

impl Newmark {
    /// Prepares Newmark for one configuration with nominal step `h` \[s\].
    pub fn new(
        system: &CoupledSystem,
        beta: f64,
        gamma: f64,
        h: f64,
    ) -> Result<Newmark, ModelError> {
        let l = system.layout();
        // Displacements (η, w) and velocities (η̇, ẇ) of the second-order form.
        let u_index: Vec<usize> = (0..l.modes)
            .map(|j| l.eta(j))
            .chain((0..l.walkers).map(|q| l.w(q)))
            .collect();
        let v_index: Vec<usize> = (0..l.modes)
            .map(|j| l.eta_dot(j))
            .chain((0..l.walkers).map(|q| l.w_dot(q)))
            .collect();
        let m = u_index.len();
        let a = &system.a;
        let k = DMatrix::from_fn(m, m, |i, j| -a[(v_index[i], u_index[j])]);
        let c = DMatrix::from_fn(m, m, |i, j| -a[(v_index[i], v_index[j])]);
        let f = DVector::from_fn(m, |i, _| system.b[v_index[i]]);
        let mut nm = Newmark {
            beta,
            gamma,
            k,
            c,
            f,
            u_index,
            v_index,
            nominal: None,
        };
        nm.nominal = Some((h, nm.effective(h)?));
        Ok(nm)
    }

    fn effective(
        &self,
        h: f64,
    ) -> Result<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>, ModelError> {
        let m = self.k.nrows();
        let khat = &self.k
            + &self.c * (self.gamma / (self.beta * h))
            + DMatrix::<f64>::identity(m, m) / (self.beta * h * h);
        let lu = khat.lu();
        if !lu.is_invertible() {
            return Err(ModelError::Numerical(
                "Newmark effective matrix is singular".into(),
            ));
        }
        Ok(lu)
    }

    /// Advances the first-order state `x` by `tau` \[s\] in `ceil(tau/h)` equal steps.
    pub fn advance(&self, x: &mut DVector<f64>, tau: f64) -> Result<(), ModelError> {
        if tau <= 0.0 {
            return Ok(());
        }
        let (h0, _) = self.nominal.as_ref().expect("set in new");
        let steps = (tau / h0 * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = tau / steps as f64;
        let own;
        let lu = match &self.nominal {
            Some((hn, lu)) if (h - hn).abs() <= 1e-12 * hn => lu,
            _ => {
                own = self.effective(h)?;
                &own
            }
        };
        let mut u = DVector::from_fn(self.u_index.len(), |i, _| x[self.u_index[i]]);
        let mut v = DVector::from_fn(self.v_index.len(), |i, _| x[self.v_index[i]]);
        let mut acc = &self.f - &self.k * &u - &self.c * &v;
        let (b, g) = (self.beta, self.gamma);
        for _ in 0..steps {
            let pred = &u / (b * h * h) + &v / (b * h) + &acc * (1.0 / (2.0 * b) - 1.0);
            let predc =
                &u * (g / (b * h)) + &v * (g / b - 1.0) + &acc * (h * (g / (2.0 * b) - 1.0));
            let rhs = &self.f + pred + &self.c * predc;
            let u1 = lu.solve(&rhs).expect("invertible");
            let a1 = (&u1 - &u) / (b * h * h) - &v / (b * h) - &acc * (1.0 / (2.0 * b) - 1.0);
            v += (&acc * (1.0 - g) + &a1 * g) * h;
            u = u1;
            acc = a1;
        }
        for (i, &k) in self.u_index.iter().enumerate() {
            x[k] = u[i];
        }
        for (i, &k) in self.v_index.iter().enumerate() {
            x[k] = v[i];
        }
        Ok(())
    }
}

/// The classic RK4 scheme on `ẋ = A x + b`.
#[derive(Debug, Clone)]
pub struct Rk4 {
    a: DMatrix<f64>,
    b: DVector<f64>,
    h: f64,
}

/// |R(z)| of RK4's stability function R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
pub fn rk4_amplification(z: Complex<f64>) -> f64 {
    (1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm()
}

/// Largest step h with |R(hλ)| ≤ 1 for every λ (bisection on each eigenvalue's ray).
pub fn rk4_stability_limit(eigenvalues: &[Complex<f64>]) -> f64 {
    let mut limit = f64::INFINITY;
    for &l in eigenvalues {
        if l.norm() == 0.0 {
            continue;
        }
        // On the ray z = hλ the stable set starts at 0; |z| ≤ 2.9 covers the stability region.
        let (mut lo, mut hi) = (0.0, 3.0 / l.norm());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if rk4_amplification(l * mid) <= 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        limit = limit.min(lo);
    }
    limit
}

impl Rk4 {
    /// RK4 for one configuration with nominal step `h` \[s\].
    pub fn new(system: &CoupledSystem, h: f64) -> Rk4 {
        Rk4 {
            a: system.a.clone(),
            b: system.b.clone(),
            h,
        }
    }

    /// Advances `x` by `tau` \[s\] in `ceil(tau/h)` equal steps.
    pub fn advance(&self, x: &mut DVector<f64>, tau: f64) {
        if tau <= 0.0 {
            return;
        }
        let steps = (tau / self.h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = tau / steps as f64;
        let f = |x: &DVector<f64>| &self.a * x + &self.b;
        for _ in 0..steps {
            let k1 = f(x);
            let k2 = f(&(&*x + &k1 * (h / 2.0)));
            let k3 = f(&(&*x + &k2 * (h / 2.0)));
            let k4 = f(&(&*x + &k3 * h));
            *x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
    }
}
