//! The lateral walker: Macdonald's inverted pendulum balanced by Hof's foot-placement law
//! (J. H. G. Macdonald, *Lateral excitation of bridges by balancing pedestrians*, Proc. R. Soc. A
//! 465 (2009) 1055–1073; A. L. Hof et al., J. Biomech. 40 (2007) 451–457).
//!
//! The body is a point mass `m` on a rigid massless leg of length `L` whose foot, the centre
//! of pressure (CoP), stays at one place on the deck for a whole step. With `y` the lateral
//! position of the centre of mass (CoM) and `u` that of the CoP, both relative to the deck, and
//! `x` the deck's lateral displacement (Eqs 2.2, 2.3):
//!
//! ```text
//! ÿ = Ω_p² (y − u) − ẍ,      H = −m (ẍ + ÿ) = m Ω_p² (u − y),      Ω_p = √(g/L)
//! ```
//!
//! with `H` the force the walker applies to the deck (positive in the direction of `y`).
//! Footfalls come at the gait's own times, whatever the deck does (§4a: step timing is set by
//! the sagittal plane); the CoM's velocity is continuous through a footfall; the new foot is
//! placed a margin `b_min` beyond the extrapolated centre of mass (Eq. 4.4):
//!
//! ```text
//! u = y₀ + v₀/Ω_p ± b_min        (+ on the right foot, − on the left)
//! ```
//!
//! `v₀` the CoM's velocity relative to the deck ([`FootPlacement::Relative`], §4a) or absolute
//! ([`FootPlacement::Absolute`], §5c). The lateral gait frequency — one left and one right
//! step — is half the pace frequency.
//!
//! ```
//! use biodyn::lateral::{LateralPedestrian, steady_gait};
//! let walker = LateralPedestrian::MACDONALD_2009;
//! let gait = steady_gait(&walker, 0.9, 9.81)?;
//! // Macdonald (2009) §3a: a CoM sway of 11.4 mm with step width 92 mm.
//! assert!((gait.sway_m - 0.0115).abs() < 2e-4);
//! # Ok::<(), biodyn::PedestrianError>(())
//! ```

use crate::PedestrianError;
use nalgebra::Complex;
use pbi_param::{Num, ParameterError, non_negative, positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which velocity of the centre of mass the foot-placement law reads.
#[derive(
    schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum FootPlacement {
    /// The CoM's velocity relative to the deck (Macdonald 2009 §4a; his standard law, default).
    #[default]
    Relative,
    /// The CoM's absolute velocity (Macdonald 2009 §5c, his dashed curves).
    Absolute,
}

impl FootPlacement {
    /// The law's name as files write it: `relative` or `absolute`.
    pub fn name(self) -> &'static str {
        match self {
            FootPlacement::Relative => "relative",
            FootPlacement::Absolute => "absolute",
        }
    }
}

/// The foot a step stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Foot {
    /// The right foot: the CoP is placed beyond the extrapolated CoM to the right (+).
    Right,
    /// The left foot (−).
    Left,
}

impl Foot {
    /// +1 for the right foot, −1 for the left.
    pub fn sign(self) -> f64 {
        match self {
            Foot::Right => 1.0,
            Foot::Left => -1.0,
        }
    }

    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::Right => Foot::Left,
            Foot::Left => Foot::Right,
        }
    }
}

/// The lateral walker's parameters.
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LateralPedestrian {
    /// Body mass m \[kg\].
    pub mass_kg: f64,
    /// Inverted-pendulum length L, from the centre of pressure to the centre of mass \[m\]
    /// (1.34 × the leg length, Hof et al. 2005).
    pub pendulum_length_m: f64,
    /// Margin of stability b_min \[m\]: how far beyond the extrapolated centre of mass each
    /// foot is placed.
    pub margin_m: f64,
    /// Which CoM velocity the foot-placement law reads.
    #[serde(default)]
    pub placement: FootPlacement,
}

impl LateralPedestrian {
    /// Macdonald (2009) Table 1: 70 kg, L = 1.2 m, b_min = 15.7 mm (with a lateral gait of
    /// 0.9 Hz, a pace of 1.8 Hz; Table 1's step width of 92 mm is the steady gait's).
    pub const MACDONALD_2009: LateralPedestrian = LateralPedestrian {
        mass_kg: 70.0,
        pendulum_length_m: 1.2,
        margin_m: 0.0157,
        placement: FootPlacement::Relative,
    };

