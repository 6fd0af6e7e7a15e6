//! Exact propagation of independent modal oscillators `q̈ⱼ + 2ζⱼωⱼ q̇ⱼ + ωⱼ² qⱼ = pⱼ(t)` under a
//! load that is linear over each step (first-order hold): with `z = [q, q̇, p, ṗ]`,
//! `ż = [[A, b, 0], [0, 0, 1], [0, 0, 0]] z`, whose exponential over h gives
//! `x₁ = Φ x₀ + Γ₀ p₀ + Γ₁ p₁` (exact for piecewise-linear p, and for free vibration).

use nalgebra::Matrix4;

/// The step matrices of one oscillator for one step length.
#[derive(Debug, Clone, Copy)]
struct Step {
    phi: [[f64; 2]; 2],
    g0: [f64; 2],
    g1: [f64; 2],
}

impl Step {
    fn new(omega: f64, zeta: f64, h: f64) -> Step {
        let mut m = Matrix4::<f64>::zeros();
        m[(0, 1)] = 1.0;
        m[(1, 0)] = -omega * omega;
        m[(1, 1)] = -2.0 * zeta * omega;
        m[(1, 2)] = 1.0;
        m[(2, 3)] = 1.0;
        let e = (m * h).exp();
        // x₁ = Φ x₀ + G₁ p₀ + G₂ ṗ with ṗ = (p₁ − p₀)/h.
        let g1 = [e[(0, 2)], e[(1, 2)]];
        let g2 = [e[(0, 3)] / h, e[(1, 3)] / h];
        Step {
            phi: [[e[(0, 0)], e[(0, 1)]], [e[(1, 0)], e[(1, 1)]]],
            g0: [g1[0] - g2[0], g1[1] - g2[1]],
            g1: g2,
        }
    }
}

/// A bank of modal oscillators with their step matrices for one nominal step.
#[derive(Debug, Clone)]
pub struct ModalBank {
    /// ωⱼ [rad/s].
    pub omega: Vec<f64>,
    /// ζⱼ [-].
    pub zeta: Vec<f64>,
    h: f64,
    steps: Vec<Step>,
}

impl ModalBank {
    /// Oscillators with frequencies `omega`, ratios `zeta`, nominal step `h` \[s\].
    pub fn new(omega: &[f64], zeta: &[f64], h: f64) -> ModalBank {
        ModalBank {
            steps: omega
                .iter()
                .zip(zeta)
                .map(|(&w, &z)| Step::new(w, z, h))
                .collect(),
            omega: omega.to_vec(),
            zeta: zeta.to_vec(),
            h,
        }
    }

    /// Number of oscillators.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// `true` when empty.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Advances `(q, v)` over `h` with loads `p0` at the start and `p1` at the end. Uses the
    /// cached matrices when `h` is the nominal step.
    pub fn step(&self, q: &mut [f64], v: &mut [f64], p0: &[f64], p1: &[f64], h: f64) {
        let own: Vec<Step>;
        // Steps that differ from the nominal one only by the rounding of the time grid (a
        // jitter of ~1e-15 s) reuse the cached matrices.
        let steps = if (h - self.h).abs() <= 1e-9 * self.h {
            &self.steps
        } else {
            own = self
                .omega
                .iter()
                .zip(&self.zeta)
                .map(|(&w, &z)| Step::new(w, z, h))
                .collect();
            &own
        };
        for (j, s) in steps.iter().enumerate() {
            let (q0, v0) = (q[j], v[j]);
            q[j] = s.phi[0][0] * q0 + s.phi[0][1] * v0 + s.g0[0] * p0[j] + s.g1[0] * p1[j];
            v[j] = s.phi[1][0] * q0 + s.phi[1][1] * v0 + s.g0[1] * p0[j] + s.g1[1] * p1[j];
            // A fast mode ringing down would otherwise pass through the (slow) subnormal range.
            if q[j].abs() < 1e-280 && v[j].abs() < 1e-280 {
                q[j] = 0.0;
                v[j] = 0.0;
            }
        }
    }

    /// `q̈ⱼ = pⱼ − 2ζⱼωⱼ q̇ⱼ − ωⱼ² qⱼ`.
    pub fn accel(&self, j: usize, q: f64, v: f64, p: f64) -> f64 {
        let w = self.omega[j];
        p - 2.0 * self.zeta[j] * w * v - w * w * q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Free vibration: the damped closed form; ramp load: the static response p/ω² once the
    /// transient has died out (heavy damping) is reached exactly.
    #[test]
    fn steps_are_exact_for_free_vibration_and_linear_loads() {
        let (w, z, h) = (12.0, 0.05, 0.013);
        let bank = ModalBank::new(&[w], &[z], h);
        let (mut q, mut v) = ([1.0], [0.0]);
        for _ in 0..100 {
            bank.step(&mut q, &mut v, &[0.0], &[0.0], h);
        }
        let t = 100.0 * h;
        let wd = w * (1.0 - z * z).sqrt();
        let exact = (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
        assert!((q[0] - exact).abs() < 1e-12);
        // Constant load from rest: q(t) = p/ω² (1 − free response).
        let (mut q, mut v) = ([0.0], [0.0]);
        for _ in 0..100 {
            bank.step(&mut q, &mut v, &[3.0], &[3.0], h);
        }
        assert!((q[0] - 3.0 / (w * w) * (1.0 - exact)).abs() < 1e-12);
    }
}
