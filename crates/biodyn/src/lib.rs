//! # biodyn
//!
//! The pedestrian substructure of the pedestrian-bridge interaction model (Eqs. 6–8 of the
//! paper): a body mass `m_p` on a spring `k_p` and dashpot `c_p`, excited by a velocity `ẇ(t₀)`
//! imparted at each heel strike:
//!
//! ```text
//! m_p ẅ + c_p ẇ + k_p w = −m_p ÿ_c,        F_con = c_p ẇ + k_p w
//! ```
//!
//! with `w` the displacement of the body centre of mass relative to the contact point (up
//! positive), `ÿ_c` the acceleration of the floor at the contact and `F_con` the force the walker
//! applies to the floor (up positive; a compressed spring, `w < 0`, pushes the floor down).
//!
//! ```
//! use biodyn::{Pedestrian, HeelStrikeRule, rigid_floor};
//! let sa = Pedestrian::preset("SA")?;
//! assert!((sa.natural_frequency_hz() - 2.5165).abs() < 1e-4);
//! let walk = rigid_floor(&sa, 1.9, 10, HeelStrikeRule::Set, 100.0)?;
//! assert_eq!(walk.time_s.len(), walk.body_accel_m_s2.len());
//! # Ok::<(), biodyn::PedestrianError>(())
//! ```

pub use pbi_param::{KeyPath, ParameterError};
use pbi_param::{Num, positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

pub mod identify;
pub mod lateral;

/// Errors of the pedestrian model; each names the key, the value and what is allowed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum PedestrianError {
    /// A parameter outside its range (its key as in a pedestrian file).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// An unknown preset name.
    #[error(
        "unknown pedestrian preset `{0}`: the presets are SA, SB and SC (Table 1 of the paper)"
    )]
    UnknownPreset(String),
    /// An unknown lateral walker preset.
    #[error(
        "unknown lateral walker preset `{0}`: the presets are macdonald2009 (Macdonald 2009, \
         Table 1) and hof2007 (the averages of Hof et al. 2007)"
    )]
    UnknownLateralPreset(String),
}

impl PedestrianError {
    /// The same error with `prefix` in front of its key, when it is a parameter error.
    pub fn within(self, prefix: impl Into<KeyPath>) -> PedestrianError {
        match self {
            PedestrianError::Parameter(e) => PedestrianError::Parameter(e.within(prefix)),
            other => other,
        }
    }
}

/// What a heel strike does to the relative velocity `ẇ`.
#[derive(
    schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum HeelStrikeRule {
    /// `ẇ ← ẇ(t₀)` (the paper's reading, default).
    #[default]
    Set,
    /// `ẇ ← ẇ + ẇ(t₀)`.
    Add,
}

impl HeelStrikeRule {
    /// The rule's name as files write it: `set` or `add`.
    pub fn name(self) -> &'static str {
        match self {
            HeelStrikeRule::Set => "set",
            HeelStrikeRule::Add => "add",
        }
    }
}

impl HeelStrikeRule {
    /// The relative velocity [m/s] just after a heel strike.
    pub fn apply(self, before_m_per_s: f64, kick_m_per_s: f64) -> f64 {
        match self {
            HeelStrikeRule::Set => kick_m_per_s,
            HeelStrikeRule::Add => before_m_per_s + kick_m_per_s,
        }
    }
}

/// The walker's biodynamic parameters (one row of Table 1).
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pedestrian {
    /// Body mass m_p \[kg\].
    pub mass_kg: f64,
    /// Damping coefficient c_p [N·s/m].
    pub damping_n_s_per_m: f64,
    /// Stiffness k_p [N/m].
    pub stiffness_n_per_m: f64,
    /// Relative velocity imparted at each heel strike, ẇ(t₀) [m/s].
    pub heel_strike_velocity_m_per_s: f64,
}

/// The highest natural frequency a walker's oscillator may have \[Hz\] (a stiffer body is, for
/// the bridge, a moving mass).
pub const MAX_NATURAL_FREQUENCY_HZ: f64 = 1000.0;

