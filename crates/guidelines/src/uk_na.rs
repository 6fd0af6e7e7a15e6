//! The UK National Annex to BS EN 1991-2:2003, NA.2.44, in its 2008 edition and the 2020
//! amendment (NA+A1:2020): vertical response of footbridges to walkers, joggers and crowds,
//! against a site-dependent limit.
//!
//! * **Groups** (NA.2.44.4): a pulsating force `F = F₀ k(f_v) √(1 + γ (N − 1)) sin(2π f_v t)`
//!   crossing the span at the group's speed, 1.7 m/s walking and 3.0 m/s jogging, with
//!   F₀ = 280 N walking and 910 N jogging (Table NA.8) and N from the bridge class (Table NA.7:
//!   A 2 walkers / 0 joggers, B 4 / 1, C 8 / 2, D 16 / 4). Its peak is found here by exact
//!   integration of the mode's modal equation under the moving force (first-order hold over
//!   1/400 of the mode's period).
//! * **Crowd** (NA.2.44.5): a uniformly distributed load
//!   `w = 1.8 (F₀/A) k(f_v) √(γ N / λ) sin(2π f_v t)` \[N/m²\] in the sign of the mode, with
//!   N = ρ A walkers, ρ from Table NA.7 (A 0, B 0.4, C 0.8, D 1.5 P/m²) "but with a maximum
//!   value of 1.0 persons/m²" (NA.2.44.5(1): class D's crowd is loaded at 1.0), and
//!   λ = c S_eff / S, the fraction of the span that is effective; S_eff is the effective span
//!   of Figure NA.7, ∫|φ| dx / c for the unit-peak shape, with c = 0.634 in the 2008 Annex and
//!   0.637 in its 2020 amendment ([`Edition`]; with 0.637 ≈ 2/π a half sine gives S_eff ≈ S).
//!   Its steady-state resonant peak is [`crate::resonant_peak_m_s2`].
//! * **Limit** (NA.2.44.6): `a_limit = 1.0 k₁ k₂ k₃ k₄` m/s², bounded to 0.5–2.0 m/s²; k₁ site
//!   usage, k₂ route redundancy, k₃ height of the structure (Tables NA.9–NA.11), k₄ exposure
//!   (1.0 unless the project says otherwise): the user gives each factor as the tables read
//!   for the site.
//!
//! The factors read from figures are digitised curves, interpolated linearly:
//! * k(f_v), Figure NA.8 (walkers, curve A; joggers, curve B): DynSys's digitisation (R. Hollamby,
//!   `dynsys/ped_dyn.py`, `UKNA_BSEN1991_2_Figure_NA_8`, 31 points each);
//! * γ for groups against δ and S_eff: by default PD 6688-2:2011 Figure 2, which replaces the
//!   group curves of the 2008 Figure NA.9 (DynSys's `apply_PD6688_2_correction`, on by default,
//!   citing PD 6688-2 cl. 3.20: "Figure NA.9 … is known to contain errors"), as digitised in
//!   DynSys (11 δ × 10 S_eff); the 2020 amendment's Figure NA.9, digitised independently by
//!   A. Darvell (`footbridge-vibration`, `src/data/gamma.json`), agrees with it within 0.006.
//!   The 2008 figure as printed ([`GammaFigure::Na2008Printed`], DynSys's table) only when asked;
//! * γ for the crowd against δ: Figure NA.9's crowd curve (dashed), A. Darvell's digitisation
//!   of the 2020 figure (six points, ±0.01), in both editions. DynSys reads the same curve as the
//!   straight line γ = 0.23 δ / 0.2: Darvell's lies 10–14 % above it at δ 0.03–0.06 (the safe
//!   side), and they meet at δ = 0.2; no third reading was found.
//!
//! Outside Figure NA.9's domain (δ > 0.2, or S_eff outside 10–300 m for groups) γ is not read
//! off: the check says so and asks for γ explicitly.

use crate::hivoss::deck_length;
use crate::{Check, Guideline, Mode, Quantity, Report, check_width, resonant_peak_m_s2};
use pbi_baselines::modal_bank::ModalBank;
use pbi_param::{Num, ParameterError, positive};
use serde::{Deserialize, Serialize};

