//! Lateral stability without walking in time: the critical number of walkers of each lateral
//! mode, by Arup's formula and by the complex eigenvalues of the bridge with its walkers smeared
//! over the deck as equivalent damping and added mass.
//!
//! **Arup** (Dallard et al. 2001, as Macdonald 2009 Eq. 1.1 quotes it): each walker adds a
//! damping `−k` to the deck where it stands; a uniform crowd of N on a mode of frequency f,
//! damping ratio ζ and modal mass M (unit-peak shape φ, walked length L) has zero net damping at
//! `N_crit = 4π ζ f M / (k ⟨φ²⟩)`, `⟨φ²⟩ = (1/L)∫φ² dx` (½ for a half sine: `8π ζ f M / k`).
//!
//! **Eigenvalues** (McRobie's complex-mode method, as DynSys's `LatSync_McRobie` implements
//! it): N walkers spread evenly over the walking line add `N c_p(f) E` to the modal damping and
//! `N ΔM(f) E` to the modal mass, `E = (1/L)∫ψ ψᵀ dx` over the kept modes' rows ψ(x) = Φᵀ r(x)
//! (dampers and occupants are the bridge's own DOFs, so a TMD enters as it is). The curves are
//! evaluated at each pole's own damped frequency, by a p–k iteration per pole; `N_crit` is the
//! smallest N at which a pole's damping ratio reaches zero.

use biodyn::lateral::{LateralPedestrian, steady_state_coefficients};
use fe_beam::Bridge;
use nalgebra::{Complex, DMatrix};
use pbi_param::{Num, ParameterError};
use pbi_types::{BridgeOperators, ModelError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Arup's lateral walking force coefficient, `k = 300 N s/m` "within the frequency range
/// 0.5–1 Hz" (Dallard et al. 2001b, quoted by Macdonald 2009, §1).
pub const ARUP_K_N_S_PER_M: f64 = 300.0;

/// Arup's critical number of walkers (see the module's docs): `None` when `k ≤ 0`.
pub fn arup_critical_number(
    frequency_hz: f64,
    damping_ratio: f64,
    modal_mass_kg: f64,
    mean_square_shape: f64,
    k_n_s_per_m: f64,
) -> Option<f64> {
    (k_n_s_per_m > 0.0 && mean_square_shape > 0.0).then(|| {
        4.0 * PI * damping_ratio * frequency_hz * modal_mass_kg / (k_n_s_per_m * mean_square_shape)
    })
}

/// A walker's equivalent damping c_p [N s/m] and added mass ΔM \[kg\] against the deck's
/// frequency.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// The same at every frequency (Arup's: `c_p = −k`, `ΔM = 0`).
    Constant {
        /// c_p [N s/m].
        damping_n_s_per_m: f64,
        /// ΔM \[kg\].
        added_mass_kg: f64,
    },
    /// Linear between tabulated frequencies, held beyond the ends.
    Table {
        /// Frequencies \[Hz\], increasing.
        frequencies_hz: Vec<f64>,
        /// c_p at each [N s/m].
        damping_n_s_per_m: Vec<f64>,
        /// ΔM at each \[kg\].
        added_mass_kg: Vec<f64>,
    },
    /// The walker's own, in closed form ([`steady_state_coefficients`]).
    Walker {
        /// The body.
        body: LateralPedestrian,
        /// Its lateral gait frequency \[Hz\] (half the pace).
        lateral_frequency_hz: f64,
        /// g \[m/s²\].
        gravity_m_s2: f64,
    },
}

impl Curve {
    /// Arup's constant coefficient (no added mass).
    pub fn arup(k_n_s_per_m: f64) -> Curve {
        Curve::Constant {
            damping_n_s_per_m: -k_n_s_per_m,
            added_mass_kg: 0.0,
        }
    }