    /// The averages of Hof et al. (2007) as a MATLAB script of this model (dated 14/5/07,
    /// apparently Macdonald's) uses them: 76.9 kg, L = 1.17 m, b_min = 15.7 mm. Second-hand:
    /// the script was read, Hof et al. (2007) was not.
    pub const HOF_2007: LateralPedestrian = LateralPedestrian {
        mass_kg: 76.9,
        pendulum_length_m: 1.17,
        margin_m: 0.0157,
        placement: FootPlacement::Relative,
    };

    /// The names of the presets, as [`LateralPedestrian::preset`] takes them.
    pub const PRESETS: [&'static str; 2] = ["macdonald2009", "hof2007"];

    /// A preset by name (`macdonald2009`, `hof2007`, any case).
    pub fn preset(name: &str) -> Result<LateralPedestrian, PedestrianError> {
        match name.to_ascii_lowercase().as_str() {
            "macdonald2009" => Ok(Self::MACDONALD_2009),
            "hof2007" => Ok(Self::HOF_2007),
            _ => Err(PedestrianError::UnknownLateralPreset(name.into())),
        }
    }

    /// The walker with the margin that gives a steady gait of step width `step_width_m` on a
    /// rigid floor at the lateral gait frequency `lateral_frequency_hz` (Macdonald §3:
    /// `b_min = (d/2)(1 − tanh(Ω_p/4f_p))`).
    pub fn with_step_width(
        mut self,
        step_width_m: f64,
        lateral_frequency_hz: f64,
        gravity_m_s2: f64,
    ) -> Result<LateralPedestrian, PedestrianError> {
        positive("step_width_m", step_width_m)?;
        if step_width_m > 1.0 {
            return Err(ParameterError::new(
                "step_width_m",
                Num(step_width_m),
                "is the distance between the feet: at most 1 m (a person's is about 0.09 m)",
            )
            .into());
        }
        check_gait(lateral_frequency_hz, gravity_m_s2)?;
        self.margin_m = 0.5
            * step_width_m
            * (1.0 - (self.omega_rad_s(gravity_m_s2) / (4.0 * lateral_frequency_hz)).tanh());
        Ok(self)
    }

    /// Checks mass and length positive, the margin non-negative.
    pub fn validate(&self) -> Result<(), PedestrianError> {
        positive("mass_kg", self.mass_kg)?;
        positive("pendulum_length_m", self.pendulum_length_m)?;
        let length = self.pendulum_length_m;
        if !(MIN_PENDULUM_LENGTH_M..=MAX_PENDULUM_LENGTH_M).contains(&length) {
            let bound = if length < MIN_PENDULUM_LENGTH_M {
                format!("at least {MIN_PENDULUM_LENGTH_M}")
            } else {
                format!("at most {MAX_PENDULUM_LENGTH_M}")
            };
            return Err(ParameterError::new(
                "pendulum_length_m",
                Num(length),
                format!(
                    "is the distance from the foot to the centre of mass: {bound} m (a \
                     person's is about 1.2 m)"
                ),
            )
            .into());
        }
        non_negative("margin_m", self.margin_m)?;
        if self.margin_m > MAX_MARGIN_M {
            return Err(ParameterError::new(
                "margin_m",
                Num(self.margin_m),
                format!(
                    "is how far beyond the extrapolated centre of mass a foot is placed: at most \
                     {MAX_MARGIN_M} m (measured: 14–18 mm, Hof et al. 2007)"
                ),
            )
            .into());
        }
        Ok(())
    }

    /// The pendulum's circular frequency Ω_p = √(g/L) [rad/s] (its unstable eigenvalue).
    pub fn omega_rad_s(&self, gravity_m_s2: f64) -> f64 {
        (gravity_m_s2 / self.pendulum_length_m).sqrt()
    }

    /// Where the foot of a new step is placed, relative to the deck \[m\] (Eq. 4.4): `y_m` and
    /// `v_m_per_s` the CoM's position and velocity relative to the deck at the footfall,
    /// `deck_velocity_m_per_s` the deck's (read by the absolute law only).
    pub fn foot_position_m(
        &self,
        foot: Foot,
        y_m: f64,
        v_m_per_s: f64,
        deck_velocity_m_per_s: f64,
        omega_rad_s: f64,
    ) -> f64 {
        let v = match self.placement {
            FootPlacement::Relative => v_m_per_s,
            FootPlacement::Absolute => v_m_per_s + deck_velocity_m_per_s,
        };
        y_m + v / omega_rad_s + foot.sign() * self.margin_m
    }
}

/// The longest pendulum a walker may have \[m\].
pub const MAX_PENDULUM_LENGTH_M: f64 = 3.0;
/// The shortest \[m\] (a small child's is about 0.6 m).
pub const MIN_PENDULUM_LENGTH_M: f64 = 0.1;
/// The slowest lateral gait \[Hz\] (half a pace of 0.5 Hz): at slower gaits a step lasts so
/// many pendulum time constants that the closed forms lose their digits.
pub const MIN_LATERAL_FREQUENCY_HZ: f64 = 0.25;
/// The fastest lateral gait \[Hz\] (half the fastest pace, 5 Hz).
pub const MAX_LATERAL_FREQUENCY_HZ: f64 = 2.5;

/// Checks a lateral gait frequency \[Hz\] (half the pace) and g \[m/s²\] for the closed forms.
pub fn check_gait(lateral_frequency_hz: f64, gravity_m_s2: f64) -> Result<(), PedestrianError> {
    positive("lateral_frequency_hz", lateral_frequency_hz)?;
    if !(MIN_LATERAL_FREQUENCY_HZ..=MAX_LATERAL_FREQUENCY_HZ).contains(&lateral_frequency_hz) {
        return Err(ParameterError::new(
            "lateral_frequency_hz",
            Num(lateral_frequency_hz),
            format!(
                "the lateral gait (half the pace) must lie in [{MIN_LATERAL_FREQUENCY_HZ}, \
                 {MAX_LATERAL_FREQUENCY_HZ}] Hz: paces of 0.5 to 5 Hz (walking 1.6–2.4)"
            ),
        )
        .into());
    }
    positive("gravity_m_s2", gravity_m_s2)?;
    if gravity_m_s2 > 100.0 {
        return Err(ParameterError::new(
            "gravity_m_s2",
            Num(gravity_m_s2),
            "must be at most 100 m/s² (9.81 on Earth)",
        )
        .into());
    }
    Ok(())
}
/// The largest margin of stability \[m\] (a foot placed half a metre beyond the extrapolated
/// CoM is no longer walking).
pub const MAX_MARGIN_M: f64 = 0.5;

/// The steady gait on a rigid floor (Macdonald 2009 §3: Eqs 3.2–3.4).
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyGait {
    /// Step width d, between the feet's centres of pressure \[m\].
    pub step_width_m: f64,
    /// The largest lateral excursion of the centre of mass from the walking line \[m\].
    pub sway_m: f64,
    /// The CoM's speed at each footfall [m/s].
    pub footfall_speed_m_per_s: f64,
    /// Amplitudes of the lateral force's first harmonics at 1, 2, 3, … × the lateral gait
    /// frequency, as fractions of the body weight (the even ones are zero).
    pub force_harmonics: Vec<f64>,
}

/// How many harmonics [`steady_gait`] gives.
pub const STEADY_GAIT_HARMONICS: usize = 5;

/// The steady gait of `walker` on a rigid floor at the lateral gait frequency
/// `lateral_frequency_hz` (= pace/2), in closed form: on the right foot, from a footfall,
/// `y = u (1 − cosh Ω_p s + tanh(Ω_p/4f) sinh Ω_p s)`, `u = d/2`.
pub fn steady_gait(
    walker: &LateralPedestrian,
    lateral_frequency_hz: f64,
    gravity_m_s2: f64,
) -> Result<SteadyGait, PedestrianError> {
    walker.validate()?;
    check_gait(lateral_frequency_hz, gravity_m_s2)?;
    let omega = walker.omega_rad_s(gravity_m_s2);
    let half_step = omega / (4.0 * lateral_frequency_hz);
    let t = half_step.tanh();
    let u = walker.margin_m / (1.0 - t);
    // H = m u Ω² (cosh Ω s − tanh(Ω/4f) sinh Ω s) on the right foot over s ∈ [0, 1/2f], and
    // its negative on the left: an odd half-wave symmetry, so only odd harmonics. The n-th
    // harmonic's complex amplitude is (2/T)∫₀^T H e^{−i n ω s} ds over the cycle T = 1/f, or
    // (4/T)∫ over the right step for odd n.
    let cycle = 1.0 / lateral_frequency_hz;
    let step = 0.5 * cycle;
    let weight = walker.mass_kg * gravity_m_s2;
    let force_harmonics = (1..=STEADY_GAIT_HARMONICS)
        .map(|n| {
            if n % 2 == 0 {
                return 0.0;
            }
            let w = Complex::new(0.0, -(n as f64) * 2.0 * PI * lateral_frequency_hz);
            let (ch, sh) = hyperbolic_moments(omega, w, 0.0, step);
            let amplitude = walker.mass_kg * u * omega * omega * (ch - sh * t) * (4.0 / cycle);
            amplitude.norm() / weight
        })
        .collect();
    Ok(SteadyGait {
        step_width_m: 2.0 * u,
        sway_m: u * (1.0 - 1.0 / half_step.cosh()),
        footfall_speed_m_per_s: u * omega * t,
        force_harmonics,
    })
}

/// `(∫ cosh(Ω s) e^{w s} ds, ∫ sinh(Ω s) e^{w s} ds)` over `[s₀, s₁]`, in closed form.
fn hyperbolic_moments(
    omega: f64,
    w: Complex<f64>,
    s0: f64,
    s1: f64,
) -> (Complex<f64>, Complex<f64>) {
    let plus = exponential_moment(w + omega, s0, s1);
    let minus = exponential_moment(w - omega, s0, s1);
    ((plus + minus) * 0.5, (plus - minus) * 0.5)
}

/// `∫ e^{a s} ds` over `[s₀, s₁]`, with its limit `s₁ − s₀` as `a → 0`.
fn exponential_moment(a: Complex<f64>, s0: f64, s1: f64) -> Complex<f64> {
    let h = s1 - s0;
    let ah = a * h;
    // (e^{a s₁} − e^{a s₀})/a = e^{a s₀} h (e^{ah} − 1)/(ah); the ratio by its series near 0.
    let ratio = if ah.norm() < 1e-5 {
        Complex::new(1.0, 0.0) + ah * 0.5 + ah * ah / 6.0
    } else {
        ((ah).exp() - 1.0) / ah
    };
    (a * s0).exp() * ratio * h
}

/// The walker's equivalent damping and added mass on a deck moving harmonically (Macdonald
/// 2009 Eqs 5.3, 5.4): the part of its lateral force at the deck's frequency read as
/// `H = −c_p ẋ − ΔM ẍ`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EquivalentCoefficients {
    /// The deck's frequency f_b \[Hz\].
    pub frequency_hz: f64,
    /// Equivalent damping per walker c_p = −k [N·s/m] (negative: the walker feeds the deck).
    pub damping_n_s_per_m: f64,
    /// Equivalent added mass per walker ΔM \[kg\].
    pub added_mass_kg: f64,
}