mod figures;
use figures::{GAMMA_CROWD, GAMMA_NA9_2008, GAMMA_PD6688, GAMMA_SPANS_M, GAMMA_STEP};
pub use figures::{k_joggers, k_walkers};

/// F₀ for walkers \[N\] (Table NA.8).
pub const WALKER_F0_N: f64 = 280.0;
/// F₀ for joggers \[N\] (Table NA.8).
pub const JOGGER_F0_N: f64 = 910.0;
/// Walking speed of a group \[m/s\] (NA.2.44.4).
pub const WALKING_SPEED_M_S: f64 = 1.7;
/// Jogging speed of a group \[m/s\] (NA.2.44.4).
pub const JOGGING_SPEED_M_S: f64 = 3.0;

/// The editions of the Annex; a file may write either as a string or as the year.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(try_from = "EditionName")]
pub enum Edition {
    /// NA to BS EN 1991-2:2003 (BSI 2008).
    #[serde(rename = "2008")]
    Na2008,
    /// NA+A1:2020 to BS EN 1991-2:2003 (BSI, June 2020): the effective span's constant 0.637.
    #[default]
    #[serde(rename = "2020")]
    NaA1_2020,
}

/// An edition as a file writes it: `"2020"` or `2020`.
#[derive(Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
enum EditionName {
    Text(String),
    Year(i64),
}

impl TryFrom<EditionName> for Edition {
    type Error = String;

    fn try_from(name: EditionName) -> Result<Edition, String> {
        let text = match name {
            EditionName::Text(t) => t,
            EditionName::Year(y) => y.to_string(),
        };
        Edition::named(&text).ok_or_else(|| {
            format!("unknown edition `{text}`: the editions are 2008 and 2020 (NA+A1:2020)")
        })
    }
}

impl Edition {
    /// Every edition.
    pub const ALL: [Edition; 2] = [Edition::Na2008, Edition::NaA1_2020];

    /// Its name as a setting writes it.
    pub fn name(self) -> &'static str {
        match self {
            Edition::Na2008 => "2008",
            Edition::NaA1_2020 => "2020",
        }
    }

    /// The edition of a name.
    pub fn named(name: &str) -> Option<Edition> {
        Edition::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The document.
    pub fn title(self) -> &'static str {
        match self {
            Edition::Na2008 => "NA to BS EN 1991-2:2003 (BSI 2008), NA.2.44",
            Edition::NaA1_2020 => "NA+A1:2020 to BS EN 1991-2:2003, NA.2.44",
        }
    }

    /// The constant c of the effective span S_eff = ∫|φ| / (c max|φ|) (NA.2.44.4, Figure
    /// NA.7) and of λ = c S_eff / S.
    pub fn effective_span_constant(self) -> f64 {
        match self {
            Edition::Na2008 => 0.634,
            Edition::NaA1_2020 => 0.637,
        }
    }
}

/// Which curves give the groups' γ.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
pub enum GammaFigure {
    /// PD 6688-2:2011 Figure 2 (the correction of the 2008 figure; the 2020 figure's curves).
    #[default]
    #[serde(rename = "pd6688-2")]
    Pd6688,
    /// Figure NA.9 as printed in 2008, with the errors PD 6688-2 corrects.
    #[serde(rename = "na9-2008")]
    Na2008Printed,
}

impl GammaFigure {
    /// Every choice.
    pub const ALL: [GammaFigure; 2] = [GammaFigure::Pd6688, GammaFigure::Na2008Printed];

    /// Its name as a setting writes it.
    pub fn name(self) -> &'static str {
        match self {
            GammaFigure::Pd6688 => "pd6688-2",
            GammaFigure::Na2008Printed => "na9-2008",
        }
    }

    /// The choice of a name.
    pub fn named(name: &str) -> Option<GammaFigure> {
        GammaFigure::ALL.into_iter().find(|g| g.name() == name)
    }

    /// The figure, as the report names it.
    pub fn figure(self) -> &'static str {
        match self {
            GammaFigure::Pd6688 => "PD 6688-2:2011 Figure 2",
            GammaFigure::Na2008Printed => "Figure NA.9 as printed in 2008",
        }
    }

    fn table(self) -> &'static [[f64; 10]; 11] {
        match self {
            GammaFigure::Pd6688 => &GAMMA_PD6688,
            GammaFigure::Na2008Printed => &GAMMA_NA9_2008,
        }
    }
}

