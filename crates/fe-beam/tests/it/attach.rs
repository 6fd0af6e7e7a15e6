//! Dampers and occupants fixed to the deck against closed forms and independent models.

use fe_beam::external::ModalSection;
use fe_beam::{
    Attachment, AttachmentKind, BeamSpec, Bridge, BridgeSpec, Damping, DenHartog, Measured, Mesh,
    ModalBridgeSpec, PointMass, Tuning,
};
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

const L: f64 = 20.0;
const EI: f64 = 2e9;
const MASS_PER_M: f64 = 1000.0;

fn beam(point_masses: Vec<PointMass>) -> Bridge {
    let mut beam = BeamSpec::simply_supported(L, EI, MASS_PER_M, Mesh::NodeSpacingM(1.0));
    beam.point_masses = point_masses;
    BridgeSpec {
        name: "20 m simple span".into(),
        beam,
        damping: Damping::Modal { ratios: vec![0.01] },
        tuning: Tuning::default(),
        measured: Measured::default(),
        lateral: None,
    }
    .build()
    .unwrap()
}

fn damper(position_m: f64, mass_kg: f64, frequency_hz: f64, damping_ratio: f64) -> Attachment {
    Attachment {
        kind: AttachmentKind::Damper,
        position_m,
        mass_kg,
        frequency_hz,
        damping_ratio,
    }
}

/// One undamped mode of frequency `f_hz`, mass-normalised shape sin(πx/L)·√(2/(m L)) sampled
/// at 41 stations (cubic spline).
fn one_mode(f_hz: f64) -> Bridge {
    let stations: Vec<f64> = (0..=40).map(|i| L * i as f64 / 40.0).collect();
    let amplitude = (2.0 / (MASS_PER_M * L)).sqrt();
    let shapes: Vec<Vec<f64>> = stations
        .iter()
        .map(|x| vec![amplitude * (PI * x / L).sin()])
        .collect();
    ModalBridgeSpec {
        name: "one mode".into(),
        modal: ModalSection {
            shapes: "shapes.csv".into(),
            frequencies_hz: vec![f_hz],
            damping_ratios: vec![0.0],
            modal_masses_kg: None,
            columns: None,
            max_frequency_hz: None,
            interpolation: Default::default(),
            response_position_m: None,
            direction: Default::default(),
        },
    }
    .build_from_shapes("shapes", &stations, &shapes)
    .unwrap()
}

#[test]
fn a_stiff_attachment_is_a_point_mass_of_the_beam() {
    // An attachment a thousand times stiffer than the beam's modes moves with the deck: the
    // modes of the beam below it are those of the beam carrying the same mass as a point mass
    // (an independent model: fe-beam's own point masses, lumped at the node).
    let m = 2000.0;
    let stiff = beam(vec![])
        .with_attachments(&[damper(8.0, m, 5000.0, 0.0)])
        .unwrap();
    let point = beam(vec![PointMass {
        position_m: 8.0,
        mass_kg: m,
    }]);
    // The spring's flexibility lowers mode j by about ½ (mass share) (f_j/f_a)²: the bound is
    // a tenth of (f_j/f_a)², and the agreement improves as the square of the stiffening.
    let (a, b) = (stiff.modes.frequencies_hz(), point.modes.frequencies_hz());
    for j in 0..4 {
        let error = (a[j] / b[j] - 1.0).abs();
        let bound = 0.1 * (b[j] / 5000.0).powi(2);
        assert!(
            error < bound,
            "mode {}: {} against {} Hz",
            j + 1,
            a[j],
            b[j]
        );
    }
    let stiffer = beam(vec![])
        .with_attachments(&[damper(8.0, m, 50000.0, 0.0)])
        .unwrap()
        .modes
        .frequencies_hz();
    assert!((stiffer[2] / b[2] - 1.0).abs() < 0.02 * (a[2] / b[2] - 1.0).abs());
    // And the mass lowers the first frequency (Rayleigh: ω'² ≈ ω²/(1 + m φ(x)²)).
    let bare = beam(vec![]).modes.frequencies_hz()[0];
    let phi2 = 2.0 / (MASS_PER_M * L) * (PI * 8.0 / L).sin().powi(2);
    let rayleigh = bare / (1.0 + m * phi2).sqrt();
    assert!(a[0] < bare);
    assert!(
        (a[0] / rayleigh - 1.0).abs() < 5e-3,
        "{} against {rayleigh}",
        a[0]
    );
}

