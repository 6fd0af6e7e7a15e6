//! Assembly of the full model and its static (Guyan) condensation onto the vertical DOFs.
//!
//! Full DOF order: node by node from x = 0, `[vᵢ, θᵢ]` per node, with the rigidly restrained
//! DOFs removed. Condensed DOF order: the free vertical DOFs, node by node from x = 0.
//!
//! With the full free DOFs split into vertical `v` and rotational `θ`, the condensation (Eq. 1
//! of the paper) is
//!
//! ```text
//! θ = R y,            R  = −K_θθ⁻¹ K_θv        (recovery matrix)
//! K_B = K_vv + K_vθ R,   M_B = Tᵀ M T,  T = [I; R]
//! ```
//!
//! which is exact for static loads applied at the vertical DOFs.

#![allow(non_snake_case)]

use crate::element;
use crate::error::BeamError;
use crate::spec::{Beam, MassMatrix};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};

/// Which displacement a full-model DOF is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    /// Vertical displacement \[m\], up positive.
    Vertical,
    /// Rotation \[rad\], counter-clockwise (θ = dv/dx).
    Rotation,
}

/// One DOF of the full model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dof {
    /// Node index.
    pub node: usize,
    /// Vertical or rotational.
    pub kind: DofKind,
}

/// The assembled full model over its free DOFs (rigid restraints removed, springs included).
#[derive(Debug, Clone)]
pub struct FullModel {
    /// The meshed beam.
    pub beam: Beam,
    /// The free DOFs, in order.
    pub dofs: Vec<Dof>,
    /// Stiffness matrix [N/m, N, N·m per rad].
    pub stiffness: Mat<f64>,
    /// Mass matrix [kg, kg·m, kg·m²].
    pub mass: Mat<f64>,
}

impl FullModel {
    /// Assembles the element matrices, springs and point masses.
    pub fn assemble(beam: &Beam) -> FullModel {
        let nodes = beam.node_positions_m.len();
        let mut fixed = vec![false; 2 * nodes];
        for (node, s) in &beam.supports {
            fixed[2 * node] |= s.fixes_displacement();
            fixed[2 * node + 1] |= s.fixes_rotation();
        }
        let mut index = vec![usize::MAX; 2 * nodes];
        let mut dofs = Vec::new();
        for g in 0..2 * nodes {
            if !fixed[g] {
                index[g] = dofs.len();
                dofs.push(Dof {
                    node: g / 2,
                    kind: if g % 2 == 0 {
                        DofKind::Vertical
                    } else {
                        DofKind::Rotation
                    },
                });
            }
        }
        let n = dofs.len();
        let mut K = Mat::<f64>::zeros(n, n);
        let mut M = Mat::<f64>::zeros(n, n);
        for e in 0..nodes - 1 {
            let h = beam.node_positions_m[e + 1] - beam.node_positions_m[e];
            let ke = element::stiffness(beam.element_flexural_rigidity_n_m2[e], h);
            let m = beam.element_mass_per_length_kg_per_m[e];
            let me = match beam.spec.mass_matrix {
                MassMatrix::Consistent => element::consistent_mass(m, h),
                MassMatrix::Lumped => element::lumped_mass(m, h),
            };
            let g = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            for a in 0..4 {
                for b in 0..4 {
                    let (i, j) = (index[g[a]], index[g[b]]);
                    if i != usize::MAX && j != usize::MAX {
                        K[(i, j)] += ke[a][b];
                        M[(i, j)] += me[a][b];
                    }
                }
            }
        }
        for (node, s) in &beam.supports {
            let (v, t) = (index[2 * node], index[2 * node + 1]);
            if v != usize::MAX {
                K[(v, v)] += s.vertical_stiffness();
            }
            if t != usize::MAX {
                K[(t, t)] += s.rotational_stiffness();
            }
        }
        for &(node, mass) in &beam.point_masses {
            let i = index[2 * node];
            if i != usize::MAX {
                M[(i, i)] += mass;
            }
        }
        FullModel {
            beam: beam.clone(),
            dofs,
            stiffness: K,
            mass: M,
        }
    }

    /// Work-equivalent load vector of a uniform load `q` [N/m] (up positive) over the deck.
    pub fn uniform_load(&self, q_n_per_m: f64) -> Vec<f64> {
        let x = &self.beam.node_positions_m;
        let mut by_global = vec![0.0; 2 * x.len()];
        for e in 0..x.len() - 1 {
            let fe = element::uniform_load(q_n_per_m, x[e + 1] - x[e]);
            for a in 0..4 {
                by_global[2 * e + a] += fe[a];
            }
        }
        self.dofs
            .iter()
            .map(|d| by_global[2 * d.node + usize::from(d.kind == DofKind::Rotation)])
            .collect()
    }

