//! The beam as the user describes it (the TOML bridge file), and its validation.
//!
//! x = 0 is the left end of the deck (the start of the left overhang, if any); the deck runs to
//! `overhang_left_m + Σ spans_m + overhang_right_m`. Supports stand at the ends of the spans,
//! left to right.

use crate::error::BeamError;
use pbi_param::{Num, ParameterError, non_negative, positive};
use serde::{Deserialize, Serialize};

/// How one support restrains the beam.
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Support {
    // The three rigid supports are empty struct variants, not unit ones: serde applies
    // `deny_unknown_fields` to struct variants only, and a key given to a pin (a stiffness)
    // must be refused, not ignored.
    /// Vertical displacement fixed, rotation free.
    Pin {},
    /// Vertical displacement fixed, rotation free (same as `pin` in a plane beam without axial
    /// DOFs).
    Roller {},
    /// Vertical displacement and rotation fixed.
    Fixed {},
    /// An elastic vertical support.
    VerticalSpring {
        /// Vertical stiffness [N/m].
        stiffness_n_per_m: f64,
    },
    /// An elastic rotational support (vertical displacement free).
    RotationalSpring {
        /// Rotational stiffness [N·m/rad].
        stiffness_n_m_per_rad: f64,
    },
    /// Elastic both vertically and rotationally.
    Spring {
        /// Vertical stiffness [N/m].
        vertical_stiffness_n_per_m: f64,
        /// Rotational stiffness [N·m/rad].
        rotational_stiffness_n_m_per_rad: f64,
    },
}

impl Support {
    /// Vertical displacement rigidly fixed.
    pub fn fixes_displacement(&self) -> bool {
        matches!(
            self,
            Support::Pin {} | Support::Roller {} | Support::Fixed {}
        )
    }
    /// Rotation rigidly fixed.
    pub fn fixes_rotation(&self) -> bool {
        matches!(self, Support::Fixed {})
    }
    /// Vertical spring stiffness [N/m] (0 when none).
    pub fn vertical_stiffness(&self) -> f64 {
        match *self {
            Support::VerticalSpring { stiffness_n_per_m } => stiffness_n_per_m,
            Support::Spring {
                vertical_stiffness_n_per_m,
                ..
            } => vertical_stiffness_n_per_m,
            _ => 0.0,
        }
    }
    /// Rotational spring stiffness [N·m/rad] (0 when none).
    pub fn rotational_stiffness(&self) -> f64 {
        match *self {
            Support::RotationalSpring {
                stiffness_n_m_per_rad,
            } => stiffness_n_m_per_rad,
            Support::Spring {
                rotational_stiffness_n_m_per_rad,
                ..
            } => rotational_stiffness_n_m_per_rad,
            _ => 0.0,
        }
    }
    fn name(&self) -> &'static str {
        match self {
            Support::Pin {} => "pin",
            Support::Roller {} => "roller",
            Support::Fixed {} => "fixed",
            Support::VerticalSpring { .. } => "vertical_spring",
            Support::RotationalSpring { .. } => "rotational_spring",
            Support::Spring { .. } => "spring",
        }
    }
}

/// Mass matrix formulation.
#[derive(
    schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum MassMatrix {
    /// Consistent (Hermite) mass matrix, with rotary terms (default).
    #[default]
    Consistent,
    /// Half of each element's mass on each of its vertical DOFs.
    Lumped,
}

/// Properties over a stretch of the deck, overriding the uniform ones.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Start of the stretch \[m\].
    pub from_m: f64,
    /// End of the stretch \[m\].
    pub to_m: f64,
    /// Flexural rigidity EI [N·m²] over the stretch (default: the uniform value).
    pub flexural_rigidity_n_m2: Option<f64>,
    /// Mass per length [kg/m] over the stretch (default: the uniform value).
    pub mass_per_length_kg_per_m: Option<f64>,
}

/// A concentrated mass on the deck.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    /// Position \[m\].
    pub position_m: f64,
    /// Mass \[kg\].
    pub mass_kg: f64,
}

/// How the deck is divided into elements.
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Mesh {
    /// Every stretch between key points (supports, ends, segment limits, point masses) gets
    /// `max(1, round(length / spacing))` equal elements. The pedestrian's step length is the
    /// paper's choice.
    NodeSpacingM(f64),
    /// Every span (and overhang) gets this many equal elements.
    ElementsPerSpan(usize),
}