#[test]
fn one_mode_and_one_damper_give_the_two_degree_of_freedom_frequencies() {
    // η (mass 1, stiffness ω²) and the damper's z (mass m, spring k) coupled through φ = φ(x):
    // m λ² − λ (k + m ω² + m k φ²) + k ω² = 0 for λ = ω'².
    let f = 2.0;
    let (x, m, fd) = (7.0, 500.0, 1.9);
    let bridge = one_mode(f)
        .with_attachments(&[damper(x, m, fd, 0.0)])
        .unwrap();
    let phi = (2.0 / (MASS_PER_M * L)).sqrt() * (PI * x / L).sin();
    let (w2, k) = ((2.0 * PI * f).powi(2), m * (2.0 * PI * fd).powi(2));
    let (a, b, c) = (m, -(k + m * w2 + m * k * phi * phi), k * w2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let exact = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)].map(|l| l.sqrt() / (2.0 * PI));
    let got = bridge.modes.frequencies_hz();
    assert_eq!(got.len(), 2);
    for j in 0..2 {
        assert!(
            (got[j] / exact[j] - 1.0).abs() < 1e-9,
            "{} against {} Hz",
            got[j],
            exact[j]
        );
    }
}

#[test]
fn a_damper_at_a_node_of_a_mode_leaves_that_mode_alone() {
    // Midspan is a node of the second (antisymmetric) mode of a simple span.
    let bare = beam(vec![]);
    let damped = bare
        .with_attachments(&[damper(L / 2.0, 800.0, 1.5, 0.08)])
        .unwrap();
    let f = bare.modes.frequencies_hz();
    let g = damped.modes.frequencies_hz();
    // The damper splits mode 1 in two: mode 2 of the bare beam is the third of the damped one.
    assert!(
        (g[2] / f[1] - 1.0).abs() < 1e-9,
        "{} against {}",
        g[2],
        f[1]
    );
    assert!((damped.damping_ratio(2) / bare.damping_ratio(1) - 1.0).abs() < 1e-6);
    // Its shape on the deck is unchanged, and the damper does not move in it.
    let n = bare.dofs();
    let (a, b) = (bare.modes.shape(1), damped.modes.shape(2));
    let sign = a[3].signum() * b[3].signum();
    for d in 0..n {
        assert!(
            (a[d] - sign * b[d]).abs() < 1e-9 * a[3].abs().max(1e-12),
            "DOF {d}"
        );
    }
    assert!(b[n].abs() < 1e-9 * a[3].abs());
}

/// |v(x) / v_static| of the bridge for a harmonic force at x, solved directly from the
/// assembled M', C', K' (the attachment's DOF included).
fn amplification(bridge: &Bridge, x: f64, omega: f64) -> f64 {
    let n = bridge.dofs();
    let r = DVector::from_vec(bridge.interpolation_row(x).unwrap());
    let dynamic = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(
            bridge.stiffness[(i, j)] - omega * omega * bridge.mass[(i, j)],
            omega * bridge.damping[(i, j)],
        )
    });
    let rc = r.map(|v| Complex::new(v, 0.0));
    let v = dynamic.lu().solve(&rc).unwrap();
    let still = bridge.stiffness.clone().lu().solve(&r).unwrap();
    // Statically the damper's spring carries nothing: the same as the bare structure.
    rc.dot(&v).norm() / r.dot(&still)
}

#[test]
fn den_hartog_tuning_gives_the_fixed_points_and_the_equal_peaks() {
    // Den Hartog (1956) §3.3: on an undamped single-mode structure the amplification curves of
    // every damper damping pass through two fixed points, of height √(1 + 2/μ) when tuned to
    // f_d/f = 1/(1 + μ), at g² = (1 ± √(μ/(2 + μ)))/(1 + μ); the optimal damping makes them
    // (about) the peaks.
    let f = 2.0;
    let x = 10.0;
    for mu in [0.01, 0.05] {
        let phi2 = 2.0 / (MASS_PER_M * L);
        let m = mu / phi2; // μ = m_d / M*, M* = 1/φ(x)² at the damper
        let t = DenHartog::new(mu).unwrap();
        let height = (1.0 + 2.0 / mu).sqrt();
        assert!((t.peak_amplification - height).abs() < 1e-12);
        let tuned = |zeta: f64| {
            one_mode(f)
                .with_attachments(&[damper(x, m, f * t.frequency_ratio, zeta)])
                .unwrap()
        };
        let at = |b: &Bridge, g: f64| amplification(b, x, g * 2.0 * PI * f);
        for sign in [-1.0, 1.0] {
            let g = ((1.0 + sign * (mu / (2.0 + mu)).sqrt()) / (1.0 + mu)).sqrt();
            for zeta in [0.02, t.damping_ratio, 0.3] {
                let a = at(&tuned(zeta), g);
                assert!(
                    (a / height - 1.0).abs() < 1e-7,
                    "μ {mu}, ζ {zeta}, g {g}: {a} against {height}"
                );
            }
        }
        // With the optimal damping the curve's peak is the fixed points' height to a few per
        // cent, and lower than with half or twice that damping.
        let peak = |zeta: f64| {
            let b = tuned(zeta);
            (0..4000)
                .map(|i| at(&b, 0.7 + 0.6 * i as f64 / 4000.0))
                .fold(0.0, f64::max)
        };
        let best = peak(t.damping_ratio);
        assert!(
            best >= height * (1.0 - 1e-9) && best < 1.03 * height,
            "{best} {height}"
        );
        assert!(peak(0.5 * t.damping_ratio) > best && peak(2.0 * t.damping_ratio) > best);
    }
}

