//! The beam model against textbook closed forms, with the derivation next to each assertion.

use fe_beam::{
    BeamSpec, CondensedBeam, FullModel, MassMatrix, Mesh, Modes, Normalisation, Support,
};
use std::f64::consts::PI;

const EI: f64 = 2.5e7; // [N·m²]
const M: f64 = 180.0; // [kg/m]
const L: f64 = 12.0; // [m]

fn ss(elements: usize, mass_matrix: MassMatrix) -> CondensedBeam {
    let mut spec = BeamSpec::simply_supported(L, EI, M, Mesh::ElementsPerSpan(elements));
    spec.mass_matrix = mass_matrix;
    CondensedBeam::new(&spec.build().unwrap()).unwrap()
}

/// Simply supported: w(x,t) = sin(jπx/L)·e^{iωt} in EI w'''' = m ω² w gives
/// ω_j = (jπ/L)² √(EI/m), i.e. f_j = j²π/(2L²)·√(EI/m).
fn ss_exact_hz(j: usize) -> f64 {
    (j * j) as f64 * PI / (2.0 * L * L) * (EI / M).sqrt()
}

#[test]
fn simply_supported_frequencies_match_closed_form() {
    let modes = Modes::of(&ss(40, MassMatrix::Consistent)).unwrap();
    let f = modes.frequencies_hz();
    let h = L / 40.0;
    for j in 1..=4 {
        let rel = (f[j - 1] - ss_exact_hz(j)) / ss_exact_hz(j);
        // Leading error of the Hermite cubic with consistent mass: ω²ₕ/ω² − 1 = (kh)⁴/720 with
        // k = jπ/L, so f_h/f − 1 ≈ (kh)⁴/1440; the model is an upper bound (Rayleigh-Ritz).
        let predicted = (j as f64 * PI * h / L).powi(4) / 1440.0;
        assert!(
            (rel / predicted - 1.0).abs() < 0.05,
            "mode {j}: {rel:e} vs {predicted:e}"
        );
    }
}

/// Hermite cubics converge in ω² as O(h⁴) with the consistent mass (a Ritz method of degree 3 on
/// a 4th-order operator: error h^{2(p+1−m)} = h⁴). With the lumped mass the rate is also 4 here
/// (measured): on a uniform mesh of a simply supported span the sampled sines are exact discrete
/// eigenvectors of both the (nodally exact) condensed stiffness and the diagonal mass, and the
/// discrete dispersion relation is even in kh with no (kh)² term. The lumped mass lies below the
/// exact frequency, the consistent above.
#[test]
fn frequencies_converge_at_the_rate_the_element_predicts() {
    for (mass, expected) in [(MassMatrix::Consistent, 4.0), (MassMatrix::Lumped, 4.0)] {
        let err = |n: usize| {
            let f = Modes::of(&ss(n, mass)).unwrap().frequencies_hz()[0];
            ((f - ss_exact_hz(1)) / ss_exact_hz(1)).abs()
        };
        let (e1, e2, e3) = (err(8), err(16), err(32));
        let (r1, r2) = ((e1 / e2).log2(), (e2 / e3).log2());
        let f = Modes::of(&ss(8, mass)).unwrap().frequencies_hz()[0];
        assert_eq!(
            f > ss_exact_hz(1),
            mass == MassMatrix::Consistent,
            "{mass:?} bound"
        );
        assert!(
            (r2 - expected).abs() < 0.05,
            "{mass:?}: rates {r1:.3}, {r2:.3}"
        );
    }
}

fn one_span(left: Support, right: Support, n: usize) -> CondensedBeam {
    let mut spec = BeamSpec::simply_supported(L, EI, M, Mesh::ElementsPerSpan(n));
    spec.supports = vec![left, right];
    CondensedBeam::new(&spec.build().unwrap()).unwrap()
}

const FREE: Support = Support::Spring {
    vertical_stiffness_n_per_m: 0.0,
    rotational_stiffness_n_m_per_rad: 0.0,
};

/// Cantilever: cos βL cosh βL = −1, roots β₁L = 1.875104, β₂L = 4.694091;
/// fixed-fixed: cos βL cosh βL = 1, roots 4.730041, 7.853205; ω = β² √(EI/m).
#[test]
fn cantilever_and_fixed_fixed_frequencies_match_closed_form() {
    let cases = [
        (
            Support::Fixed {},
            FREE,
            [1.875_104_068_711_961, 4.694_091_132_974_175],
        ),
        (
            Support::Fixed {},
            Support::Fixed {},
            [4.730_040_744_862_704, 7.853_204_624_095_838],
        ),
    ];
    for (left, right, roots) in cases {
        let f = Modes::of(&one_span(left, right, 40))
            .unwrap()
            .frequencies_hz();
        for (j, bl) in roots.iter().enumerate() {
            let exact = bl * bl / (L * L) * (EI / M).sqrt() / (2.0 * PI);
            // 40 elements: the O(h⁴) discretisation error is below 1e-5 for these modes.
            let rel = f[j] / exact - 1.0;
            assert!(
                rel > 0.0 && rel < 1e-5,
                "{left:?}-{right:?} mode {}: {rel:e}",
                j + 1
            );
        }
    }
}