/// A continuous Euler-Bernoulli beam: spans, overhangs, supports, properties and mesh.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// Span lengths between supports, left to right \[m\].
    pub spans_m: Vec<f64>,
    /// Left overhang, before the first support \[m\] (default 0).
    #[serde(default)]
    pub overhang_left_m: f64,
    /// Right overhang, after the last support \[m\] (default 0).
    #[serde(default)]
    pub overhang_right_m: f64,
    /// One support per span end, left to right (`spans_m.len() + 1` of them).
    pub supports: Vec<Support>,
    /// Uniform flexural rigidity EI [N·m²].
    pub flexural_rigidity_n_m2: f64,
    /// Uniform mass per length [kg/m].
    pub mass_per_length_kg_per_m: f64,
    /// Stretches with other properties.
    #[serde(default)]
    pub segments: Vec<Segment>,
    /// Concentrated masses.
    #[serde(default)]
    pub point_masses: Vec<PointMass>,
    /// The mesh.
    pub mesh: Mesh,
    /// Mass matrix formulation (default consistent).
    #[serde(default)]
    pub mass_matrix: MassMatrix,
}

/// A validated beam, meshed: what the finite-element assembly consumes.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    /// The description it was built from.
    pub spec: BeamSpec,
    /// Node positions, increasing from 0 to the deck length \[m\].
    pub node_positions_m: Vec<f64>,
    /// Flexural rigidity of each element [N·m²].
    pub element_flexural_rigidity_n_m2: Vec<f64>,
    /// Mass per length of each element [kg/m].
    pub element_mass_per_length_kg_per_m: Vec<f64>,
    /// `(node index, support)` for every support.
    pub supports: Vec<(usize, Support)>,
    /// `(node index, mass [kg])` for every point mass.
    pub point_masses: Vec<(usize, f64)>,
}

impl BeamSpec {
    /// A simply supported single span (pin–roller) with uniform properties.
    pub fn simply_supported(
        span_m: f64,
        flexural_rigidity_n_m2: f64,
        mass_per_length_kg_per_m: f64,
        mesh: Mesh,
    ) -> Self {
        BeamSpec {
            spans_m: vec![span_m],
            overhang_left_m: 0.0,
            overhang_right_m: 0.0,
            supports: vec![Support::Pin {}, Support::Roller {}],
            flexural_rigidity_n_m2,
            mass_per_length_kg_per_m,
            segments: vec![],
            point_masses: vec![],
            mesh,
            mass_matrix: MassMatrix::Consistent,
        }
    }

    /// Deck length \[m\].
    pub fn deck_length_m(&self) -> f64 {
        self.overhang_left_m + self.spans_m.iter().sum::<f64>() + self.overhang_right_m
    }

    /// Support positions \[m\], left to right.
    pub fn support_positions_m(&self) -> Vec<f64> {
        let mut x = self.overhang_left_m;
        let mut out = vec![x];
        for s in &self.spans_m {
            x += s;
            out.push(x);
        }
        out
    }

