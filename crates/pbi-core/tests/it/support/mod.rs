//! Shared pieces of the pbi-core tests: small scenarios and an independent adaptive integrator.

#![allow(dead_code)]

use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::{Bridge, BridgeSpec, Mesh};
use nalgebra::{Complex, DMatrix, DVector};
use pbi_core::exact::Modal;
use pbi_core::{Placement, Walker};

/// The paper's beam on a coarser mesh (10 elements, 9 DOFs): cheap for adaptive references.
pub fn coarse_bridge() -> Bridge {
    let mut spec = BridgeSpec::paper_beam();
    spec.beam.mesh = Mesh::ElementsPerSpan(10);
    spec.build().unwrap()
}

pub fn walker(bridge: &Bridge, pedestrian: Pedestrian, pace_hz: f64) -> Walker {
    Walker::crossing(
        bridge,
        pedestrian,
        Gait {
            pace_frequency_hz: pace_hz,
            step_length_m: 0.7,
        },
        &Placement::Nodes,
        0.0,
        HeelStrikeRule::Set,
    )
    .unwrap()
}

pub fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The coupled equations of motion written out independently of `pbi_core::system`, in
/// second-order form: bridge `M ÿ + C ẏ + K y = r F`, walker `m (ẅ + r·ÿ) = −F`, with
/// `F = k w + c ẇ`. Returns `(ÿ, ẅ)`.
pub struct Equations {
    pub m_inv: DMatrix<f64>,
    pub k: DMatrix<f64>,
    pub c: DMatrix<f64>,
}

impl Equations {
    pub fn new(bridge: &Bridge) -> Equations {
        let m = bridge.mass.clone();
        Equations {
            m_inv: m.try_inverse().unwrap(),
            k: bridge.stiffness.clone(),
            c: bridge.damping.clone(),
        }
    }

    /// ẋ for x = [y, ẏ, w, ẇ] with the walker on row r.
    pub fn rhs(&self, p: &Pedestrian, r: &DVector<f64>, x: &DVector<f64>) -> DVector<f64> {
        let n = self.k.nrows();
        let y = x.rows(0, n);
        let v = x.rows(n, n);
        let (w, wd) = (x[2 * n], x[2 * n + 1]);
        let force = p.stiffness_n_per_m * w + p.damping_n_s_per_m * wd;
        // ÿ depends on F only (F is a state function), so no algebraic loop:
        let ydd = &self.m_inv * (-(&self.k * y) - &self.c * v + r * force);
        let wdd = -force / p.mass_kg - r.dot(&ydd);
        let mut out = DVector::zeros(2 * n + 2);
        out.rows_mut(0, n).copy_from(&v);
        out.rows_mut(n, n).copy_from(&ydd);
        out[2 * n] = wd;
        out[2 * n + 1] = wdd;
        out
    }
}

mod dopri5;
#[allow(unused_imports)]
pub use dopri5::dopri5;

/// Sorted eigenvalues (conjugates added back) for comparison.
pub fn spectrum(modal: &Modal) -> Vec<Complex<f64>> {
    let mut all: Vec<Complex<f64>> = modal
        .lambda
        .iter()
        .zip(&modal.weight)
        .flat_map(|(l, w)| {
            if *w == 2.0 {
                vec![*l, l.conj()]
            } else {
                vec![*l]
            }
        })
        .collect();
    all.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    all
}