impl Pedestrian {
    /// Subject SA of Table 1: 56 kg, 212.5 N·s/m, 14 000 N/m, 0.30 m/s.
    pub const SA: Pedestrian = Pedestrian::new(56.0, 212.5, 14_000.0, 0.30);
    /// Subject SB of Table 1: 97 kg, 501.4 N·s/m, 20 000 N/m, 0.38 m/s.
    pub const SB: Pedestrian = Pedestrian::new(97.0, 501.4, 20_000.0, 0.38);
    /// Subject SC of Table 1: 72 kg, 273.2 N·s/m, 18 000 N/m, 0.22 m/s.
    pub const SC: Pedestrian = Pedestrian::new(72.0, 273.2, 18_000.0, 0.22);

    /// A pedestrian from its parameters (unchecked; see [`Pedestrian::validate`]).
    pub const fn new(
        mass_kg: f64,
        damping_n_s_per_m: f64,
        stiffness_n_per_m: f64,
        heel_strike_velocity_m_per_s: f64,
    ) -> Pedestrian {
        Pedestrian {
            mass_kg,
            damping_n_s_per_m,
            stiffness_n_per_m,
            heel_strike_velocity_m_per_s,
        }
    }

    /// A subject of Table 1 by name (`SA`, `SB`, `SC`, any case).
    pub fn preset(name: &str) -> Result<Pedestrian, PedestrianError> {
        match name.to_ascii_uppercase().as_str() {
            "SA" => Ok(Self::SA),
            "SB" => Ok(Self::SB),
            "SC" => Ok(Self::SC),
            _ => Err(PedestrianError::UnknownPreset(name.into())),
        }
    }

    /// The names of the presets.
    pub const PRESETS: [&'static str; 3] = ["SA", "SB", "SC"];

    /// Checks that mass, damping and stiffness are positive and the kick finite.
    pub fn validate(&self) -> Result<(), PedestrianError> {
        positive("mass_kg", self.mass_kg)?;
        positive("damping_n_s_per_m", self.damping_n_s_per_m)?;
        positive("stiffness_n_per_m", self.stiffness_n_per_m)?;
        pbi_param::finite(
            "heel_strike_velocity_m_per_s",
            self.heel_strike_velocity_m_per_s,
        )?;
        // A stiff enough body is, for the bridge, a moving mass; a far stiffer one (or a far
        // lighter) only makes the coupled system's numbers overflow. The walkers identified in
        // the paper (Table 1) lie at 2.2–2.6 Hz.
        let f = self.natural_frequency_hz();
        if !(f <= MAX_NATURAL_FREQUENCY_HZ) {
            // Blame the parameter further (in orders of magnitude) from subject SA's.
            let off = |v: f64, typical: f64| (v / typical).log10().abs();
            let (key, value) = if off(self.stiffness_n_per_m, Pedestrian::SA.stiffness_n_per_m)
                >= off(self.mass_kg, Pedestrian::SA.mass_kg)
            {
                ("stiffness_n_per_m", self.stiffness_n_per_m)
            } else {
                ("mass_kg", self.mass_kg)
            };
            return Err(ParameterError::new(
                key,
                pbi_param::Num(value),
                format!(
                    "gives the walker a natural frequency √(k_p/m_p)/2π of {} Hz (k_p = {} N/m, \
                     m_p = {} kg); it must not exceed \
                     {MAX_NATURAL_FREQUENCY_HZ} Hz (identified walkers: 2.2–2.6 Hz, Table 1)",
                    pbi_param::Num(f),
                    pbi_param::Num(self.stiffness_n_per_m),
                    pbi_param::Num(self.mass_kg)
                ),
            )
            .into());
        }
        Ok(())
    }

    /// Undamped natural circular frequency ω_n = √(k_p/m_p) [rad/s].
    pub fn omega_n(&self) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt()
    }

    /// Undamped natural frequency \[Hz\].
    pub fn natural_frequency_hz(&self) -> f64 {
        self.omega_n() / (2.0 * PI)
    }

