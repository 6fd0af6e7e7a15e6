//! Modal analysis of the condensed beam: the generalised symmetric eigenproblem
//! `K φ = ω² M φ`, solved as the standard one `(L⁻¹ K L⁻ᵀ) u = ω² u` with `M = L Lᵀ` and
//! `φ = L⁻ᵀ u`, which gives M-orthonormal shapes (`Φᵀ M Φ = I`).

#![allow(non_snake_case)]

use crate::error::BeamError;
use crate::model::CondensedBeam;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

/// How a mode shape is scaled before its modal mass `φᵀ M φ` is reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Normalisation {
    /// `φᵀ M φ = 1` (modal mass 1 kg).
    Mass,
    /// Largest absolute displacement ordinate 1.
    UnitMaximum,
    /// Displacement 1 at this deck position [m].
    UnitAt(f64),
}

/// Natural frequencies and M-orthonormal mode shapes, lowest first.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Circular natural frequencies ω [rad/s].
    pub omega: Vec<f64>,
    /// Mass-normalised mode shapes over the condensed DOFs, one column per mode.
    pub shapes: Mat<f64>,
}

impl Modes {
    /// Solves the eigenproblem of a condensed beam.
    pub fn of(beam: &CondensedBeam) -> Result<Modes, BeamError> {
        Self::solve(&beam.stiffness, &beam.mass)
    }

    /// Solves `K φ = ω² M φ` for symmetric `K` and symmetric positive definite `M`.
    pub fn solve(K: &Mat<f64>, M: &Mat<f64>) -> Result<Modes, BeamError> {
        let n = K.nrows();
        let llt = M.llt(Side::Lower).map_err(|e| {
            BeamError::Numerical(format!("mass matrix not positive definite: {e:?}"))
        })?;
        let L = llt.L();
        let mut X = K.clone();
        solve_lower_triangular_in_place(L, X.as_mut(), Par::Seq); // X = L⁻¹ K
        let mut A = X.transpose().to_owned();
        solve_lower_triangular_in_place(L, A.as_mut(), Par::Seq); // A = L⁻¹ K L⁻ᵀ
        let A = Mat::from_fn(n, n, |i, j| 0.5 * (A[(i, j)] + A[(j, i)]));
        let evd = A
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| BeamError::Numerical(format!("eigen-decomposition failed: {e:?}")))?;
        let mut shapes = evd.U().to_owned();
        solve_upper_triangular_in_place(L.transpose(), shapes.as_mut(), Par::Seq);
        let s = evd.S().column_vector();
        let mut omega = Vec::with_capacity(n);
        for i in 0..n {
            let w2 = s[i];
            if !(w2 > 0.0) {
                return Err(BeamError::Numerical(format!(
                    "eigenvalue ω² = {w2} of mode {} is not positive: the stiffness matrix is \
                     singular (a mechanism)",
                    i + 1
                )));
            }
            omega.push(w2.sqrt());
        }
        // Fix the sign: the largest ordinate of each shape is positive.
        for j in 0..n {
            let (mut big, mut sign) = (0.0, 1.0);
            for i in 0..n {
                if shapes[(i, j)].abs() > big {
                    big = shapes[(i, j)].abs();
                    sign = shapes[(i, j)].signum();
                }
            }
            for i in 0..n {
                shapes[(i, j)] *= sign;
            }
        }
        Ok(Modes { omega, shapes })
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// `true` when there are no modes.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Natural frequencies [Hz].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Mass-normalised shape of mode `j` (0-based) over the condensed DOFs.
    pub fn shape(&self, j: usize) -> Vec<f64> {
        (0..self.shapes.nrows())
            .map(|i| self.shapes[(i, j)])
            .collect()
    }

    /// The factor `s` by which the mass-normalised shape of mode `j` is multiplied to meet the
    /// normalisation; the modal mass of the scaled shape is `s²` [kg]. `None` when the
    /// normalisation is impossible (a node of the mode at the chosen position).
    pub fn scale(
        &self,
        beam: &CondensedBeam,
        j: usize,
        normalisation: Normalisation,
    ) -> Result<Option<f64>, BeamError> {
        let phi = self.shape(j);
        let peak = phi.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        Ok(match normalisation {
            Normalisation::Mass => Some(1.0),
            Normalisation::UnitMaximum => Some(1.0 / peak),
            Normalisation::UnitAt(x) => {
                let r = beam.interpolation_row(x)?;
                let value: f64 = r.iter().zip(&phi).map(|(a, b)| a * b).sum();
                (value.abs() > 1e-9 * peak).then(|| 1.0 / value)
            }
        })
    }

    /// Modal mass [kg] of mode `j` under a normalisation (`None` where it is impossible).
    pub fn modal_mass_kg(
        &self,
        beam: &CondensedBeam,
        j: usize,
        normalisation: Normalisation,
    ) -> Result<Option<f64>, BeamError> {
        Ok(self.scale(beam, j, normalisation)?.map(|s| s * s))
    }
}
