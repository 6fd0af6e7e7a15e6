//! One interval between events: the closed linear system of the deck, the groups' aggregates
//! and their walker filters, propagated by its matrix exponential (see the crate's docs).
//!
//! Layout of the state `z` (n modes, `G` groups with walkers on the deck):
//! `[q, q̇, (S_g, Ṡ_g, w_g, ẇ_g) for each group, 1]`, size `2n + 4nG + 1`; the last entry is the
//! constant that carries the feet's loads `U_g`.

use nalgebra::{DMatrix, DVector, DVectorView};
use pbi_types::BridgeOperators;
use std::cell::RefCell;

/// The walkers of one pendulum frequency on the deck during the interval.
#[derive(Debug, Clone)]
pub(crate) struct Group {
    /// Ω_g = √(g/L) [rad/s].
    pub omega: f64,
    /// Walkers of the group on the deck.
    pub walkers: usize,
    /// `P_g = Σ mᵢ ψᵢ ψᵢᵀ` \[kg\].
    pub stiffness: DMatrix<f64>,
    /// `U_g = Σ mᵢ ψᵢ uᵢ` \[kg·m\].
    pub load: DVector<f64>,
}

pub(crate) struct Interval {
    n: usize,
    /// Where each group's block starts in `z`, for the groups with walkers.
    slots: Vec<Option<usize>>,
    system: DMatrix<f64>,
    /// The last exponential taken and its time step (samples repeat one step).
    last: RefCell<Option<(f64, DMatrix<f64>)>>,
}

impl Interval {
    pub(crate) fn new(bridge: &BridgeOperators, groups: &[Group]) -> Interval {
        let n = bridge.modes;
        let mut slots = Vec::with_capacity(groups.len());
        let mut next = 2 * n;
        for g in groups {
            if g.walkers > 0 {
                slots.push(Some(next));
                next += 4 * n;
            } else {
                slots.push(None);
            }
        }
        let size = next + 1;
        let one = next;
        let mut a = DMatrix::zeros(size, size);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            a[(n + i, i)] = -bridge.omega[i] * bridge.omega[i];
            for j in 0..n {
                a[(n + i, n + j)] = -bridge.modal_damping[(i, j)];
            }
        }
        for (g, slot) in groups.iter().zip(&slots) {
            let Some(s) = *slot else { continue };
            let o2 = g.omega * g.omega;
            let (sd, w, wd) = (s + n, s + 2 * n, s + 3 * n);
            for i in 0..n {
                // q̈ += Ω²(P q − S + U)
                for j in 0..n {
                    a[(n + i, j)] += o2 * g.stiffness[(i, j)];
                    // S̈ = Ω²(S − P q − U)
                    a[(sd + i, j)] = -o2 * g.stiffness[(i, j)];
                }
                a[(n + i, s + i)] = -o2;
                a[(n + i, one)] += o2 * g.load[i];
                a[(s + i, sd + i)] = 1.0;
                a[(sd + i, s + i)] = o2;
                a[(sd + i, one)] = -o2 * g.load[i];
                // ẅ = Ω²(w − q)
                a[(w + i, wd + i)] = 1.0;
                a[(wd + i, w + i)] = o2;
                a[(wd + i, i)] = -o2;
            }
        }
        Interval {
            n,
            slots,
            system: a,
            last: RefCell::new(None),
        }
    }

    /// The state at the interval's start: the deck's, the aggregates `(S_g, Ṡ_g)` summed from
    /// the walkers (by group, all groups), the filters at rest.
    pub(crate) fn start(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        sums: &[(DVector<f64>, DVector<f64>)],
    ) -> DVector<f64> {
        let n = self.n;
        let mut z = DVector::zeros(self.system.nrows());
        z.rows_mut(0, n).copy_from(q);
        z.rows_mut(n, n).copy_from(qd);
        for (slot, (s, sd)) in self.slots.iter().zip(sums) {
            if let Some(at) = *slot {
                z.rows_mut(at, n).copy_from(s);
                z.rows_mut(at + n, n).copy_from(sd);
            }
        }
        let one = z.len() - 1;
        z[one] = 1.0;
        z
    }

    /// The state `dt` later, `exp(A dt) z`.
    pub(crate) fn advance(&self, z: &DVector<f64>, dt: f64) -> DVector<f64> {
        if dt == 0.0 {
            return z.clone();
        }
        let mut last = self.last.borrow_mut();
        if last
            .as_ref()
            .is_none_or(|(h, _)| h.to_bits() != dt.to_bits())
        {
            *last = Some((dt, (&self.system * dt).exp()));
        }
        let (_, e) = last.as_ref().expect("set above");
        e * z
    }

    pub(crate) fn q<'a>(&self, z: &'a DVector<f64>) -> DVectorView<'a, f64> {
        z.rows(0, self.n)
    }

    pub(crate) fn qd<'a>(&self, z: &'a DVector<f64>) -> DVectorView<'a, f64> {
        z.rows(self.n, self.n)
    }

    /// The modal accelerations q̈ of the state.
    pub(crate) fn qdd(&self, z: &DVector<f64>) -> DVector<f64> {
        self.system.rows(self.n, self.n) * z
    }

    /// The walker filters `(w_g, ẇ_g)` of group `group` (zero for a group with no walkers).
    pub(crate) fn filters(&self, z: &DVector<f64>, group: usize) -> (DVector<f64>, DVector<f64>) {
        let n = self.n;
        match self.slots[group] {
            Some(s) => (
                z.rows(s + 2 * n, n).into_owned(),
                z.rows(s + 3 * n, n).into_owned(),
            ),
            None => (DVector::zeros(n), DVector::zeros(n)),
        }
    }
}