/// γ for groups at logarithmic decrement `delta` and effective span `s_eff_m` from `curves`,
/// bilinear between the digitised points; `None` outside the figure (δ > 0.2, S_eff outside
/// 10–300 m).
pub fn group_gamma(curves: GammaFigure, delta: f64, s_eff_m: f64) -> Option<f64> {
    let spans = &GAMMA_SPANS_M;
    if !((0.0..=0.2 + 1e-12).contains(&delta) && (spans[0]..=spans[9]).contains(&s_eff_m)) {
        return None;
    }
    let table = curves.table();
    let r = ((delta / GAMMA_STEP).floor() as usize).min(9);
    let t = (delta - r as f64 * GAMMA_STEP) / GAMMA_STEP;
    let c = (spans.partition_point(|&s| s <= s_eff_m).max(1) - 1).min(8);
    let u = (s_eff_m - spans[c]) / (spans[c + 1] - spans[c]);
    let at = |row: usize| table[row][c] + u * (table[row][c + 1] - table[row][c]);
    Some(at(r) + t * (at(r + 1) - at(r)))
}

/// γ for a crowd at logarithmic decrement `delta` (Figure NA.9's crowd curve), linear between
/// the digitised points; `None` outside the figure (δ > 0.2).
pub fn crowd_gamma(delta: f64) -> Option<f64> {
    if !(0.0..=0.2 + 1e-12).contains(&delta) {
        return None;
    }
    let t = &GAMMA_CROWD;
    let i = (t.partition_point(|p| p.0 <= delta).max(1) - 1).min(t.len() - 2);
    let ((x0, y0), (x1, y1)) = (t[i], t[i + 1]);
    Some(y0 + (delta - x0) / (x1 - x0) * (y1 - y0))
}

/// The crowd density NA.2.44.5(1) loads \[P/m²\]: Table NA.7's, "but with a maximum value of
/// 1.0 persons/m²".
pub const MAX_CROWD_DENSITY_P_M2: f64 = 1.0;

/// The bridge classes of Table NA.7.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub enum BridgeClass {
    /// Rural locations, seldom used.
    A,
    /// Suburban locations, occasional variations in use.
    B,
    /// Urban routes with significant variation in daily usage.
    C,
    /// Primary access to major public assembly facilities.
    D,
}

impl BridgeClass {
    /// Every class.
    pub const ALL: [BridgeClass; 4] = [
        BridgeClass::A,
        BridgeClass::B,
        BridgeClass::C,
        BridgeClass::D,
    ];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            BridgeClass::A => "A",
            BridgeClass::B => "B",
            BridgeClass::C => "C",
            BridgeClass::D => "D",
        }
    }

    /// The class of a name.
    pub fn named(name: &str) -> Option<BridgeClass> {
        BridgeClass::ALL.into_iter().find(|c| c.name() == name)
    }

    /// (walkers in a group, joggers in a group, crowd density \[P/m²\]) of Table NA.7.
    pub fn groups(self) -> (u32, u32, f64) {
        match self {
            BridgeClass::A => (2, 0, 0.0),
            BridgeClass::B => (4, 1, 0.4),
            BridgeClass::C => (8, 2, 0.8),
            BridgeClass::D => (16, 4, 1.5),
        }
    }
}

/// The factors of the acceleration limit (NA.2.44.6, Tables NA.9–NA.11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitFactors {
    /// k₁, site usage (Table NA.9: 0.6 for primary hospital routes … 1.6 rural).
    pub k1: f64,
    /// k₂, route redundancy (Table NA.10: 0.7 sole means of access, 1.0 primary route, 1.6
    /// alternative route).
    pub k2: f64,
    /// k₃, height of the structure (Table NA.11: 1.0 below 4 m, 0.8 for 4–8 m, 0.7 above).
    pub k3: f64,
    /// k₄, exposure factor (1.0 unless the project sets it).
    pub k4: f64,
}

