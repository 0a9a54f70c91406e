//! Element matrices `[v1, θ1, v2, θ2]` of one beam element: Hermite cubics for an
//! Euler–Bernoulli segment, the interdependent Timoshenko element for a segment with shear
//! stiffness or rotary inertia.

/// Element matrices `[v1, θ1, v2, θ2]` of a segment's element of length `h`: Hermite cubics
/// for an Euler–Bernoulli segment, the interdependent Timoshenko element otherwise.
pub(crate) fn element_matrices(h: f64, seg: &crate::model::FeSegment) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    if seg.shear_stiffness == f64::INFINITY && seg.rotary_inertia == 0.0 {
        hermite_matrices(h, seg.ei, seg.mass_per_length, seg.axial_force)
    } else {
        timoshenko_matrices(h, seg)
    }
}

/// 5-point Gauss–Legendre rule on `[0, 1]` (exact for degree 9): `(node, weight)`.
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_45),
    (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
    (0.953_089_922_969_332, 0.118_463_442_528_094_5),
];

/// The Timoshenko element `[v1, ψ1, v2, ψ2]` (`ψ` the section rotation) of length `h`: the
/// interdependent interpolation (cubic `v`, quadratic `ψ`, exact for the static beam, with
/// `φ = 12EI/(κGA·h²)`) integrated exactly by Gauss: stiffness
/// `∫EI·ψ'² + κGA·(v' − ψ)² + S·v'²`, consistent mass `∫m̄·v² + ρI·ψ²`.
fn timoshenko_matrices(h: f64, seg: &crate::model::FeSegment) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let g = seg.shear_stiffness;
    let phi = if g.is_finite() {
        12.0 * seg.ei / (g * h * h)
    } else {
        0.0
    };
    let c = 1.0 / (1.0 + phi);
    let mut k = [[0.0; 4]; 4];
    let mut m = [[0.0; 4]; 4];
    for (xi, w) in GAUSS5 {
        let (x2, x3) = (xi * xi, xi * xi * xi);
        // Deflection shape functions and their derivatives in x = ξh.
        let nv = [
            c * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi),
            c * h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi),
            -c * (2.0 * x3 - 3.0 * x2 - phi * xi),
            c * h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi),
        ];
        let dv = [
            c * (6.0 * x2 - 6.0 * xi - phi) / h,
            c * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + 0.5 * phi),
            -c * (6.0 * x2 - 6.0 * xi - phi) / h,
            c * (3.0 * x2 - (2.0 - phi) * xi - 0.5 * phi),
        ];
        // Rotation shape functions and their derivatives.
        let npsi = [
            c * 6.0 * (x2 - xi) / h,
            c * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi),
            -c * 6.0 * (x2 - xi) / h,
            c * (3.0 * x2 - (2.0 - phi) * xi),
        ];
        let dpsi = [
            c * 6.0 * (2.0 * xi - 1.0) / (h * h),
            c * (6.0 * xi - 4.0 - phi) / h,
            -c * 6.0 * (2.0 * xi - 1.0) / (h * h),
            c * (6.0 * xi - 2.0 + phi) / h,
        ];
        let wh = w * h;
        for i in 0..4 {
            for j in 0..4 {
                let shear = if g.is_finite() {
                    g * (dv[i] - npsi[i]) * (dv[j] - npsi[j])
                } else {
                    0.0
                };
                k[i][j] += wh * (seg.ei * dpsi[i] * dpsi[j] + shear + seg.axial_force * dv[i] * dv[j]);
                m[i][j] += wh * (seg.mass_per_length * nv[i] * nv[j] + seg.rotary_inertia * npsi[i] * npsi[j]);
            }
        }
    }
    (k, m)
}

/// Hermite-cubic element matrices `[v1, θ1, v2, θ2]`: elastic + geometric stiffness, and
/// consistent mass.
fn hermite_matrices(h: f64, ei: f64, mbar: f64, s: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (h2, h3) = (h * h, h * h * h);
    let ke = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h2, -6.0 * h, 2.0 * h2],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h2, -6.0 * h, 4.0 * h2],
    ];
    let kg = [
        [36.0, 3.0 * h, -36.0, 3.0 * h],
        [3.0 * h, 4.0 * h2, -3.0 * h, -h2],
        [-36.0, -3.0 * h, 36.0, -3.0 * h],
        [3.0 * h, -h2, -3.0 * h, 4.0 * h2],
    ];
    let me = [
        [156.0, 22.0 * h, 54.0, -13.0 * h],
        [22.0 * h, 4.0 * h2, 13.0 * h, -3.0 * h2],
        [54.0, 13.0 * h, 156.0, -22.0 * h],
        [-13.0 * h, -3.0 * h2, -22.0 * h, 4.0 * h2],
    ];
    let (ce, cg, cm) = (ei / h3, s / (30.0 * h), mbar * h / 420.0);
    let mut k = [[0.0; 4]; 4];
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            k[i][j] = ce * ke[i][j] + cg * kg[i][j];
            m[i][j] = cm * me[i][j];
        }
    }
    (k, m)
}
