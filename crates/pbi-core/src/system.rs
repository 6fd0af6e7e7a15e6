//! The coupled state-space system of one contact configuration (Eqs. 4–8 of the paper).
//!
//! State layout: `x = [y (n), ẏ (n), w₁, ẇ₁, …, w_P, ẇ_P]` for the P walkers on the deck, in
//! walker order. With `r_p` the interpolation row of walker p's contact (Eq. 2's `L` for a
//! contact on a node) and `F_p = k_p w_p + c_p ẇ_p`:
//!
//! ```text
//! ÿ   = M_B⁻¹ (−K_B y − C_B ẏ + Σ_p r_p F_p)
//! ẅ_p = −F_p / m_p − r_pᵀ ÿ − g·[weight]
//! ```
//!
//! Between two events the system `ẋ = A x + b` is linear, time-invariant and autonomous.

#![allow(non_snake_case)]

use crate::error::SolverError;
use crate::walk::Walker;
use fe_beam::Bridge;
use nalgebra::{DMatrix, DVector};

/// Converts a faer matrix to nalgebra.
pub(crate) fn to_nalgebra(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The bridge matrices the coupled system is made of, factorised once.
#[derive(Debug, Clone)]
pub struct BridgeOperators {
    /// Number of condensed DOFs n.
    pub dofs: usize,
    /// M_B [kg].
    pub mass: DMatrix<f64>,
    /// C_B [N·s/m].
    pub damping: DMatrix<f64>,
    /// K_B [N/m].
    pub stiffness: DMatrix<f64>,
    /// M_B⁻¹.
    pub mass_inv: DMatrix<f64>,
    /// M_B⁻¹ K_B.
    pub mass_inv_stiffness: DMatrix<f64>,
    /// M_B⁻¹ C_B.
    pub mass_inv_damping: DMatrix<f64>,
}

impl BridgeOperators {
    /// Factorises M_B of a bridge.
    pub fn new(bridge: &Bridge) -> Result<BridgeOperators, SolverError> {
        let mass = to_nalgebra(&bridge.beam.mass);
        let stiffness = to_nalgebra(&bridge.beam.stiffness);
        let damping = to_nalgebra(&bridge.damping);
        let chol = mass
            .clone()
            .cholesky()
            .ok_or_else(|| SolverError::Numerical("M_B is not positive definite".into()))?;
        let mass_inv = chol.inverse();
        Ok(BridgeOperators {
            dofs: mass.nrows(),
            mass_inv_stiffness: &mass_inv * &stiffness,
            mass_inv_damping: &mass_inv * &damping,
            mass_inv,
            mass,
            damping,
            stiffness,
        })
    }
}

/// A walker on the deck: which walker, where, and its interpolation row.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Index into the walkers of the simulation.
    pub walker: usize,
    /// Contact position [m].
    pub position_m: f64,
    /// Interpolation row r(x) over the condensed DOFs.
    pub row: DVector<f64>,
}

/// An output channel of the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Vertical acceleration of the deck at the response point [m/s²].
    ResponseAccel,
    /// Vertical displacement of the deck at the response point [m].
    ResponseDisplacement,
    /// Contact force F_con of walker i on the deck [N], up positive.
    ContactForce(usize),
    /// Absolute vertical acceleration of walker i's body centre of mass, ẅ + ÿ_c [m/s²].
    BodyAccel(usize),
}

/// `ẋ = A x + b` for one configuration of contacts.
#[derive(Debug, Clone)]
pub struct CoupledSystem {
    /// Number of bridge DOFs n.
    pub dofs: usize,
    /// The walkers on the deck, in walker order.
    pub contacts: Vec<Contact>,
    /// State matrix A.
    pub a: DMatrix<f64>,
    /// Constant term b (the weights, when included; else zero).
    pub b: DVector<f64>,
    /// Interpolation row of the response point.
    pub response_row: DVector<f64>,
}