impl Default for LimitFactors {
    fn default() -> LimitFactors {
        LimitFactors {
            k1: 1.0,
            k2: 1.0,
            k3: 1.0,
            k4: 1.0,
        }
    }
}

impl LimitFactors {
    /// The unbounded product 1.0 k₁ k₂ k₃ k₄ and the limit bounded to 0.5–2.0 \[m/s²\].
    pub fn limit_m_s2(&self) -> Result<(f64, f64), ParameterError> {
        for (key, k) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("k4", self.k4),
        ] {
            positive(key, k)?;
        }
        let raw = self.k1 * self.k2 * self.k3 * self.k4;
        Ok((raw, raw.clamp(0.5, 2.0)))
    }
}

/// A UK NA request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Request {
    /// Deck width b carrying pedestrians \[m\].
    pub width_m: f64,
    /// The bridge class.
    pub class: BridgeClass,
    /// The limit's factors.
    pub factors: LimitFactors,
    /// γ of the groups given by the user (where Figure NA.9 cannot be read), else `None`.
    pub gamma: Option<f64>,
    /// γ of the crowd given by the user (where the crowd curve cannot be read), else `None`.
    pub crowd_gamma: Option<f64>,
    /// The edition of the Annex.
    pub edition: Edition,
    /// Which curves give the groups' γ.
    pub gamma_figure: GammaFigure,
}

/// Peak acceleration \[m/s²\] where the unit-peak mode moves most, under
/// `amplitude_n · sin(2π f t)` (f the mode's frequency) crossing the deck at `speed_m_s`:
/// the modal equation `q̈ + 2ζω q̇ + ω² q = F(t) φ(v t) / m*`, integrated exactly for a
/// force linear over each step of 1/400 of the period, to the moment the force leaves.
pub fn moving_resonant_peak_m_s2(mode: &Mode, amplitude_n: f64, speed_m_s: f64) -> f64 {
    let omega = mode.omega();
    let h = 1.0 / (400.0 * mode.frequency_hz);
    let bank = ModalBank::new(&[omega], &[mode.damping_ratio], h);
    let x0 = mode.shape.x_m[0];
    let duration = mode.shape.length_m() / speed_m_s;
    let steps = (duration / h).ceil() as usize;
    let load = |t: f64| {
        amplitude_n * (omega * t).sin() * mode.shape.at(x0 + speed_m_s * t) / mode.modal_mass_kg
    };
    let (mut q, mut v) = ([0.0], [0.0]);
    let mut p0 = [load(0.0)];
    let mut peak = 0.0f64;
    for i in 1..=steps {
        let t = (i as f64 * h).min(duration);
        let p1 = [load(t)];
        bank.step(&mut q, &mut v, &p0, &p1, t - (i - 1) as f64 * h);
        peak = peak.max(bank.accel(0, q[0], v[0], p1[0]).abs());
        p0 = p1;
    }
    peak
}