    /// Solves K u = f on the full model.
    pub fn solve_static(&self, load: &[f64]) -> Result<Vec<f64>, BeamError> {
        let llt = self.stiffness.llt(Side::Lower).map_err(|e| {
            crate::error::not_positive_definite(
                "stiffness matrix",
                crate::error::dense_pivot(&e),
                "the beam is not supported against rigid-body motion, or a stiffness is not \
                     positive",
            )
        })?;
        let f = Mat::from_fn(load.len(), 1, |i, _| load[i]);
        let u = llt.solve(&f);
        crate::simd::clear_upper_state();
        Ok((0..load.len()).map(|i| u[(i, 0)]).collect())
    }
}

/// The bridge substructure of the paper: the beam condensed onto its free vertical DOFs.
#[derive(Debug, Clone)]
pub struct CondensedBeam {
    /// The meshed beam.
    pub beam: Beam,
    /// Node index of each condensed DOF.
    pub dof_nodes: Vec<usize>,
    /// Position of each condensed DOF \[m\].
    pub dof_positions_m: Vec<f64>,
    /// Condensed mass matrix M_B \[kg\].
    pub mass: Mat<f64>,
    /// Condensed stiffness matrix K_B [N/m].
    pub stiffness: Mat<f64>,
    /// Recovery matrix R: free rotations \[rad\] = R · y.
    pub recovery: Mat<f64>,
    /// Row of R for each node's rotation (`None` where the rotation is fixed).
    pub rotation_row: Vec<Option<usize>>,
    /// Condensed DOF of each node's vertical displacement (`None` where it is fixed).
    pub vertical_dof: Vec<Option<usize>>,
}

impl CondensedBeam {
    /// Assembles and condenses a beam.
    pub fn new(beam: &Beam) -> Result<CondensedBeam, BeamError> {
        FullModel::assemble(beam).condense()
    }

    /// Number of condensed (vertical) DOFs.
    pub fn dofs(&self) -> usize {
        self.dof_nodes.len()
    }

    /// Deck length \[m\].
    pub fn deck_length_m(&self) -> f64 {
        *self.beam.node_positions_m.last().expect("nodes")
    }

    /// The row vector `r(x)` with `v(x) = r(x) · y`: Hermite interpolation of the element under
    /// `x` with the rotations recovered from the condensed DOFs. At a node it is the unit row
    /// of that node's DOF (zero at a rigid support).
    pub fn interpolation_row(&self, x_m: f64) -> Result<Vec<f64>, BeamError> {
        let x = &self.beam.node_positions_m;
        let tol = crate::line::on_deck(x_m, self.deck_length_m())?;
        let mut row = vec![0.0; self.dofs()];
        // A node within rounding of x gets its unit row exactly.
        if let Some(i) = x.iter().position(|&xi| (xi - x_m).abs() <= tol) {
            if let Some(d) = self.vertical_dof[i] {
                row[d] = 1.0;
            }
            return Ok(row);
        }
        let e = x.partition_point(|&xi| xi <= x_m).clamp(1, x.len() - 1) - 1;
        let h = x[e + 1] - x[e];
        let n = element::shape_functions((x_m - x[e]) / h, h);
        for (k, node) in [(0, e), (2, e + 1)] {
            if let Some(d) = self.vertical_dof[node] {
                row[d] += n[k];
            }
            if let Some(r) = self.rotation_row[node] {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += n[k + 1] * self.recovery[(r, j)];
                }
            }
        }
        Ok(row)
    }

    /// Rotations \[rad\] of every node recovered from condensed displacements `y` \[m\]
    /// (zero where the rotation is fixed).
    pub fn recover_rotations(&self, y: &[f64]) -> Vec<f64> {
        self.rotation_row
            .iter()
            .map(|r| match r {
                Some(r) => (0..y.len()).map(|j| self.recovery[(*r, j)] * y[j]).sum(),
                None => 0.0,
            })
            .collect()
    }
}

