//! One interval between events: the closed linear system of the deck and the groups' walker
//! filters, propagated by its matrix exponential (see the crate's docs).
//!
//! Layout of the state `z` (n modes, `G` groups with walkers on the deck):
//! `[q, q̇, (w_g, ẇ_g, e⁺_g, e⁻_g) for each group]`, size `2n + (2n + 2)G`. `w_g` is the
//! response of `ẅ = Ω_g² (w − q)` from rest, and `e^±_g = e^{±Ω_g t}` carry the free part of
//! the group's walkers (their centres of mass relative to their feet at the interval's start).
//!
//! Why this is the deck's whole forcing: walker i of group g follows
//! `Yᵢ(t) = uᵢ + (Yᵢ₀ − uᵢ) cosh Ω t + (Ẏᵢ₀/Ω) sinh Ω t + ψᵢᵀ w_g(t)`, so the group's
//! `S_g = Σ mᵢ ψᵢ Yᵢ` is `U_g + a_g e^{Ωt} + b_g e^{−Ωt} + P_g w_g` with
//! `a_g, b_g = ½ (Σ mᵢ ψᵢ (Yᵢ₀ − uᵢ) ± Σ mᵢ ψᵢ Ẏᵢ₀ / Ω)`, and the deck's load
//! `Ω² (U_g + P_g q − S_g)` is `Ω² (P_g (q − w_g) − a_g e⁺ − b_g e⁻)`. The feet's `U_g` cancel.
//!
//! The exponential is taken of the balanced matrix (Parlett–Reinsch, powers of two, so exact):
//! the deck's high modes make the plain matrix's norm `ω²·dt`, the balanced one's `ω·dt`, which
//! saves the scaling and squaring most of its squarings.

use nalgebra::linalg::balancing::{balance_parlett_reinsch, unbalance};
use nalgebra::{DMatrix, DVector, DVectorView};
use pbi_types::{BridgeOperators, ModelError, ParameterError};
use std::cell::RefCell;

/// The walkers of one pendulum frequency on the deck at the interval's start.
#[derive(Debug, Clone)]
pub(crate) struct Group {
    /// Ω_g = √(g/L) [rad/s].
    pub omega: f64,
    /// Walkers of the group on the deck.
    pub walkers: usize,
    /// `P_g = Σ mᵢ ψᵢ ψᵢᵀ` \[kg\].
    pub stiffness: DMatrix<f64>,
    /// `Σ mᵢ ψᵢ (Yᵢ₀ − uᵢ)`, the centres of mass relative to the feet \[kg·m\].
    pub offset: DVector<f64>,
    /// `Σ mᵢ ψᵢ Ẏᵢ₀` \[kg·m/s\].
    pub rate: DVector<f64>,
}

/// The largest entry of a system the exponential is taken of: beyond it the squares in the
/// balancing overflow (nalgebra's Parlett–Reinsch loop would not end on an infinite norm).
const MAX_ENTRY: f64 = 1e100;

pub(crate) struct Interval {
    n: usize,
    /// Where each group's block starts in `z`, for the groups with walkers.
    slots: Vec<Option<usize>>,
    /// The system matrix, for the accelerations.
    system: DMatrix<f64>,
    /// The balanced system `B⁻¹ A B` and the diagonal of `B`.
    balanced: DMatrix<f64>,
    scaling: DVector<f64>,
    /// The last exponential taken and its time step (samples repeat one step).
    last: RefCell<Option<(f64, DMatrix<f64>)>>,
}

impl Interval {
    /// The interval's system, refused when its entries have left the range where balancing
    /// and the exponential mean anything (a crowd far above its critical size makes the
    /// walkers' free motion, and so the weights of `e^{±Ωt}`, grow without bound).
    pub(crate) fn new(bridge: &BridgeOperators, groups: &[Group]) -> Result<Interval, ModelError> {
        let n = bridge.modes;
        let mut slots = Vec::with_capacity(groups.len());
        let mut next = 2 * n;
        for g in groups {
            if g.walkers > 0 {
                slots.push(Some(next));
                next += 2 * n + 2;
            } else {
                slots.push(None);
            }
        }
        let size = next;
        let mut a = DMatrix::zeros(size, size);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            a[(n + i, i)] = -bridge.omega[i] * bridge.omega[i];
            for j in 0..n {
                a[(n + i, n + j)] = -bridge.modal_damping[(i, j)];
            }
        }
        for (g, slot) in groups.iter().zip(&slots) {
            let Some(w) = *slot else { continue };
            let o2 = g.omega * g.omega;
            let (wd, up, down) = (w + n, w + 2 * n, w + 2 * n + 1);
            for i in 0..n {
                // q̈ += Ω² (P (q − w) − a e⁺ − b e⁻)
                for j in 0..n {
                    a[(n + i, j)] += o2 * g.stiffness[(i, j)];
                    a[(n + i, w + j)] = -o2 * g.stiffness[(i, j)];
                }
                let rate = g.rate[i] / g.omega;
                a[(n + i, up)] = -o2 * 0.5 * (g.offset[i] + rate);
                a[(n + i, down)] = -o2 * 0.5 * (g.offset[i] - rate);
                // ẅ = Ω² (w − q)
                a[(w + i, wd + i)] = 1.0;
                a[(wd + i, w + i)] = o2;
                a[(wd + i, i)] = -o2;
            }
            a[(up, up)] = g.omega;
            a[(down, down)] = -g.omega;
        }
        let largest = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(largest <= MAX_ENTRY) {
            return Err(ParameterError::new(
                "walkers",
                format!("a response of {largest:e} in the coupled system"),
                format!(
                    "the walkers' motion has grown beyond {MAX_ENTRY:e}: the crowd is above its \
                     critical size (`pbi lateral stability`), where the linear model's response \
                     grows without bound; shorten the run or thin the crowd"
                ),
            )
            .into());
        }
        let mut balanced = a.clone();
        let scaling = balance_parlett_reinsch(&mut balanced);
        Ok(Interval {
            n,
            slots,
            system: a,
            balanced,
            scaling,
            last: RefCell::new(None),
        })
    }

    /// The state at the interval's start: the deck's, the filters at rest, `e^± = 1`.
    pub(crate) fn start(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
        let n = self.n;
        let mut z = DVector::zeros(self.system.nrows());
        z.rows_mut(0, n).copy_from(q);
        z.rows_mut(n, n).copy_from(qd);
        for at in self.slots.iter().flatten() {
            z[at + 2 * n] = 1.0;
            z[at + 2 * n + 1] = 1.0;
        }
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
            let mut e = (&self.balanced * dt).exp();
            unbalance(&mut e, &self.scaling);
            *last = Some((dt, e));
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
            Some(s) => (z.rows(s, n).into_owned(), z.rows(s + n, n).into_owned()),
            None => (DVector::zeros(n), DVector::zeros(n)),
        }
    }
}