/// NA.2.44.4–6 for one bridge class: per mode, the walkers' group, the joggers' group and the
/// crowd, against the site's limit.
pub fn check(modes: &[Mode], request: &Request) -> Result<Report, ParameterError> {
    check_width(request.width_m)?;
    for (key, given) in [
        ("gamma", request.gamma),
        ("crowd_gamma", request.crowd_gamma),
    ] {
        if let Some(g) = given
            && !(g > 0.0 && g <= 1.0)
        {
            return Err(ParameterError::new(
                key,
                Num(g),
                "must lie in (0, 1] (Figure NA.9's reduction factor)",
            ));
        }
    }
    let (raw, limit) = request.factors.limit_m_s2()?;
    let length = deck_length(modes)?;
    let area = length * request.width_m;
    let (walkers, joggers, class_density) = request.class.groups();
    let density = class_density.min(MAX_CROWD_DENSITY_P_M2);
    let c = request.edition.effective_span_constant();
    let site = Site {
        length,
        area,
        limit,
        density,
        class_density,
        c,
        walkers,
        joggers,
    };
    let mut checks = Vec::new();
    for mode in modes {
        checks.extend(mode_checks(mode, request, &site)?);
    }
    let f = request.factors;
    Ok(Report {
        guideline: Guideline::UkNa,
        title: request.edition.title().into(),
        inputs: vec![
            Quantity::new("L", length, "m", "deck length along the walking line"),
            Quantity::new("b", request.width_m, "m", "deck width carrying pedestrians"),
            Quantity::new("A", area, "m²", "deck area, L·b"),
            Quantity::new(
                "k₁k₂k₃k₄",
                raw,
                "-",
                format!("k₁ {} · k₂ {} · k₃ {} · k₄ {}", f.k1, f.k2, f.k3, f.k4),
            ),
            Quantity::new(
                "a_limit",
                limit,
                "m/s²",
                "1.0·k₁k₂k₃k₄ bounded to 0.5–2.0, NA.2.44.6",
            ),
        ],
        settings: vec![
            format!(
                "bridge class {} ({walkers} walkers, {joggers} joggers, crowd {class_density} \
                 P/m²{})",
                request.class.name(),
                if density < class_density {
                    format!(", loaded at {density}")
                } else {
                    String::new()
                }
            ),
            format!(
                "edition {} (S_eff constant {c}); groups' γ {}",
                request.edition.name(),
                match request.gamma {
                    Some(g) => format!("{g}, as given"),
                    None => format!("from {}", request.gamma_figure.figure()),
                }
            ),
        ],
        checks,
        notes: vec![
            "groups: the pulsating force crossing at its speed, each mode alone, exact modal \
             integration; crowd: steady-state resonance under w in the sign of the mode"
                .into(),
            "k(f_v) (Figure NA.8) and the groups' γ are linear interpolations of DynSys's \
             digitisations of the figures; the crowd's γ of A. Darvell's digitisation of Figure \
             NA.9's crowd curve (crates/guidelines/src/uk_na/figures.rs cites each)"
                .into(),
        ],
    })
}

/// What a check reads of the site: the deck, its limit, the class's people and the edition's
/// effective-span constant.
struct Site {
    /// Deck length along the walking line \[m\].
    length: f64,
    /// Deck area \[m²\].
    area: f64,
    /// The acceleration limit \[m/s²\].
    limit: f64,
    /// The crowd's density as loaded (capped) and as Table NA.7 gives it \[P/m²\].
    density: f64,
    class_density: f64,
    /// The effective span constant (0.634 or 0.637).
    c: f64,
    /// People in the walkers' and the joggers' groups.
    walkers: u32,
    joggers: u32,
}