/// How Macdonald's averages are taken (§5b: "averages over at least 100 bridge cycles,
/// starting after 30 cycles", Fig. 9 over 200).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Averaging {
    /// Deck amplitude X \[m\] (the coefficients do not depend on it; Fig. 4 uses 2 mm).
    pub amplitude_m: f64,
    /// Deck cycles run before averaging, for the walker's start to die out.
    pub warm_up_cycles: usize,
    /// Deck cycles averaged over.
    pub cycles: usize,
    /// Time lags τ of the deck's motion from the first right footfall, spread evenly over one
    /// deck cycle; the averages are over all of them (they make the result exact for a deck
    /// whose frequency is a multiple of the gait's, where one lag never visits the others).
    pub lags: usize,
}

impl Default for Averaging {
    fn default() -> Averaging {
        Averaging {
            amplitude_m: 0.002,
            warm_up_cycles: 30,
            cycles: 200,
            lags: 8,
        }
    }
}

/// The largest number of steps [`equivalent_coefficients`] simulates over all lags.
pub const MAX_AVERAGING_STEPS: f64 = 1e8;

/// The walker's equivalent coefficients on a deck `x = X sin ω_b(t − τ)` at `deck_frequency_hz`,
/// by Macdonald's procedure: the walker simulated step by step in closed form (Eq. 4.2) from its
/// steady rigid-floor gait, with its own footfall timing and the foot-placement law, and the
/// components of its force in phase with the deck's velocity and acceleration (Eqs 5.1, 5.2)
/// integrated exactly over `averaging.cycles` deck cycles after `averaging.warm_up_cycles`, for
/// each of `averaging.lags` time lags, averaged.
pub fn equivalent_coefficients(
    walker: &LateralPedestrian,
    lateral_frequency_hz: f64,
    deck_frequency_hz: f64,
    gravity_m_s2: f64,
    averaging: &Averaging,
) -> Result<EquivalentCoefficients, PedestrianError> {
    walker.validate()?;
    check_gait(lateral_frequency_hz, gravity_m_s2)?;
    positive("frequency_hz", deck_frequency_hz)?;
    positive("amplitude_m", averaging.amplitude_m)?;
    positive("cycles", averaging.cycles as f64)?;
    positive("lags", averaging.lags as f64)?;
    let deck_cycle = 1.0 / deck_frequency_hz;
    let step = 0.5 / lateral_frequency_hz;
    // In floating point: the counts' sum may not fit a usize.
    let end_s = (averaging.warm_up_cycles as f64 + averaging.cycles as f64 + 1.0) * deck_cycle;
    let steps = end_s / step * averaging.lags as f64;
    if steps > MAX_AVERAGING_STEPS {
        return Err(ParameterError::new(
            "cycles",
            averaging.cycles,
            format!(
                "with {} lags and the deck at {} Hz, the walk takes {} steps; at most {} are \
                 simulated",
                averaging.lags,
                Num(deck_frequency_hz),
                Num(steps.round()),
                Num(MAX_AVERAGING_STEPS)
            ),
        )
        .into());
    }
    let omega = walker.omega_rad_s(gravity_m_s2);
    let w_b = 2.0 * PI * deck_frequency_hz;
    let x = averaging.amplitude_m;
    // The particular solution on the deck's motion: y_p = −A sin ω_b(t − τ) (Eq. 4.2).
    let a = x / (1.0 + (omega / w_b).powi(2));
    let gait = steady_gait(walker, lateral_frequency_hz, gravity_m_s2)?;
    let mut sum = Complex::new(0.0, 0.0);
    for lag in 0..averaging.lags {
        let tau = lag as f64 / averaging.lags as f64 * deck_cycle;
        let from = tau + averaging.warm_up_cycles as f64 * deck_cycle;
        let to = from + averaging.cycles as f64 * deck_cycle;
        // The steady rigid-floor gait at the first right footfall: y₀ = 0, v₀ = u Ω tanh.
        let (mut y0, mut v0) = (0.0, gait.footfall_speed_m_per_s);
        let mut foot = Foot::Right;
        // ∫ H e^{−iω_b(t − τ)} dt over [from, to] = (T/2)(H_v + i H_a).
        let mut integral = Complex::new(0.0, 0.0);
        let mut k = 0usize;
        loop {
            let t0 = k as f64 * step;
            if t0 >= to {
                break;
            }
            let phase = w_b * (t0 - tau);
            let deck_velocity = x * w_b * phase.cos();
            let u = walker.foot_position_m(foot, y0, v0, deck_velocity, omega);
            let c1 = y0 - u + a * phase.sin();
            let c2 = v0 / omega + (w_b / omega) * a * phase.cos();
            // The part of the step inside [from, to].
            let (s0, s1) = ((from - t0).max(0.0), (to - t0).min(step));
            if s1 > s0 {
                // H = −mΩ²(c₁ cosh Ωs + c₂ sinh Ωs − A sin ω_b(t − τ)), t = t₀ + s.
                let e = Complex::from_polar(1.0, -phase);
                let (ch, sh) = hyperbolic_moments(omega, Complex::new(0.0, -w_b), s0, s1);
                // ∫ sin θ e^{−iθ} ds = ∫ (1 − e^{−2iθ})/(2i) ds, θ = phase + ω_b s.
                let twice = exponential_moment(Complex::new(0.0, -2.0 * w_b), s0, s1)
                    * Complex::from_polar(1.0, -2.0 * phase);
                let sine = (Complex::new(s1 - s0, 0.0) - twice) / Complex::new(0.0, 2.0);
                integral -= (e * (ch * c1 + sh * c2) - sine * a) * (walker.mass_kg * omega * omega);
            }
            // The state at the end of the step (CoM velocity continuous into the next).
            let (c, s) = ((omega * step).cosh(), (omega * step).sinh());
            let end_phase = phase + w_b * step;
            y0 = u + c1 * c + c2 * s - a * end_phase.sin();
            v0 = omega * (c1 * s + c2 * c) - a * w_b * end_phase.cos();
            foot = foot.other();
            k += 1;
        }
        sum += integral * (2.0 / (to - from));
    }
    let mean = sum / averaging.lags as f64;
    // H_v = Re, H_a = Im; c_p = −H_v/(X ω_b), ΔM = −H_a/(X ω_b²).
    Ok(EquivalentCoefficients {
        frequency_hz: deck_frequency_hz,
        damping_n_s_per_m: -mean.re / (x * w_b),
        added_mass_kg: -mean.im / (x * w_b * w_b),
    })
}