/// A point load P at midspan of a simply supported beam: δ = PL³/(48EI). Hermite elements are
/// nodally exact for nodal loads, and within each element the exact deflection is cubic, so the
/// interpolated deflection equals the closed form δ(x) = P x (3L² − 4x²)/(48EI), x ≤ L/2,
/// everywhere.
#[test]
fn midspan_point_load_deflection_is_exact_everywhere() {
    let beam = ss(10, MassMatrix::Consistent);
    let p = -1000.0; // [N], downwards
    let mid = beam
        .dof_positions_m
        .iter()
        .position(|&x| (x - L / 2.0).abs() < 1e-12)
        .unwrap();
    let mut f = vec![0.0; beam.dofs()];
    f[mid] = p;
    let y = solve(&beam, &f);
    assert!((y[mid] - p * L.powi(3) / (48.0 * EI)).abs() < 1e-12 * (p * L.powi(3) / EI).abs());
    for x in [0.3, 1.7, 2.9, 4.44, 6.0] {
        let r = beam.interpolation_row(x).unwrap();
        let v: f64 = r.iter().zip(&y).map(|(a, b)| a * b).sum();
        let exact = p * x * (3.0 * L * L - 4.0 * x * x) / (48.0 * EI);
        assert!(
            (v - exact).abs() < 1e-11 * exact.abs().max(1e-9),
            "x = {x}: {v} vs {exact}"
        );
    }
}

/// A uniform load q: δ_mid = 5qL⁴/(384EI); the work-equivalent loads make Hermite elements
/// nodally exact. On the condensed model the load is condensed as f_B = f_v + Rᵀ f_θ.
#[test]
fn uniform_load_deflection_matches_closed_form() {
    let spec = BeamSpec::simply_supported(L, EI, M, Mesh::ElementsPerSpan(8));
    let full = FullModel::assemble(&spec.build().unwrap());
    let q = -2000.0;
    let load = full.uniform_load(q);
    let u = full.solve_static(&load).unwrap();
    let beam = full.condense().unwrap();
    let exact = 5.0 * q * L.powi(4) / (384.0 * EI);
    let mid_full = full
        .dofs
        .iter()
        .position(|d| d.node == 4 && d.kind == fe_beam::model::DofKind::Vertical)
        .unwrap();
    assert!((u[mid_full] - exact).abs() < 1e-12 * exact.abs());
    // Condensed: split the load into vertical and rotational parts.
    let mut f_b = vec![0.0; beam.dofs()];
    let mut rot = 0;
    for (i, d) in full.dofs.iter().enumerate() {
        match d.kind {
            fe_beam::model::DofKind::Vertical => {
                let k = beam.vertical_dof[d.node].unwrap();
                f_b[k] += load[i];
            }
            fe_beam::model::DofKind::Rotation => {
                for (k, fk) in f_b.iter_mut().enumerate() {
                    *fk += beam.recovery[(rot, k)] * load[i];
                }
                rot += 1;
            }
        }
    }
    let y = solve(&beam, &f_b);
    assert!((y[3] - exact).abs() < 1e-12 * exact.abs());
}

/// The first mode sin(πx/L) with unit maximum has modal mass ∫ m sin² dx = mL/2.
#[test]
fn first_modal_mass_is_half_the_total_mass() {
    let beam = ss(40, MassMatrix::Consistent);
    let modes = Modes::of(&beam).unwrap();
    let beam = fe_beam::WalkingLine::Beam(Box::new(beam));
    for norm in [Normalisation::UnitMaximum, Normalisation::UnitAt(L / 2.0)] {
        let m1 = modes.modal_mass_kg(&beam, 0, norm).unwrap().unwrap();
        assert!((m1 / (M * L / 2.0) - 1.0).abs() < 1e-6, "{norm:?}: {m1}");
    }
    assert_eq!(
        modes.modal_mass_kg(&beam, 0, Normalisation::Mass).unwrap(),
        Some(1.0)
    );
    // On an odd mesh no node sits at an antinode of the odd modes: the peak between the
    // nodes counts (it once read the nodes only, 1448 kg instead of 1440 on the paper beam).
    for elements in [21, 15] {
        let beam = ss(elements, MassMatrix::Consistent);
        let modes = Modes::of(&beam).unwrap();
        let line = fe_beam::WalkingLine::Beam(Box::new(beam));
        for j in 0..3 {
            let m = modes
                .modal_mass_kg(&line, j, Normalisation::UnitMaximum)
                .unwrap()
                .unwrap();
            // The condensed mesh's own error grows with the mode (1e-4 for the third on 21
            // elements); reading the nodes only was 0.56 % off on the first.
            let tolerance = [1e-5, 1e-5, 5e-4][j];
            let e = (m / (M * L / 2.0) - 1.0).abs();
            assert!(e < tolerance, "{elements} elements, mode {}: {m}", j + 1);
        }
    }
    // The second mode has a node at midspan: no unit-at-midspan normalisation exists.
    assert_eq!(
        modes
            .modal_mass_kg(&beam, 1, Normalisation::UnitAt(L / 2.0))
            .unwrap(),
        None
    );
}