/// One mode's checks: the walkers' group, the joggers' group and the crowd.
fn mode_checks(mode: &Mode, request: &Request, site: &Site) -> Result<Vec<Check>, ParameterError> {
    let &Site {
        length,
        area,
        limit,
        density,
        class_density,
        c,
        walkers,
        joggers,
    } = site;
    let mut checks = Vec::new();
    let f = mode.frequency_hz;
    let (kw, kj) = (k_walkers(f), k_joggers(f));
    if kw == 0.0 && kj == 0.0 {
        checks.push(Check::not_required(
            mode,
            format!("class {}", request.class.name()),
            "k(f_v) = 0 for walkers and joggers (Figure NA.8 ends at 9 Hz)",
        ));
        return Ok(checks);
    }
    let s_eff = mode.shape.abs_integral_m() / c;
    let delta = mode.log_decrement();
    let read = |given: Option<f64>, key: &str, curve: Option<f64>, domain: &str| match given {
        Some(g) => Ok(g),
        None => curve.ok_or_else(|| {
            ParameterError::new(
                key.to_string(),
                format!(
                    "read at δ = {delta:.4}, S_eff = {s_eff:.2} m (mode {})",
                    mode.number
                ),
                format!("{domain}: give `{key}` for this bridge explicitly"),
            )
        }),
    };
    let gamma = read(
        request.gamma,
        "gamma",
        group_gamma(request.gamma_figure, delta, s_eff),
        "Figure NA.9's group curves cover δ ≤ 0.2 and 10 m ≤ S_eff ≤ 300 m",
    )?;
    let common = |k: f64, kname: &str| {
        vec![
            Quantity::new(
                "S_eff",
                s_eff,
                "m",
                format!("effective span, ∫|φ|/{c} (Figure NA.7)"),
            ),
            Quantity::new("δ", delta, "-", "logarithmic decrement, 2πζ/√(1−ζ²)"),
            Quantity::new("k", k, "-", format!("k(f_v) for {kname}, Figure NA.8")),
            Quantity::new(
                "m*",
                mode.modal_mass_kg,
                "kg",
                "modal mass (unit-peak shape)",
            ),
        ]
    };
    let gamma_q = |value: f64, given: bool, figure: String| {
        Quantity::new(
            "γ",
            value,
            "-",
            if given {
                "reduction factor, as given".to_string()
            } else {
                format!("reduction factor, {figure}")
            },
        )
    };
    for ((name, one), n, f0, k, speed) in [
        (
            ("walkers", "walker"),
            walkers,
            WALKER_F0_N,
            kw,
            WALKING_SPEED_M_S,
        ),
        (
            ("joggers", "jogger"),
            joggers,
            JOGGER_F0_N,
            kj,
            JOGGING_SPEED_M_S,
        ),
    ] {
        let people = if n == 1 { one } else { name };
        let case = format!("class {}, {n} {people}", request.class.name());
        if n == 0 {
            checks.push(Check::not_required(
                mode,
                case,
                format!(
                    "class {} has no {name}' group (Table NA.7)",
                    request.class.name()
                ),
            ));
            continue;
        }
        let force = f0 * k * (1.0 + gamma * f64::from(n - 1)).sqrt();
        let peak = moving_resonant_peak_m_s2(mode, force, speed);
        let mut q = common(k, name);
        q.extend([
            gamma_q(
                gamma,
                request.gamma.is_some(),
                format!("groups, {}", request.gamma_figure.figure()),
            ),
            Quantity::new(
                "N",
                f64::from(n),
                "-",
                "pedestrians in the group, Table NA.7",
            ),
            Quantity::new("F₀", f0, "N", "Table NA.8"),
            Quantity::new("F", force, "N", "F₀·k·√(1+γ(N−1)), NA.2.44.4"),
            Quantity::new("v", speed, "m/s", "the group's speed across the span"),
        ]);
        checks.push(Check::computed(mode, case, q, peak, limit));
    }
    let case = format!("class {}, crowd", request.class.name());
    if density == 0.0 {
        checks.push(Check::not_required(
            mode,
            case,
            "class A has no crowd (Table NA.7: ρ = 0)",
        ));
        return Ok(checks);
    }
    let crowd = read(
        request.crowd_gamma,
        "crowd_gamma",
        crowd_gamma(delta),
        "Figure NA.9's crowd curve covers δ ≤ 0.2",
    )?;
    let n = density * area;
    let lambda = c * s_eff / length;
    let w = 1.8 * WALKER_F0_N / area * kw * (crowd * n / lambda).sqrt();
    let peak = resonant_peak_m_s2(mode, w, request.width_m);
    let mut q = common(kw, "walkers");
    q.extend([
        gamma_q(
            crowd,
            request.crowd_gamma.is_some(),
            "crowd, Figure NA.9's crowd curve".into(),
        ),
        Quantity::new(
            "ρ",
            density,
            "P/m²",
            if density < class_density {
                format!(
                    "crowd density, Table NA.7's {class_density} capped at \
                     {MAX_CROWD_DENSITY_P_M2} (NA.2.44.5(1))"
                )
            } else {
                "crowd density, Table NA.7".to_string()
            },
        ),
        Quantity::new("N", n, "-", "walkers on the deck, ρ·A"),
        Quantity::new(
            "λ",
            lambda,
            "-",
            format!("effective fraction of the span, {c}·S_eff/S"),
        ),
        Quantity::new("w", w, "N/m²", "1.8·(F₀/A)·k·√(γN/λ), NA.2.44.5"),
    ]);
    checks.push(Check::computed(mode, case, q, peak, limit));
    Ok(checks)
}