    /// Damping ratio ζ = c_p / (2 √(k_p m_p)) [-].
    pub fn damping_ratio(&self) -> f64 {
        self.damping_n_s_per_m / (2.0 * (self.stiffness_n_per_m * self.mass_kg).sqrt())
    }

    /// Static compression of the spring under the body weight, `w = −m_p g / k_p` \[m\].
    pub fn static_displacement_m(&self, gravity_m_s2: f64) -> f64 {
        -self.mass_kg * gravity_m_s2 / self.stiffness_n_per_m
    }

    /// The state-space matrices of Eq. 8: state `[w, ẇ]`, input `ÿ_c`, outputs
    /// `[w, ẇ, ẅ, F_con]`. Returned as `(A, B, C, D)`.
    #[allow(clippy::type_complexity)]
    pub fn state_space(&self) -> ([[f64; 2]; 2], [f64; 2], [[f64; 2]; 4], [f64; 4]) {
        let (m, c, k) = (self.mass_kg, self.damping_n_s_per_m, self.stiffness_n_per_m);
        (
            [[0.0, 1.0], [-k / m, -c / m]],
            [0.0, -1.0],
            [[1.0, 0.0], [0.0, 1.0], [-k / m, -c / m], [k, c]],
            [0.0, 0.0, -1.0, 0.0],
        )
    }

    /// Contact force F_con = c_p ẇ + k_p w \[N\] (up positive, on the floor).
    pub fn contact_force_n(&self, w_m: f64, w_dot_m_per_s: f64) -> f64 {
        self.damping_n_s_per_m * w_dot_m_per_s + self.stiffness_n_per_m * w_m
    }

    /// Free response from `(w₀, ẇ₀)` after time `tau` \[s\] on a rigid floor: `(w, ẇ)`.
    /// Closed form for under-, critically and over-damped oscillators.
    pub fn free_response(&self, w0: f64, v0: f64, tau: f64) -> (f64, f64) {
        let wn = self.omega_n();
        let z = self.damping_ratio();
        if (z - 1.0).abs() < 1e-9 {
            // w = (w₀ + (v₀ + ω w₀) τ) e^{−ωτ}
            let e = (-wn * tau).exp();
            let b = v0 + wn * w0;
            let w = (w0 + b * tau) * e;
            let v = (b - wn * (w0 + b * tau)) * e;
            (w, v)
        } else if z < 1.0 {
            let wd = wn * (1.0 - z * z).sqrt();
            let s = z * wn;
            let e = (-s * tau).exp();
            let (sn, cs) = (wd * tau).sin_cos();
            let b = (v0 + s * w0) / wd;
            let w = e * (w0 * cs + b * sn);
            let v = e * (-s * (w0 * cs + b * sn) + wd * (-w0 * sn + b * cs));
            (w, v)
        } else {
            let r = wn * (z * z - 1.0).sqrt();
            let (l1, l2) = (-z * wn + r, -z * wn - r);
            // w = a e^{λ₁τ} + b e^{λ₂τ}, a + b = w₀, λ₁a + λ₂b = v₀.
            let a = (v0 - l2 * w0) / (l1 - l2);
            let b = w0 - a;
            let (e1, e2) = ((l1 * tau).exp(), (l2 * tau).exp());
            (a * e1 + b * e2, a * l1 * e1 + b * l2 * e2)
        }
    }
}

/// The highest pace frequency a gait may have \[Hz\]: people walk at 1.4–2.4 Hz and run up
/// to about 3.5 Hz (Bachmann & Ammann 1987, *Vibrations in structures induced by man and
/// machines*, Table 2.1); 5 Hz is a sprinter's cadence. A pace above it is a mistake (a sweep's
/// ratios given as frequencies, say), refused rather than run.
pub const MAX_PACE_FREQUENCY_HZ: f64 = 5.0;

/// Gait: how the walker steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// Pace (step) frequency F_p \[Hz\]: heel strikes per second.
    pub pace_frequency_hz: f64,
    /// Step length \[m\].
    pub step_length_m: f64,
}