    /// Checks every value and meshes the beam.
    pub fn build(&self) -> Result<Beam, BeamError> {
        if self.spans_m.is_empty() {
            return Err(
                ParameterError::new("spans_m", "[]", "give at least one span length").into(),
            );
        }
        for (i, &s) in self.spans_m.iter().enumerate() {
            positive(format!("spans_m[{i}]"), s)?;
        }
        non_negative("overhang_left_m", self.overhang_left_m)?;
        non_negative("overhang_right_m", self.overhang_right_m)?;
        positive("flexural_rigidity_n_m2", self.flexural_rigidity_n_m2)?;
        positive("mass_per_length_kg_per_m", self.mass_per_length_kg_per_m)?;
        if self.supports.len() != self.spans_m.len() + 1 {
            return Err(ParameterError::new(
                "supports",
                format!("{} supports", self.supports.len()),
                format!(
                    "give one support per span end: {} for {} span(s)",
                    self.spans_m.len() + 1,
                    self.spans_m.len()
                ),
            )
            .into());
        }
        for (i, s) in self.supports.iter().enumerate() {
            let key = format!("supports[{i}]");
            match *s {
                Support::VerticalSpring { stiffness_n_per_m } => {
                    positive(format!("{key}.stiffness_n_per_m"), stiffness_n_per_m)?;
                }
                Support::RotationalSpring {
                    stiffness_n_m_per_rad,
                } => {
                    positive(
                        format!("{key}.stiffness_n_m_per_rad"),
                        stiffness_n_m_per_rad,
                    )?;
                }
                Support::Spring {
                    vertical_stiffness_n_per_m,
                    rotational_stiffness_n_m_per_rad,
                } => {
                    non_negative(
                        format!("{key}.vertical_stiffness_n_per_m"),
                        vertical_stiffness_n_per_m,
                    )?;
                    non_negative(
                        format!("{key}.rotational_stiffness_n_m_per_rad"),
                        rotational_stiffness_n_m_per_rad,
                    )?;
                }
                _ => {}
            }
        }
        let length = self.deck_length_m();
        for (i, seg) in self.segments.iter().enumerate() {
            let key = format!("segments[{i}]");
            non_negative(format!("{key}.from_m"), seg.from_m)?;
            if !(seg.to_m.is_finite()
                && seg.to_m > seg.from_m
                && seg.to_m <= length * (1.0 + 1e-12))
            {
                return Err(ParameterError::new(
                    format!("{key}.to_m"),
                    seg.to_m,
                    format!("must lie in ({}, {length}] m", seg.from_m),
                )
                .into());
            }
            if let Some(ei) = seg.flexural_rigidity_n_m2 {
                positive(format!("{key}.flexural_rigidity_n_m2"), ei)?;
            }
            if let Some(m) = seg.mass_per_length_kg_per_m {
                positive(format!("{key}.mass_per_length_kg_per_m"), m)?;
            }
        }
        for (i, pm) in self.point_masses.iter().enumerate() {
            let key = format!("point_masses[{i}]");
            if !(pm.position_m.is_finite() && (0.0..=length).contains(&pm.position_m)) {
                return Err(ParameterError::new(
                    format!("{key}.position_m"),
                    pm.position_m,
                    format!("must lie on the deck, [0, {length}] m"),
                )
                .into());
            }
            positive(format!("{key}.mass_kg"), pm.mass_kg)?;
        }
        self.check_restraint()?;
        if !length.is_finite() {
            return Err(ParameterError::new(
                "spans_m",
                format!("a deck of {} m", Num(length)),
                "the spans must add up to a finite length",
            )
            .into());
        }
        // The mesh's size, before meshing: two DOFs a node, a node more than the elements.
        let cuts = (self.spans_m.len() + 2 * self.segments.len() + self.point_masses.len()) as f64;
        let (key, value, elements) = match self.mesh {
            Mesh::NodeSpacingM(dx) => (
                "mesh.node_spacing_m",
                Num(dx),
                length / positive("mesh.node_spacing_m", dx)? + cuts,
            ),
            Mesh::ElementsPerSpan(n) => (
                "mesh.elements_per_span",
                Num(n as f64),
                n as f64 * self.spans_m.len() as f64 + cuts,
            ),
        };
        pbi_param::limits::DOFS.check(
            key,
            value,
            2.0 * (elements + 1.0),
            &format!(
                "coarsen the mesh (the deck is {} m long; a footbridge's modes to 30 Hz need \
                 a few dozen elements a span)",
                Num(length)
            ),
        )?;

        // Key points: ends, supports, segment limits, point masses.
        let supports_x = self.support_positions_m();
        let mut stretches: Vec<(f64, f64)> = Vec::new();
        let mut pieces = vec![0.0];
        pieces.extend(supports_x.iter().copied());
        pieces.push(length);
        pieces.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * length);
        let mut extra: Vec<f64> = self
            .segments
            .iter()
            .flat_map(|s| [s.from_m, s.to_m])
            .chain(self.point_masses.iter().map(|p| p.position_m))
            .collect();
        extra.sort_by(f64::total_cmp);
        for w in pieces.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mut cuts = vec![a];
            cuts.extend(extra.iter().copied().filter(|&x| x > a && x < b));
            cuts.push(b);
            cuts.dedup_by(|p, q| (*p - *q).abs() <= 1e-9 * length);
            let span_len = b - a;
            match self.mesh {
                Mesh::NodeSpacingM(dx) => {
                    positive("mesh.node_spacing_m", dx)?;
                    let shortest_span = self.spans_m.iter().copied().fold(f64::INFINITY, f64::min);
                    if dx > shortest_span {
                        return Err(ParameterError::new(
                            "mesh.node_spacing_m",
                            dx,
                            format!("must not exceed the shortest span, {shortest_span} m"),
                        )
                        .into());
                    }
                    for c in cuts.windows(2) {
                        let n = ((c[1] - c[0]) / dx).round().max(1.0) as usize;
                        push_equal(&mut stretches, c[0], c[1], n);
                    }
                }
                Mesh::ElementsPerSpan(n) => {
                    if n == 0 {
                        return Err(ParameterError::new(
                            "mesh.elements_per_span",
                            0,
                            "must be at least 1",
                        )
                        .into());
                    }
                    for c in cuts.windows(2) {
                        let share = ((c[1] - c[0]) / span_len * n as f64).round().max(1.0);
                        push_equal(&mut stretches, c[0], c[1], share as usize);
                    }
                }
            }
        }
        let mut nodes: Vec<f64> = vec![0.0];
        nodes.extend(stretches.iter().map(|s| s.1));
        let node_at = |x: f64| -> usize {
            nodes
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
                .map(|(i, _)| i)
                .expect("at least two nodes")
        };
        let mut ei = Vec::with_capacity(stretches.len());
        let mut mass = Vec::with_capacity(stretches.len());
        for &(a, b) in &stretches {
            let mid = 0.5 * (a + b);
            let mut e = self.flexural_rigidity_n_m2;
            let mut m = self.mass_per_length_kg_per_m;
            for seg in &self.segments {
                if mid > seg.from_m && mid < seg.to_m {
                    e = seg.flexural_rigidity_n_m2.unwrap_or(e);
                    m = seg.mass_per_length_kg_per_m.unwrap_or(m);
                }
            }
            ei.push(e);
            mass.push(m);
        }
        let supports = supports_x
            .iter()
            .zip(&self.supports)
            .map(|(&x, &s)| (node_at(x), s))
            .collect();
        let point_masses = self
            .point_masses
            .iter()
            .map(|p| (node_at(p.position_m), p.mass_kg))
            .collect();
        Ok(Beam {
            spec: self.clone(),
            node_positions_m: nodes,
            element_flexural_rigidity_n_m2: ei,
            element_mass_per_length_kg_per_m: mass,
            supports,
            point_masses,
        })
    }

    /// The rigid motions of a free beam are v(x) = a + b·x; each vertical restraint at x_s
    /// removes the combination [1, x_s], each rotational restraint [0, 1]. The beam is stable
    /// when these rows have rank 2.
    fn check_restraint(&self) -> Result<(), BeamError> {
        let mut rows: Vec<[f64; 2]> = Vec::new();
        for (s, x) in self.supports.iter().zip(self.support_positions_m()) {
            if s.fixes_displacement() || s.vertical_stiffness() > 0.0 {
                rows.push([1.0, x]);
            }
            if s.fixes_rotation() || s.rotational_stiffness() > 0.0 {
                rows.push([0.0, 1.0]);
            }
        }
        let scale = self.deck_length_m();
        let rank2 = rows.iter().enumerate().any(|(i, a)| {
            rows[i + 1..]
                .iter()
                .any(|b| (a[0] * b[1] - a[1] * b[0]).abs() > 1e-9 * scale)
        });
        if rank2 {
            Ok(())
        } else {
            let names: Vec<&str> = self.supports.iter().map(Support::name).collect();
            Err(BeamError::Mechanism {
                supports: names.join(", "),
            })
        }
    }
}

fn push_equal(out: &mut Vec<(f64, f64)>, a: f64, b: f64, n: usize) {
    for k in 0..n {
        let x0 = a + (b - a) * k as f64 / n as f64;
        let x1 = if k + 1 == n {
            b
        } else {
            a + (b - a) * (k + 1) as f64 / n as f64
        };
        out.push((x0, x1));
    }
}