/// The same coefficients as the limit of [`equivalent_coefficients`] over infinitely many
/// cycles, in closed form: the walker's steady-state response to the deck as a phasor. The part
/// of the walker's motion the deck drives is linear, periodic with the step (the feet's
/// alternating margins only add the rigid-floor gait, at odd harmonics of the gait frequency,
/// which averages out over the lags), and its velocity at footfall k carries over to footfall
/// k + 1 as `e^{−Ω_p T}` (the foot placement cancels the pendulum's unstable mode), so the steady
/// state is one geometric sum. An independent route to the same numbers, and instant.
pub fn steady_state_coefficients(
    walker: &LateralPedestrian,
    lateral_frequency_hz: f64,
    deck_frequency_hz: f64,
    gravity_m_s2: f64,
) -> Result<EquivalentCoefficients, PedestrianError> {
    walker.validate()?;
    check_gait(lateral_frequency_hz, gravity_m_s2)?;
    positive("frequency_hz", deck_frequency_hz)?;
    let omega = walker.omega_rad_s(gravity_m_s2);
    let w_b = 2.0 * PI * deck_frequency_hz;
    let step = 0.5 / lateral_frequency_hz;
    let i = Complex::new(0.0, 1.0);
    // Deck x = Re(e^{iω_b t}) (X = 1); z = y − u, z̈ = Ω² z − ẍ, particular z_p = −A e^{iω_b t}.
    let a = w_b * w_b / (w_b * w_b + omega * omega);
    // At a footfall (per unit e^{iω_b t_k}): z(0) = −(v₀ + [ẋ])/Ω, ż(0) = v₀, so
    // z = α cosh Ωs + β sinh Ωs − A e^{iω_b s} with α = −v₀/Ω + α₀, β = (v₀ + iω_b A)/Ω.
    let alpha0 = match walker.placement {
        FootPlacement::Relative => Complex::new(a, 0.0),
        FootPlacement::Absolute => a - i * w_b / omega,
    };
    let (c, s) = ((omega * step).cosh(), (omega * step).sinh());
    let advance = Complex::from_polar(1.0, w_b * step);
    // v₀ e^{iω_b T} = ż(T): v₀ (E − e^{−ΩT}) = α₀ Ω sinh ΩT + iω_b A (cosh ΩT − E).
    let v0 = (alpha0 * omega * s + i * w_b * a * (c - advance)) / (advance - (-omega * step).exp());
    let alpha = -v0 / omega + alpha0;
    let beta = (v0 + i * w_b * a) / omega;
    // The harmonic at ω_b: Ĥ = (1/T)∫₀^T h(s) e^{−iω_b s} ds, h = −mΩ² z.
    let (ch, sh) = hyperbolic_moments(omega, Complex::new(0.0, -w_b), 0.0, step);
    let h = -(alpha * ch + beta * sh - a * step) * (walker.mass_kg * omega * omega / step);
    // Ĥ = ω_b² ΔM − iω_b c_p (H = −c_p ẋ − ΔM ẍ on x = e^{iω_b t}).
    Ok(EquivalentCoefficients {
        frequency_hz: deck_frequency_hz,
        damping_n_s_per_m: -h.im / w_b,
        added_mass_kg: h.re / (w_b * w_b),
    })
}