impl Gait {
    /// Walking speed c = step length × F_p [m/s].
    pub fn walking_speed_m_per_s(&self) -> f64 {
        self.step_length_m * self.pace_frequency_hz
    }
    /// Step time 1/F_p \[s\].
    pub fn step_time_s(&self) -> f64 {
        1.0 / self.pace_frequency_hz
    }
    /// Checks both values.
    pub fn validate(&self) -> Result<(), PedestrianError> {
        positive("pace_frequency_hz", self.pace_frequency_hz)?;
        if self.pace_frequency_hz > MAX_PACE_FREQUENCY_HZ {
            return Err(ParameterError::new(
                "pace_frequency_hz",
                Num(self.pace_frequency_hz),
                format!(
                    "a person's pace is at most {MAX_PACE_FREQUENCY_HZ} Hz (walking 1.4–2.4, \
                     running to about 3.5)"
                ),
            )
            .into());
        }
        positive("step_length_m", self.step_length_m)?;
        Ok(())
    }
}

/// The walker on a rigid floor, sampled on a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidFloorWalk {
    /// Sample times \[s\], from 0.
    pub time_s: Vec<f64>,
    /// Relative displacement w \[m\].
    pub w_m: Vec<f64>,
    /// Relative velocity ẇ [m/s].
    pub w_dot_m_per_s: Vec<f64>,
    /// Body-centre-of-mass acceleration ẅ [m/s²] (the floor does not move).
    pub body_accel_m_s2: Vec<f64>,
    /// Heel-strike times \[s\].
    pub heel_strikes_s: Vec<f64>,
}

/// The walker on a rigid floor (the identification set-up of the paper): heel strikes at
/// `k/F_p`, `k = 0..steps`, each applying the rule to ẇ, `w` carried over, damped free
/// oscillation in between, in closed form; sampled at `sample_rate_hz` over `steps/F_p`. A sample
/// at a heel strike shows the state just after it.
pub fn rigid_floor(
    pedestrian: &Pedestrian,
    pace_frequency_hz: f64,
    steps: usize,
    rule: HeelStrikeRule,
    sample_rate_hz: f64,
) -> Result<RigidFloorWalk, PedestrianError> {
    positive("pace_frequency_hz", pace_frequency_hz)?;
    let strikes: Vec<f64> = (0..steps).map(|k| k as f64 / pace_frequency_hz).collect();
    rigid_floor_at(
        pedestrian,
        &strikes,
        steps as f64 / pace_frequency_hz,
        rule,
        sample_rate_hz,
    )
}

