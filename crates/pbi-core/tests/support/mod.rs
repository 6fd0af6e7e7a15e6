//! Shared pieces of the pbi-core tests: small scenarios and an independent adaptive integrator.

#![allow(dead_code)]

use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::{Bridge, BridgeSpec, Mesh};
use nalgebra::{DMatrix, DVector};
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
        let n = bridge.dofs();
        let m = DMatrix::from_fn(n, n, |i, j| bridge.beam.mass[(i, j)]);
        Equations {
            m_inv: m.try_inverse().unwrap(),
            k: DMatrix::from_fn(n, n, |i, j| bridge.beam.stiffness[(i, j)]),
            c: DMatrix::from_fn(n, n, |i, j| bridge.damping[(i, j)]),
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

/// Dormand-Prince 5(4) with adaptive steps (error per step below `atol + rtol·|x|`), from
/// `t0` to `t1` exactly.
pub fn dopri5(
    f: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    x: &mut DVector<f64>,
    t0: f64,
    t1: f64,
    rtol: f64,
    atol: f64,
    h: &mut f64,
) {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const B5: [f64; 7] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    const B4: [f64; 7] = [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ];
    let _ = C;
    let mut t = t0;
    while t < t1 {
        let step = h.min(t1 - t);
        let mut k: Vec<DVector<f64>> = Vec::with_capacity(7);
        k.push(f(x));
        for s in 1..7 {
            let mut xs = x.clone();
            for (j, kj) in k.iter().enumerate() {
                if A[s][j] != 0.0 {
                    xs.axpy(step * A[s][j], kj, 1.0);
                }
            }
            k.push(f(&xs));
        }
        let mut x5 = x.clone();
        let mut err = DVector::zeros(x.len());
        for s in 0..7 {
            x5.axpy(step * B5[s], &k[s], 1.0);
            err.axpy(step * (B5[s] - B4[s]), &k[s], 1.0);
        }
        let ratio = err
            .iter()
            .zip(x5.iter().zip(x.iter()))
            .map(|(e, (a, b))| e.abs() / (atol + rtol * a.abs().max(b.abs())))
            .fold(0.0f64, f64::max);
        if ratio <= 1.0 {
            *x = x5;
            t += step;
        }
        let factor = if ratio == 0.0 {
            5.0
        } else {
            (0.9 * ratio.powf(-0.2)).clamp(0.2, 5.0)
        };
        if step == *h || ratio > 1.0 {
            *h = step * factor;
        }
    }
}
