//! The Euler-Bernoulli beam element with Hermite cubic shape functions.
//!
//! Local DOF order `[v₁, θ₁, v₂, θ₂]`: vertical displacement \[m\] (up positive) and rotation
//! \[rad\] (counter-clockwise, θ = dv/dx) at the left and right node of an element of length
//! `h` \[m\].

/// Hermite cubic shape functions at `ξ = (x − x₁)/h ∈ [0, 1]` of an element of length `h` \[m\]:
/// `v(x) = N₁ v₁ + N₂ θ₁ + N₃ v₂ + N₄ θ₂`.
pub fn shape_functions(xi: f64, h: f64) -> [f64; 4] {
    let xi2 = xi * xi;
    let xi3 = xi2 * xi;
    [
        1.0 - 3.0 * xi2 + 2.0 * xi3,
        h * (xi - 2.0 * xi2 + xi3),
        3.0 * xi2 - 2.0 * xi3,
        h * (xi3 - xi2),
    ]
}

/// First and second x-derivatives of the shape functions at `ξ` for length `h` \[m\].
pub fn shape_derivatives(xi: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let xi2 = xi * xi;
    (
        [
            (6.0 * xi2 - 6.0 * xi) / h,
            1.0 - 4.0 * xi + 3.0 * xi2,
            (6.0 * xi - 6.0 * xi2) / h,
            3.0 * xi2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (h * h),
            (6.0 * xi - 4.0) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0) / h,
        ],
    )
}

/// Element stiffness matrix for flexural rigidity `ei` [N·m²] and length `h` \[m\].
pub fn stiffness(ei: f64, h: f64) -> [[f64; 4]; 4] {
    let c = ei / (h * h * h);
    let (h2, sh) = (h * h, 6.0 * h);
    [
        [12.0 * c, sh * c, -12.0 * c, sh * c],
        [sh * c, 4.0 * h2 * c, -sh * c, 2.0 * h2 * c],
        [-12.0 * c, -sh * c, 12.0 * c, -sh * c],
        [sh * c, 2.0 * h2 * c, -sh * c, 4.0 * h2 * c],
    ]
}

/// Consistent element mass matrix for mass per length `m` [kg/m] and length `h` \[m\].
pub fn consistent_mass(m: f64, h: f64) -> [[f64; 4]; 4] {
    let c = m * h / 420.0;
    let h2 = h * h;
    [
        [156.0 * c, 22.0 * h * c, 54.0 * c, -13.0 * h * c],
        [22.0 * h * c, 4.0 * h2 * c, 13.0 * h * c, -3.0 * h2 * c],
        [54.0 * c, 13.0 * h * c, 156.0 * c, -22.0 * h * c],
        [-13.0 * h * c, -3.0 * h2 * c, -22.0 * h * c, 4.0 * h2 * c],
    ]
}

/// Lumped element mass matrix: half the element's mass on each vertical DOF, no rotary inertia.
pub fn lumped_mass(m: f64, h: f64) -> [[f64; 4]; 4] {
    let half = 0.5 * m * h;
    let mut out = [[0.0; 4]; 4];
    out[0][0] = half;
    out[2][2] = half;
    out
}

/// Work-equivalent nodal loads of a uniform load `q` [N/m] (up positive) on an element of
/// length `h` \[m\]: `q h [1/2, h/12, 1/2, −h/12]`.
pub fn uniform_load(q: f64, h: f64) -> [f64; 4] {
    [
        q * h / 2.0,
        q * h * h / 12.0,
        q * h / 2.0,
        -q * h * h / 12.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The translational shape functions form a partition of unity (a rigid translation is
        /// represented exactly), and the rotational ones reproduce a rigid rotation.
        #[test]
        fn shape_functions_reproduce_rigid_motion(xi in 0.0..=1.0f64, h in 0.01..10.0f64) {
            let n = shape_functions(xi, h);
            prop_assert!((n[0] + n[2] - 1.0).abs() < 1e-14);
            // v = a·x with x = ξh: v₁ = 0, θ₁ = θ₂ = a, v₂ = a h.
            let v = n[1] + n[2] * h + n[3];
            prop_assert!((v - xi * h).abs() < 1e-12 * h.max(1.0));
        }
    }

    #[test]
    fn shape_derivatives_match_finite_differences() {
        let h = 1.3;
        for xi in [0.1, 0.4, 0.77] {
            let d = 1e-6;
            let (n1, n2) = shape_derivatives(xi, h);
            let (a, b) = (shape_functions(xi - d, h), shape_functions(xi + d, h));
            let (c1, _) = shape_derivatives(xi + d, h);
            let (e1, _) = shape_derivatives(xi - d, h);
            for i in 0..4 {
                assert!((n1[i] - (b[i] - a[i]) / (2.0 * d * h)).abs() < 1e-7);
                assert!((n2[i] - (c1[i] - e1[i]) / (2.0 * d * h)).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn shape_functions_interpolate_nodal_values() {
        assert_eq!(shape_functions(0.0, 2.0), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(shape_functions(1.0, 2.0), [0.0, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn element_matrices_integrate_the_shape_functions() {
        // Mass: ∫ m Nᵢ Nⱼ dx by 5-point Gauss-Legendre (exact for degree 6).
        let (m, h) = (3.0, 1.7);
        let gauss = [
            (0.0, 128.0 / 225.0),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let me = consistent_mass(m, h);
        for i in 0..4 {
            for j in 0..4 {
                let integral: f64 = gauss
                    .iter()
                    .map(|&(g, w)| {
                        let n = shape_functions(0.5 * (g + 1.0), h);
                        0.5 * h * w * m * n[i] * n[j]
                    })
                    .sum();
                assert!((integral - me[i][j]).abs() < 1e-12, "M[{i}][{j}]");
            }
        }
        // Stiffness: a rigid motion stores no strain energy.
        let ke = stiffness(5.0, h);
        for rigid in [[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, h, 1.0]] {
            for row in ke {
                let f: f64 = row.iter().zip(rigid).map(|(k, u)| k * u).sum();
                assert!(f.abs() < 1e-10);
            }
        }
    }
}