pub fn solve(beam: &CondensedBeam, f: &[f64]) -> Vec<f64> {
    use faer::linalg::solvers::Solve;
    let llt = beam.stiffness.llt(faer::Side::Lower).unwrap();
    let rhs = faer::Mat::from_fn(f.len(), 1, |i, _| f[i]);
    let y = llt.solve(&rhs);
    (0..f.len()).map(|i| y[(i, 0)]).collect()
}

/// The sign of a mode shape is fixed by its largest ordinate, and of ordinates equal in size (to
/// 10⁻⁶) by the first: on a symmetric two-span beam the antisymmetric modes reach their largest
/// ordinate once in each span, with opposite signs, and the eigen-solver's rounding alone would
/// pick between them (the committed two-span example flipped a shape on regeneration). The span-1
/// peak is positive in every such mode.
#[test]
fn a_shape_with_two_equal_peaks_takes_the_sign_of_the_first() {
    let mut spec = BeamSpec::simply_supported(22.0, 3e9, 1200.0, Mesh::ElementsPerSpan(22));
    spec.spans_m = vec![22.0, 22.0];
    spec.supports = vec![Support::Pin {}, Support::Roller {}, Support::Roller {}];
    let modes = Modes::of(&CondensedBeam::new(&spec.build().unwrap()).unwrap()).unwrap();
    let mut ties = 0;
    for j in 0..modes.len().min(8) {
        let shape = modes.shape(j);
        let big = shape.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let near: Vec<f64> = shape
            .iter()
            .copied()
            .filter(|v| v.abs() >= (1.0 - 1e-6) * big)
            .collect();
        assert!(
            near[0] > 0.0,
            "mode {}: first largest ordinate {}",
            j + 1,
            near[0]
        );
        if near.len() > 1 && near.iter().any(|v| *v < 0.0) {
            ties += 1;
        }
    }
    // Half the modes of a symmetric two-span beam are antisymmetric.
    assert!(ties >= 3, "{ties} modes with two opposite peaks");
}

#[test]
fn a_beams_lateral_modes_are_those_of_its_lateral_stiffness() {
    // A simply supported span of EI_z = 4 EI_y: the lateral frequencies are n²π/(2L²)·√(EI_z/m),
    // twice the vertical ones; the lateral damping its own.
    use fe_beam::{BridgeSpec, Damping, LateralBeam, Measured, ModeDirection, Tuning};
    let (l, ei, m) = (30.0, 2.0e9, 1500.0);
    let mut spec = BridgeSpec {
        name: "span".into(),
        beam: fe_beam::BeamSpec::simply_supported(l, ei, m, fe_beam::Mesh::NodeSpacingM(0.5)),
        damping: Damping::Modal { ratios: vec![0.01] },
        tuning: Tuning::default(),
        measured: Measured::default(),
        lateral: Some(LateralBeam {
            flexural_rigidity_n_m2: 4.0 * ei,
            damping: Damping::Modal {
                ratios: vec![0.007],
            },
        }),
    };
    let lateral = spec.build_lateral().unwrap();
    assert_eq!(lateral.direction, ModeDirection::Lateral);
    assert_eq!(spec.build().unwrap().direction, ModeDirection::Vertical);
    for (j, f) in lateral.modes.frequencies_hz().iter().take(3).enumerate() {
        let n = (j + 1) as f64;
        let exact = n * n * std::f64::consts::PI / (2.0 * l * l) * (4.0 * ei / m).sqrt();
        assert!(
            (f / exact - 1.0).abs() < 1e-4,
            "mode {}: {f} Hz against {exact}",
            j + 1
        );
    }
    assert!((lateral.damping_ratio(0) - 0.007).abs() < 1e-12);
    spec.lateral = None;
    let e = spec.build_lateral().unwrap_err().to_string();
    assert!(
        e.contains("lateral") && e.contains("flexural_rigidity_n_m2"),
        "{e}"
    );
}
