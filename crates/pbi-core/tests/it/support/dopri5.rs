//! Dormand–Prince 5(4): an adaptive reference integrator, independent of the solvers, for
//! verification: the tests of pbi-core and the baselines (which include this file by its path)
//! check their integrators against it.

use nalgebra::DVector;

/// Dormand-Prince 5(4) with adaptive steps (error per step below `atol + rtol·|x|`), from
/// `t0` to `t1` exactly; `h` carries the step size between calls.
pub fn dopri5(
    f: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    x: &mut DVector<f64>,
    t0: f64,
    t1: f64,
    rtol: f64,
    atol: f64,
    h: &mut f64,
) {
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