/// As [`rigid_floor`] with given heel-strike times \[s\] (increasing, first ≥ 0), until `end_s`.
pub fn rigid_floor_at(
    pedestrian: &Pedestrian,
    heel_strikes_s: &[f64],
    end_s: f64,
    rule: HeelStrikeRule,
    sample_rate_hz: f64,
) -> Result<RigidFloorWalk, PedestrianError> {
    pedestrian.validate()?;
    positive("sample_rate_hz", sample_rate_hz)?;
    positive("end_s", end_s)?;
    for (i, w) in heel_strikes_s.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(ParameterError::new(
                format!("heel_strikes_s[{}]", i + 1),
                w[1],
                format!("heel strikes must increase (previous {})", w[0]),
            )
            .into());
        }
    }
    let samples = (end_s * sample_rate_hz).floor() as usize + 1;
    let mut out = RigidFloorWalk {
        time_s: Vec::with_capacity(samples),
        w_m: Vec::with_capacity(samples),
        w_dot_m_per_s: Vec::with_capacity(samples),
        body_accel_m_s2: Vec::with_capacity(samples),
        heel_strikes_s: heel_strikes_s.to_vec(),
    };
    let (m, c, k) = (
        pedestrian.mass_kg,
        pedestrian.damping_n_s_per_m,
        pedestrian.stiffness_n_per_m,
    );
    let (mut t0, mut w0, mut v0) = (0.0, 0.0, 0.0);
    let mut next = 0;
    for s in 0..samples {
        let t = s as f64 / sample_rate_hz;
        while next < heel_strikes_s.len() && heel_strikes_s[next] <= t {
            let (w, v) = pedestrian.free_response(w0, v0, heel_strikes_s[next] - t0);
            t0 = heel_strikes_s[next];
            w0 = w;
            v0 = rule.apply(v, pedestrian.heel_strike_velocity_m_per_s);
            next += 1;
        }
        let (w, v) = pedestrian.free_response(w0, v0, t - t0);
        out.time_s.push(t);
        out.w_m.push(w);
        out.w_dot_m_per_s.push(v);
        out.body_accel_m_s2.push(-(c * v + k * w) / m);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form free response satisfies m ẅ + c ẇ + k w = 0 (checked by central
    /// differences of the closed form) in all three damping regimes.
    #[test]
    fn free_response_solves_the_equation_of_motion() {
        for c in [212.5, 2.0 * (14_000.0f64 * 56.0).sqrt(), 5000.0] {
            let p = Pedestrian::new(56.0, c, 14_000.0, 0.3);
            let (w0, v0) = (0.01, -0.2);
            let (w, v) = p.free_response(w0, v0, 0.0);
            assert!((w - w0).abs() < 1e-15 && (v - v0).abs() < 1e-15);
            let h = 1e-5;
            for tau in [0.05, 0.2, 0.7] {
                let (wm, _) = p.free_response(w0, v0, tau - h);
                let (w, v) = p.free_response(w0, v0, tau);
                let (wp, _) = p.free_response(w0, v0, tau + h);
                let acc = (wp - 2.0 * w + wm) / (h * h);
                let vel = (wp - wm) / (2.0 * h);
                assert!((vel - v).abs() < 1e-6, "c = {c}");
                assert!((56.0 * acc + c * v + 14_000.0 * w).abs() < 1e-3, "c = {c}");
            }
        }
    }

    #[test]
    fn table_one_presets() {
        let sb = Pedestrian::preset("sb").unwrap();
        assert_eq!(sb, Pedestrian::SB);
        // Mass ratios of Table 1 against a modal mass of about 1500 kg: 3.73 %, 6.47 %, 4.80 %.
        for (p, ratio) in [
            (Pedestrian::SA, 3.73),
            (Pedestrian::SB, 6.47),
            (Pedestrian::SC, 4.80),
        ] {
            assert!((p.mass_kg / 1500.0 * 100.0 - ratio).abs() < 0.01);
        }
        assert!(matches!(
            Pedestrian::preset("SD"),
            Err(PedestrianError::UnknownPreset(_))
        ));
    }

    #[test]
    fn bad_parameters_name_their_key() {
        let mut p = Pedestrian::SA;
        p.stiffness_n_per_m = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("stiffness_n_per_m") && e.contains("-1"), "{e}");
    }

    /// With the set rule every step restarts from the same ẇ; with w carried over the walk
    /// settles into a periodic orbit whose acceleration at each heel strike is
    /// −(c ẇ(t₀) + k w*)/m with w* the fixed point of one step.
    #[test]
    fn rigid_floor_walk_becomes_periodic() {
        let p = Pedestrian::SA;
        let fp = 1.9;
        let walk = rigid_floor(&p, fp, 40, HeelStrikeRule::Set, 1900.0).unwrap();
        // Fixed point: w* = w(T; w*, v₀) is linear in w*: w(T) = a w* + b.
        let (a_plus_b, _) = p.free_response(1.0, 0.3, 1.0 / fp);
        let (b, _) = p.free_response(0.0, 0.3, 1.0 / fp);
        let w_star = b / (1.0 - (a_plus_b - b));
        let i = 39 * 1000; // sample at the 40th heel strike (t = 39/1.9 s, 1000 samples a step)
        assert!((walk.w_m[i] - w_star).abs() < 1e-12);
        let expected = -(p.damping_n_s_per_m * 0.3 + p.stiffness_n_per_m * w_star) / p.mass_kg;
        assert!((walk.body_accel_m_s2[i] - expected).abs() < 1e-9);
    }
}