/// Static (Guyan) condensation of a symmetric model onto its `masters`: the slaves follow
/// statically, `x_s = R x_m` with `R = −K_ss⁻¹ K_sm`, and a matrix A condenses to
///
/// ```text
/// Tᵀ A T = A_mm + A_ms R + (A_ms R)ᵀ + Rᵀ (A_ss R),   T = [I; R] (masters, slaves),
/// ```
///
/// and the stiffness, since `K_sm + K_ss R = 0`, to `K_mm + K_ms R`. The blocks of an FE
/// model's matrices are sparse (a DOF couples only with its elements' DOFs): `K_ss` is
/// factored by sparse Cholesky and the products with the blocks are sparse, so that only
/// `Rᵀ (A_ss R)` of the mass and damping is a dense product (R is dense). 2000 DOFs condense
/// in 1.5 s instead of the dense `Tᵀ A T`'s 11.6 s (BENCHMARKS.md).
pub(crate) struct Guyan {
    /// `R` (slaves × masters).
    pub recovery: Mat<f64>,
    masters: Vec<usize>,
    slaves: Vec<usize>,
}

/// The block `A[rows, cols]`, its nonzero entries as a sparse matrix.
fn sparse_block(A: &Mat<f64>, rows: &[usize], cols: &[usize]) -> SparseColMat<usize, f64> {
    let mut entries = Vec::new();
    for (j, &c) in cols.iter().enumerate() {
        for (i, &r) in rows.iter().enumerate() {
            if A[(r, c)] != 0.0 {
                entries.push(Triplet::new(i, j, A[(r, c)]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(rows.len(), cols.len(), &entries)
        .expect("distinct entries within the block's bounds")
}

/// `S X` for a sparse S.
fn sparse_times(S: &SparseColMat<usize, f64>, X: &Mat<f64>) -> Mat<f64> {
    let mut out = Mat::zeros(S.nrows(), X.ncols());
    sparse_dense_matmul(
        out.as_mut(),
        Accum::Replace,
        S.as_ref(),
        X.as_ref(),
        1.0,
        Par::Seq,
    );
    out
}

/// `(A + Aᵀ)/2`.
fn symmetrised(A: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(A.nrows(), A.ncols(), |i, j| 0.5 * (A[(i, j)] + A[(j, i)]))
}

impl Guyan {
    /// The condensation of stiffness `K`; an error when `K_ss` is not positive definite.
    pub fn new(
        K: &Mat<f64>,
        masters: &[usize],
        slaves: &[usize],
    ) -> Result<Guyan, faer::sparse::linalg::LltError> {
        let recovery = if slaves.is_empty() {
            Mat::zeros(0, masters.len())
        } else {
            let Ksm = Mat::from_fn(slaves.len(), masters.len(), |i, j| {
                K[(slaves[i], masters[j])]
            });
            -sparse_block(K, slaves, slaves)
                .sp_cholesky(Side::Lower)?
                .solve(&Ksm)
        };
        crate::simd::clear_upper_state();
        Ok(Guyan {
            recovery,
            masters: masters.to_vec(),
            slaves: slaves.to_vec(),
        })
    }

    /// `Tᵀ A T`, symmetrised.
    pub fn project(&self, A: &Mat<f64>) -> Mat<f64> {
        let (m, R) = (&self.masters, &self.recovery);
        let mut out = Mat::from_fn(m.len(), m.len(), |i, j| A[(m[i], m[j])]);
        if !self.slaves.is_empty() {
            let ms_r = sparse_times(&sparse_block(A, m, &self.slaves), R);
            out = out + &ms_r + ms_r.transpose();
            let ss = sparse_block(A, &self.slaves, &self.slaves);
            // Empty for a lumped mass, which has no rotary terms.
            if ss.compute_nnz() > 0 {
                out += R.transpose() * sparse_times(&ss, R);
            }
        }
        let out = symmetrised(&out);
        crate::simd::clear_upper_state();
        out
    }

    /// `Tᵀ K T = K_mm + K_ms R` for the stiffness `K` the condensation was made with,
    /// symmetrised.
    pub fn project_stiffness(&self, K: &Mat<f64>) -> Mat<f64> {
        let m = &self.masters;
        let mut out = Mat::from_fn(m.len(), m.len(), |i, j| K[(m[i], m[j])]);
        if !self.slaves.is_empty() {
            out += sparse_times(&sparse_block(K, m, &self.slaves), &self.recovery);
        }
        let out = symmetrised(&out);
        crate::simd::clear_upper_state();
        out
    }

    /// The dense `Tᵀ A T` (symmetrised), the reference of the tests.
    #[cfg(test)]
    fn project_dense(&self, A: &Mat<f64>) -> Mat<f64> {
        let order: Vec<usize> = self.masters.iter().chain(&self.slaves).copied().collect();
        let (n, nm) = (order.len(), self.masters.len());
        let t = Mat::from_fn(n, nm, |i, j| match i < nm {
            true => f64::from(i == j),
            false => self.recovery[(i - nm, j)],
        });
        let reordered = Mat::from_fn(n, n, |i, j| A[(order[i], order[j])]);
        symmetrised(&(t.transpose() * &reordered * &t))
    }
}

impl FullModel {
    /// Condenses the rotational DOFs onto the vertical ones.
    pub fn condense(&self) -> Result<CondensedBeam, BeamError> {
        let v: Vec<usize> = (0..self.dofs.len())
            .filter(|&i| self.dofs[i].kind == DofKind::Vertical)
            .collect();
        let t: Vec<usize> = (0..self.dofs.len())
            .filter(|&i| self.dofs[i].kind == DofKind::Rotation)
            .collect();
        let nv = v.len();
        if nv == 0 {
            return Err(BeamError::Numerical(
                "the beam has no free vertical DOF to condense onto".into(),
            ));
        }
        let guyan = Guyan::new(&self.stiffness, &v, &t).map_err(|e| {
            crate::error::not_positive_definite(
                "stiffness of the rotations",
                crate::error::sparse_pivot(&e),
                "a rotation the supports leave free has no stiffness against it (a hinge at a \
                 free end?); fix the rotation or give the beam its flexural rigidity there",
            )
        })?;
        let nodes = self.beam.node_positions_m.len();
        let mut vertical_dof = vec![None; nodes];
        let mut rotation_row = vec![None; nodes];
        for (k, &i) in v.iter().enumerate() {
            vertical_dof[self.dofs[i].node] = Some(k);
        }
        for (k, &i) in t.iter().enumerate() {
            rotation_row[self.dofs[i].node] = Some(k);
        }
        let dof_nodes: Vec<usize> = v.iter().map(|&i| self.dofs[i].node).collect();
        crate::simd::clear_upper_state();
        Ok(CondensedBeam {
            beam: self.beam.clone(),
            dof_positions_m: dof_nodes
                .iter()
                .map(|&n| self.beam.node_positions_m[n])
                .collect(),
            dof_nodes,
            mass: guyan.project(&self.mass),
            stiffness: guyan.project_stiffness(&self.stiffness),
            recovery: guyan.recovery,
            rotation_row,
            vertical_dof,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{BeamSpec, Mesh};

    fn largest(A: &Mat<f64>) -> f64 {
        (0..A.nrows())
            .flat_map(|i| (0..A.ncols()).map(move |j| (i, j)))
            .fold(0.0f64, |m, (i, j)| m.max(A[(i, j)].abs()))
    }

    /// The sparse block formulas against the dense `Tᵀ A T`, for consistent and lumped mass
    /// (whose rotational block is empty), and for a stiffness condensed as a general matrix.
    #[test]
    fn block_formulas_match_the_dense_projection() {
        for (elements, mass) in [
            (8, MassMatrix::Consistent),
            (30, MassMatrix::Consistent),
            (30, MassMatrix::Lumped),
        ] {
            let mut spec =
                BeamSpec::simply_supported(14.64, 3e7, 250.0, Mesh::ElementsPerSpan(elements));
            spec.mass_matrix = mass;
            let full = FullModel::assemble(&spec.build().unwrap());
            let kinds = |kind| {
                (0..full.dofs.len())
                    .filter(|&i| full.dofs[i].kind == kind)
                    .collect::<Vec<_>>()
            };
            let (v, t) = (kinds(DofKind::Vertical), kinds(DofKind::Rotation));
            let guyan = Guyan::new(&full.stiffness, &v, &t).unwrap();
            for (name, fast, dense) in [
                (
                    "mass",
                    guyan.project(&full.mass),
                    guyan.project_dense(&full.mass),
                ),
                (
                    "stiffness",
                    guyan.project_stiffness(&full.stiffness),
                    guyan.project_dense(&full.stiffness),
                ),
                (
                    "stiffness as any matrix",
                    guyan.project(&full.stiffness),
                    guyan.project_dense(&full.stiffness),
                ),
            ] {
                let error = largest(&(&fast - &dense)) / largest(&dense);
                assert!(
                    error < 1e-12,
                    "{elements} elements, {mass:?}, {name}: {error:e}"
                );
            }
        }
    }
}