impl CoupledSystem {
    /// Builds the system of the bridge with these contacts. `gravity_m_s2` is `Some(g)` when
    /// the walkers' weight is included.
    pub fn new(
        ops: &BridgeOperators,
        walkers: &[Walker],
        contacts: Vec<Contact>,
        response_row: DVector<f64>,
        gravity_m_s2: Option<f64>,
    ) -> CoupledSystem {
        let n = ops.dofs;
        let size = 2 * n + 2 * contacts.len();
        let mut A = DMatrix::<f64>::zeros(size, size);
        let mut b = DVector::<f64>::zeros(size);
        for i in 0..n {
            A[(i, n + i)] = 1.0;
        }
        A.view_mut((n, 0), (n, n)).copy_from(&(-&ops.mass_inv_stiffness));
        A.view_mut((n, n), (n, n)).copy_from(&(-&ops.mass_inv_damping));
        for (p, contact) in contacts.iter().enumerate() {
            let ped = &walkers[contact.walker].pedestrian;
            let (iw, iv) = (2 * n + 2 * p, 2 * n + 2 * p + 1);
            let u = &ops.mass_inv * &contact.row; // M⁻¹ r_p
            for i in 0..n {
                A[(n + i, iw)] += u[i] * ped.stiffness_n_per_m;
                A[(n + i, iv)] += u[i] * ped.damping_n_s_per_m;
            }
            A[(iw, iv)] = 1.0;
        }
        // ẅ_p = −F_p/m_p − r_pᵀ ÿ − g, with ÿ the (already complete) rows n..2n.
        for (p, contact) in contacts.iter().enumerate() {
            let ped = &walkers[contact.walker].pedestrian;
            let (iw, iv) = (2 * n + 2 * p, 2 * n + 2 * p + 1);
            let mut row = DVector::<f64>::zeros(size);
            for i in 0..n {
                row.axpy(-contact.row[i], &A.row(n + i).transpose(), 1.0);
            }
            row[iw] -= ped.stiffness_n_per_m / ped.mass_kg;
            row[iv] -= ped.damping_n_s_per_m / ped.mass_kg;
            A.set_row(iv, &row.transpose());
            if let Some(g) = gravity_m_s2 {
                b[iv] = -g;
            }
        }
        CoupledSystem {
            dofs: n,
            contacts,
            a: A,
            b,
            response_row,
        }
    }

    /// Number of states.
    pub fn size(&self) -> usize {
        self.a.nrows()
    }

    /// Index of walker `walker`'s `w` in the state, if it is on the deck.
    pub fn walker_offset(&self, walker: usize) -> Option<usize> {
        self.contacts
            .iter()
            .position(|c| c.walker == walker)
            .map(|p| 2 * self.dofs + 2 * p)
    }

    /// The channel as an affine function of the state, `c·x + d`; `None` when the channel's
    /// walker is not on the deck.
    pub fn channel_row(&self, channel: Channel, walkers: &[Walker]) -> Option<(DVector<f64>, f64)> {
        let n = self.dofs;
        let size = self.size();
        // r · (rows n..2n of A x + b): the deck acceleration under row r.
        let deck_accel = |r: &DVector<f64>| {
            let mut c = DVector::<f64>::zeros(size);
            let mut d = 0.0;
            for i in 0..n {
                if r[i] != 0.0 {
                    c.axpy(r[i], &self.a.row(n + i).transpose(), 1.0);
                    d += r[i] * self.b[n + i];
                }
            }
            (c, d)
        };
        match channel {
            Channel::ResponseAccel => Some(deck_accel(&self.response_row)),
            Channel::ResponseDisplacement => {
                let mut c = DVector::<f64>::zeros(size);
                c.rows_mut(0, n).copy_from(&self.response_row);
                Some((c, 0.0))
            }
            Channel::ContactForce(w) => {
                let i = self.walker_offset(w)?;
                let ped = &walkers[w].pedestrian;
                let mut c = DVector::<f64>::zeros(size);
                c[i] = ped.stiffness_n_per_m;
                c[i + 1] = ped.damping_n_s_per_m;
                Some((c, 0.0))
            }
            Channel::BodyAccel(w) => {
                let i = self.walker_offset(w)?;
                let p = (i - 2 * n) / 2;
                let (mut c, mut d) = deck_accel(&self.contacts[p].row);
                c.axpy(1.0, &self.a.row(i + 1).transpose(), 1.0);
                d += self.b[i + 1];
                Some((c, d))
            }
        }
    }

    /// The equilibrium `x_eq = −A⁻¹ b` (zero without weight).
    pub fn equilibrium(&self) -> Result<DVector<f64>, SolverError> {
        if self.b.iter().all(|&v| v == 0.0) {
            return Ok(DVector::zeros(self.size()));
        }
        let lu = self.a.clone().lu();
        let x = lu
            .solve(&(-&self.b))
            .ok_or_else(|| SolverError::Numerical("the coupled system matrix is singular".into()))?;
        Ok(x)
    }
}