    /// DynSys's default curves (`ped_dyn.LatSync_McRobie`, v1.6.1): c_p = 0, −300, −300, 0, 0
    /// N s/m at 0, 0.5, 1.0, 1.5, 2.0 Hz ("a conservative representation of Fig. 9(a)" of
    /// Macdonald 2009) and ΔM = +70, −45, −45, 0, 0 kg at 0, 0.5, 0.8, 1.25, 2.0 Hz; on one grid.
    pub fn dynsys() -> Curve {
        let f_c = [0.0, 0.5, 1.0, 1.5, 2.0];
        let c = [0.0, -300.0, -300.0, 0.0, 0.0];
        let f_m = [0.0, 0.5, 0.8, 1.25, 2.0];
        let m = [70.0, -45.0, -45.0, 0.0, 0.0];
        let mut grid: Vec<f64> = f_c.iter().chain(&f_m).copied().collect();
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        Curve::Table {
            damping_n_s_per_m: grid.iter().map(|&f| linear(&f_c, &c, f)).collect(),
            added_mass_kg: grid.iter().map(|&f| linear(&f_m, &m, f)).collect(),
            frequencies_hz: grid,
        }
    }

    /// `(c_p, ΔM)` at `frequency_hz`.
    pub fn at(&self, frequency_hz: f64) -> Result<(f64, f64), ModelError> {
        Ok(match self {
            Curve::Constant {
                damping_n_s_per_m,
                added_mass_kg,
            } => (*damping_n_s_per_m, *added_mass_kg),
            Curve::Table {
                frequencies_hz,
                damping_n_s_per_m,
                added_mass_kg,
            } => (
                linear(frequencies_hz, damping_n_s_per_m, frequency_hz),
                linear(frequencies_hz, added_mass_kg, frequency_hz),
            ),
            Curve::Walker {
                body,
                lateral_frequency_hz,
                gravity_m_s2,
            } => {
                let c = steady_state_coefficients(
                    body,
                    *lateral_frequency_hz,
                    frequency_hz,
                    *gravity_m_s2,
                )?;
                (c.damping_n_s_per_m, c.added_mass_kg)
            }
        })
    }
}

/// Linear interpolation in a table, held beyond its ends.
fn linear(x: &[f64], y: &[f64], at: f64) -> f64 {
    match x.iter().position(|&xi| xi > at) {
        None => *y.last().expect("a table has rows"),
        Some(0) => y[0],
        Some(i) => y[i - 1] + (y[i] - y[i - 1]) * (at - x[i - 1]) / (x[i] - x[i - 1]),
    }
}