#[test]
fn a_bridge_with_attachments_is_not_exported_as_a_modal_bridge() {
    // A modal bridge file has no place for them; without the check the stations' ordinates
    // would be multiplied by shapes with more rows than the line has DOFs.
    let damped = one_mode(2.0)
        .with_attachments(&[damper(7.0, 100.0, 1.9, 0.05)])
        .unwrap();
    let e = fe_beam::external::export_modal(&damped, 2, std::path::Path::new("shapes.csv"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`attachments`") && e.contains("1 damper(s)"),
        "{e}"
    );
    assert!(fe_beam::external::export_modal(&one_mode(2.0), 1, "s.csv".as_ref()).is_ok());
}

#[test]
fn an_attachment_off_the_deck_or_without_mass_is_refused_with_its_key() {
    let bare = beam(vec![]);
    for (a, key) in [
        (damper(25.0, 10.0, 2.0, 0.1), "attachments[0].position_m"),
        (damper(5.0, 0.0, 2.0, 0.1), "attachments[0].mass_kg"),
        (
            damper(5.0, 10.0, f64::NAN, 0.1),
            "attachments[0].frequency_hz",
        ),
        (damper(5.0, 10.0, 2.0, -0.1), "attachments[0].damping_ratio"),
    ] {
        let e = bare.with_attachments(&[a]).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn damped_modes_are_the_modal_ratios_without_attachments_and_the_physical_eigenvalues_with() {
    // Proportional damping: the complex modes are the undamped ones with their ratios.
    let bare = beam(vec![]);
    let damped = bare.damped_modes();
    for j in 0..5 {
        assert!((damped[j].frequency_hz / bare.modes.frequencies_hz()[j] - 1.0).abs() < 1e-9);
        assert!((damped[j].damping_ratio - bare.damping_ratio(j)).abs() < 1e-9);
    }
    // With a damper and two occupants: against the eigenvalues of the physical first-order
    // system [0 I; −M⁻¹K −M⁻¹C] over all the DOFs (no modes involved).
    let occupant = |x: f64| Attachment {
        kind: AttachmentKind::Occupant,
        position_m: x,
        mass_kg: 75.0,
        frequency_hz: 5.0,
        damping_ratio: 0.4,
    };
    let b = bare
        .with_attachments(&[
            damper(10.0, 600.0, 1.4, 0.07),
            occupant(6.0),
            occupant(13.0),
        ])
        .unwrap();
    let n = b.dofs();
    let minv = b.mass.clone().try_inverse().unwrap();
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n))
        .copy_from(&(-&minv * &b.stiffness));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &b.damping));
    let mut physical: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| (l.norm() / (2.0 * PI), -l.re / l.norm()))
        .collect();
    physical.sort_by(|x, y| x.0.total_cmp(&y.0));
    let modal = b.damped_modes();
    assert_eq!(modal.len(), physical.len());
    for (m, p) in modal.iter().zip(&physical).take(6) {
        assert!(
            (m.frequency_hz / p.0 - 1.0).abs() < 1e-8,
            "{m:?} against {p:?}"
        );
        assert!((m.damping_ratio - p.1).abs() < 1e-8, "{m:?} against {p:?}");
    }
    // The damper splits the first mode into two, both far more damped than the bridge's 1 %.
    assert!(
        modal[0].damping_ratio > 0.03 && modal[1].damping_ratio > 0.03,
        "{modal:?}"
    );
}