/// One pole of the bridge with its walkers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Pole {
    /// Damped frequency \[Hz\].
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|` [-].
    pub damping_ratio: f64,
}

/// The bridge's lateral modes with walkers smeared over the walking line.
#[derive(Debug, Clone)]
pub struct Smeared {
    operators: BridgeOperators,
    /// `E = (1/L)∫ψ ψᵀ dx` over the kept modes.
    spread: DMatrix<f64>,
    /// The largest ordinate of each kept mode along the walking line.
    peaks: Vec<f64>,
}

/// A lateral mode as Arup's formula reads it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ModeFacts {
    /// 1-based mode number.
    pub mode: usize,
    /// Natural frequency \[Hz\].
    pub frequency_hz: f64,
    /// Damping ratio (of the undamped mode, `D_jj / 2ω_j`) [-].
    pub damping_ratio: f64,
    /// Modal mass of the shape scaled to a largest ordinate of 1 along the walking line \[kg\].
    pub modal_mass_kg: f64,
    /// The mean of that shape's square over the walking line, ⟨φ²⟩ [-] (½ for a half sine).
    pub mean_square_shape: f64,
}

/// Points of the walking line the spread matrix is integrated over (Simpson's rule).
pub const SPREAD_SAMPLES: usize = 4000;

impl Smeared {
    /// The bridge's kept modes (all when `None`) and their spread matrix.
    pub fn new(bridge: &Bridge, modes: Option<usize>) -> Result<Smeared, ModelError> {
        let operators = BridgeOperators::new(bridge, modes)?;
        let k = operators.modes;
        let length = bridge.line.deck_length_m();
        let mut spread = DMatrix::zeros(k, k);
        let mut peaks = vec![0.0f64; k];
        for s in 0..=SPREAD_SAMPLES {
            let x = length * s as f64 / SPREAD_SAMPLES as f64;
            let r = nalgebra::DVector::from_vec(bridge.interpolation_row(x)?);
            let psi = operators.participation(&r);
            for (p, v) in peaks.iter_mut().zip(psi.iter()) {
                *p = p.max(v.abs());
            }
            let w = match s {
                0 | SPREAD_SAMPLES => 1.0,
                s if s % 2 == 1 => 4.0,
                _ => 2.0,
            } / (3.0 * SPREAD_SAMPLES as f64);
            spread.ger(w, &psi, &psi, 1.0);
        }
        Ok(Smeared {
            operators,
            spread,
            peaks,
        })
    }

    /// The kept modes' frequency, damping, unit-peak modal mass and ⟨φ²⟩.
    pub fn modes(&self) -> Vec<ModeFacts> {
        (0..self.operators.modes)
            .map(|j| {
                let omega = self.operators.omega[j];
                let mass = 1.0 / self.peaks[j].powi(2);
                ModeFacts {
                    mode: j + 1,
                    frequency_hz: omega / (2.0 * PI),
                    damping_ratio: self.operators.modal_damping[(j, j)] / (2.0 * omega),
                    modal_mass_kg: mass,
                    mean_square_shape: self.spread[(j, j)] * mass,
                }
            })
            .collect()
    }

    /// The spread matrix `E` [1/kg].
    pub fn spread(&self) -> &DMatrix<f64> {
        &self.spread
    }

    /// The poles (upper half-plane, by frequency) with `walkers` walkers whose coefficients
    /// are `(c_p, ΔM)` at every pole alike.
    fn poles_with(&self, walkers: f64, damping: f64, added_mass: f64) -> Vec<Complex<f64>> {
        let k = self.operators.modes;
        let mass = DMatrix::identity(k, k) + &self.spread * (walkers * added_mass);
        let c = &self.operators.modal_damping + &self.spread * (walkers * damping);
        let stiffness = DMatrix::from_diagonal(&self.operators.omega.map(|w| w * w));
        let Some(inverse) = mass.clone().try_inverse() else {
            return Vec::new();
        };
        let mut a = DMatrix::zeros(2 * k, 2 * k);
        a.view_mut((0, k), (k, k)).fill_with_identity();
        a.view_mut((k, 0), (k, k))
            .copy_from(&(-(&inverse * stiffness)));
        a.view_mut((k, k), (k, k)).copy_from(&(-(&inverse * c)));
        let mut poles: Vec<Complex<f64>> = a
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|l| l.im > 0.0)
            .collect();
        poles.sort_by(|a, b| a.im.total_cmp(&b.im));
        poles
    }

    /// Every pole with `walkers` walkers, the curve evaluated at each pole's own damped
    /// frequency: a p–k iteration per pole, each followed from the bridge's own pole as the
    /// crowd grows (so that no two poles are taken for one where they come close); a pole that
    /// turns overdamped is left out.
    pub fn poles(&self, walkers: f64, curve: &Curve) -> Result<Vec<Pole>, ModelError> {
        let mut tracked = self.poles_with(0.0, 0.0, 0.0);
        let mut n = 0.0;
        while n < walkers {
            let next = continuation_step(n).min(walkers);
            (n, tracked) = self.advance(n, next, &tracked, curve)?;
        }
        Ok(tracked.iter().map(|&l| pole_of(l)).collect())
    }

    /// The poles at `to` walkers followed from `tracked`, those at `from`: the step halved
    /// until every pole's iteration converges on a pole of its own.
    fn advance(
        &self,
        from: f64,
        to: f64,
        tracked: &[Complex<f64>],
        curve: &Curve,
    ) -> Result<(f64, Vec<Complex<f64>>), ModelError> {
        let mut target = to;
        for _ in 0..MAX_HALVINGS {
            if let Some(poles) = self.follow(target, tracked, curve)? {
                return Ok((target, poles));
            }
            target = 0.5 * (from + target);
        }
        Err(ModelError::Numerical(format!(
            "the lateral poles could not be followed from {} to {} walkers: two of them meet",
            Num(from),
            Num(to)
        )))
    }

    /// Each of `starts` iterated to its pole with `walkers` walkers; `None` when two end on
    /// the same pole (the step was too long) or one fails to converge. Overdamped poles drop.
    fn follow(
        &self,
        walkers: f64,
        starts: &[Complex<f64>],
        curve: &Curve,
    ) -> Result<Option<Vec<Complex<f64>>>, ModelError> {
        let mut out: Vec<Complex<f64>> = Vec::with_capacity(starts.len());
        let mut from: Vec<Complex<f64>> = Vec::with_capacity(starts.len());
        for &start in starts {
            let mut lambda = start;
            let mut converged = false;
            let mut overdamped = false;
            for _ in 0..MAX_ITERATIONS {
                let (c, m) = curve.at(lambda.im / (2.0 * PI))?;
                let poles = self.poles_with(walkers, c, m);
                let Some(next) = poles
                    .iter()
                    .min_by(|a, b| (*a - lambda).norm().total_cmp(&(*b - lambda).norm()))
                    .copied()
                else {
                    overdamped = true;
                    break;
                };
                let moved = (next - lambda).norm();
                lambda = next;
                if moved <= 1e-12 * lambda.norm() {
                    converged = true;
                    break;
                }
            }
            if overdamped {
                continue;
            }
            // Two poles that were apart must stay apart (two that started together, as two
            // identical dampers' own, may end together).
            let taken = out.iter().zip(&from).any(|(p, s)| {
                (*p - lambda).norm() <= 1e-9 * lambda.norm()
                    && (*s - start).norm() > 1e-6 * start.norm()
            });
            if !converged || taken {
                return Ok(None);
            }
            out.push(lambda);
            from.push(start);
        }
        Ok(Some(out))
    }

    /// The smallest number of walkers at which a pole's damping ratio reaches zero (to 1e-6 of
    /// it), and the pole there; `None` when no pole loses its damping up to `max_walkers`. The
    /// poles are followed from the bridge's own as the crowd grows, then bisected.
    pub fn critical_number(
        &self,
        curve: &Curve,
        max_walkers: f64,
    ) -> Result<Option<(f64, Pole)>, ModelError> {
        if !(max_walkers > 0.0 && max_walkers.is_finite()) {
            return Err(ParameterError::new(
                "max_walkers",
                Num(max_walkers),
                "must be a positive number",
            )
            .into());
        }
        let least = |poles: &[Complex<f64>]| {
            poles
                .iter()
                .map(|&l| pole_of(l))
                .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        };
        let bare = self.poles_with(0.0, 0.0, 0.0);
        if let Some(p) = least(&bare).filter(|p| p.damping_ratio <= 0.0) {
            return Ok(Some((0.0, p)));
        }
        let (mut lo, mut lo_poles) = (0.0, bare);
        loop {
            if lo >= max_walkers {
                return Ok(None);
            }
            let next = continuation_step(lo).min(max_walkers);
            let (hi, hi_poles) = self.advance(lo, next, &lo_poles, curve)?;
            if least(&hi_poles).is_some_and(|p| p.damping_ratio <= 0.0) {
                // Bisect between lo (stable) and hi (not), following from lo's poles.
                let mut hi = hi;
                let mut hi_poles = hi_poles;
                while hi - lo > 1e-6 * hi {
                    let mid = 0.5 * (lo + hi);
                    let (at, poles) = self.advance(lo, mid, &lo_poles, curve)?;
                    if least(&poles).is_some_and(|p| p.damping_ratio <= 0.0) {
                        (hi, hi_poles) = (at, poles);
                    } else {
                        (lo, lo_poles) = (at, poles);
                    }
                }
                let onset = least(&hi_poles).expect("an unstable pole");
                return Ok(Some((hi, onset)));
            }
            (lo, lo_poles) = (hi, hi_poles);
        }
    }
}

/// The next crowd size of the continuation from `walkers`: 5 % more, and at least one more.
fn continuation_step(walkers: f64) -> f64 {
    (walkers * 1.05).max(walkers + 1.0)
}

fn pole_of(lambda: Complex<f64>) -> Pole {
    Pole {
        frequency_hz: lambda.im / (2.0 * PI),
        damping_ratio: -lambda.re / lambda.norm(),
    }
}

/// Most halvings of one continuation step.
pub const MAX_HALVINGS: usize = 40;

/// Most p–k iterations of one pole.
pub const MAX_ITERATIONS: usize = 200;
