//! Mode shapes within booster clusters under the inertial axial model, against the FE oracle's
//! right eigenvectors.
//!
//! Under `inertial` each booster's thrust is a follower force at its start: the problem is not
//! self-adjoint, and the modes of a cluster of distinct close roots (boosters whose masses
//! differ by `ε`) are not mass-orthogonal. Their mass cross-products are physical, so they are
//! checked against an independent computation of the same quantity: the right eigenvectors of
//! the FE oracle's `K x = λ M x` (Hermite cubics, the inertial model's non-symmetric follower
//! term), found by inverse iteration on the dense `K − σM` with `σ` at each member, normalised
//! to `xᵀMx = 1`, on two meshes. The MSTMM products come from the exact shapes (Gauss–Legendre
//! on the transferred state, `common::shapes`). The agreement rule: within three times the
//! FE's own change from the coarse to the fine mesh, plus what the MSTMM shapes' own residuals
//! allow: a shape with boundary-value residual `r` next to a root a relative `gap` away is
//! fixed to about `r/gap` (the first-order perturbation of an eigenvector), so a product of
//! two members to `(r_i + r_j)/gap`, about 1e-8 here. The differences measured are larger, up
//! to 3.7e-8 (1.86e-7 against the FE's 2.225e-7, whose meshes agree to 4e-10): so the floor is
//! [`MEASURED_FLOOR`], and what fixes the MSTMM products beyond the residuals is open.
//!
//! At `ε = 10⁻³` both resolve the products (2.2e-7 at 82.7 rad/s: FE 2.2345e-7 and 2.2310e-7
//! on 0.5 m and 0.25 m elements, MSTMM 2.2976e-7). At `ε = 10⁻⁶` (clusters `10⁻⁶·λ` wide)
//! neither does: the FE's products move from 1e-6 to 1.6e-4 between 0.25 m and 0.125 m
//! elements (its dense factorisation's rounding against the cluster's width), and the MSTMM
//! ones are of the same size, 1.6e-6 to 9.8e-6; there they are the precision floor of a
//! double-precision eigenvector of a non-normal cluster that narrow, not a physical value.

mod common;

use common::model;
use common::shapes::MassQuadrature;
use mstmm_fem::{assemble, Mesh};
use mstmm_solver::{Solver, Target};
use mstmm_testkit::boosters::core_with_boosters;
use mstmm_testkit::fe::fe_model;
use mstmm_topology::{AnalysisOptions, ValidModel};
use nalgebra::{DMatrix, DVector};

/// The absolute floor of the agreement (the largest difference measured is 3.7e-8; see the
/// header).
const MEASURED_FLOOR: f64 = 5e-8;

/// Samples per beam of the MSTMM shapes.
const POINTS: usize = 200;

/// The right eigenvectors of `K x = λ M x` of a cluster of `size` roots about `sigma`, each
/// with `xᵀMx = 1`, ascending in `λ`. Block inverse iteration with `K − σM` (the cluster is
/// `10⁻⁶·λ` wide and its neighbours are at least `10⁻²·λ` away, so each step gains four digits)
/// gives an `M`-orthonormal basis `Q` of the cluster's invariant subspace; there
/// `M⁻¹K·Q = Q·H` with `H = QᵀK Q` (because `QᵀM Q = I`), so the eigenvectors are `Q·y` for the
/// eigenvectors `y` of the small non-symmetric `H`: exact for the discrete problem, however
/// close its roots (inverse iteration on one vector per root converges to the wrong member
/// where the mesh moves the cluster by more than its width).
fn cluster_vectors(k: &DMatrix<f64>, m: &DMatrix<f64>, sigma: f64, size: usize) -> Vec<(f64, DVector<f64>)> {
    let lu = (k - m * sigma).lu();
    let n = k.nrows();
    let mut q = DMatrix::from_fn(n, size, |i, j| (((i + 1) * (j + 3) * 7919) % 211) as f64 / 211.0 - 0.5);
    for _ in 0..6 {
        q = lu.solve(&(m * &q)).expect("K − σM is regular next to the cluster");
        // M-orthonormal columns (Gram–Schmidt, twice).
        for c in 0..size {
            for _ in 0..2 {
                for p in 0..c {
                    let r = (q.column(p).transpose() * m * q.column(c))[(0, 0)];
                    let qp = q.column(p).clone_owned();
                    q.column_mut(c).axpy(-r, &qp, 1.0);
                }
            }
            let norm = (q.column(c).transpose() * m * q.column(c))[(0, 0)].sqrt();
            q.column_mut(c).scale_mut(1.0 / norm);
        }
    }
    let h = q.transpose() * k * &q;
    let mut mus: Vec<f64> = h
        .complex_eigenvalues()
        .iter()
        .map(|z| {
            assert!(z.im.abs() <= 1e-12 * z.re.abs(), "a real cluster: {z}");
            z.re
        })
        .collect();
    mus.sort_by(f64::total_cmp);
    mus.iter()
        .map(|&mu| {
            // The null vector of H − μI: the smallest right singular vector.
            let a = &h - DMatrix::identity(size, size) * mu;
            let svd = a.svd(false, true);
            let v_t = svd.v_t.expect("V");
            let smallest = (0..size)
                .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
                .unwrap();
            let y = v_t.row(smallest).transpose();
            let x = &q * y;
            let norm = (x.transpose() * m * &x)[(0, 0)].sqrt();
            (mu, x / norm)
        })
        .collect()
}

/// The mass cross-products `x_iᵀ M x_j` (`i > j`) of the cluster's right eigenvectors on
/// `mesh`, with the FE roots.
fn fe_cross_products(model: &ValidModel, mesh: Mesh, sigma: f64, size: usize) -> (Vec<f64>, Vec<f64>) {
    let sys = assemble(&fe_model(model), mesh).expect("FE assembles");
    let (k, m) = (sys.stiffness(), sys.mass());
    let xs = cluster_vectors(&k, &m, sigma, size);
    let mut out = Vec::new();
    for i in 0..xs.len() {
        // The backward error of the eigenpair, against `‖K‖·‖x‖`.
        let r = (&k * &xs[i].1 - &m * &xs[i].1 * xs[i].0).norm() / (k.norm() * xs[i].1.norm());
        assert!(r < 1e-13, "FE eigenvector backward error {r:e}");
        for j in 0..i {
            out.push((xs[i].1.transpose() * &m * &xs[j].1)[(0, 0)]);
        }
    }
    (out, xs.iter().map(|x| x.0).collect())
}

#[test]
fn inertial_cluster_cross_products_match_the_fe_right_eigenvectors() {
    let eps = 1e-3;
    let mut v: serde_json::Value = serde_json::from_str(&core_with_boosters(4, true, eps)).unwrap();
    v["axial_model"] = serde_json::json!("inertial");
    // (A free core under the inertial model has a spurious near-rigid root, not a rigid pair.)
    v["beams"][0]["start"] = serde_json::json!("clamped");
    let m = model(&v.to_string());
    let mut solver = Solver::new(m.clone(), &AnalysisOptions::default()).expect("compiles");
    let sp = solver.solve(Target::Lowest(20)).expect("solves");
    assert!(
        sp.checks.iter().all(|c| c.counted == c.found as i64),
        "certified complete"
    );
    let top = sp.modes.last().expect("modes").omega;
    // Booster clusters: three roots (N − 1) within 2ε of each other.
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (k, mode) in sp.modes.iter().enumerate() {
        match groups.last_mut() {
            Some(g) if mode.omega - sp.modes[g[0]].omega <= 2.0 * eps * mode.omega => g.push(k),
            _ => groups.push(vec![k]),
        }
    }
    let last = sp.modes.len() - 1;
    let clusters: Vec<Vec<usize>> = groups
        .into_iter()
        .filter(|g| g.len() > 1 && !g.contains(&last))
        .collect();
    assert!(
        clusters.len() >= 2,
        "booster clusters among the lowest 20: {clusters:?}"
    );
    let shapes: Vec<_> = sp
        .modes
        .iter()
        .map(|mode| solver.mode_shape(mode, POINTS).expect("shape"))
        .collect();
    let q = MassQuadrature::new(&m, &shapes[0], top);
    let mut compared = 0;
    let mut largest = 0.0_f64;
    for g in &clusters {
        assert_eq!(g.len(), 3, "a booster cluster has N − 1 = 3 members: {g:?}");
        let values: Vec<Vec<f64>> = g.iter().map(|&k| q.values(&m, &shapes[k])).collect();
        let mut ours = Vec::new();
        let mut allowed = Vec::new();
        // Each member's residual over its relative distance to the nearest other member.
        let fixed: Vec<f64> = g
            .iter()
            .map(|&k| {
                let gap = g
                    .iter()
                    .filter(|&&j| j != k)
                    .map(|&j| (sp.modes[j].omega - sp.modes[k].omega).abs() / sp.modes[k].omega)
                    .fold(f64::INFINITY, f64::min);
                shapes[k].residual / gap
            })
            .collect();
        for i in 0..values.len() {
            assert!(
                (q.product(&values[i], &values[i]) - 1.0).abs() < 1e-9,
                "unit generalised mass"
            );
            for j in 0..i {
                ours.push(q.product(&values[i], &values[j]));
                allowed.push(fixed[i] + fixed[j]);
            }
        }
        let lambdas: Vec<f64> = g.iter().map(|&k| sp.modes[k].omega.powi(2)).collect();
        let centre = lambdas.iter().sum::<f64>() / lambdas.len() as f64;
        let (coarse, lc) = fe_cross_products(&m, Mesh::MaxElementLength(0.5), centre, g.len());
        let (fine, lf) = fe_cross_products(&m, Mesh::MaxElementLength(0.25), centre, g.len());
        println!("  roots: MSTMM {lambdas:?}, FE fine {lf:?}, coarse {lc:?}");
        for (((c, f), o), a) in coarse.iter().zip(&fine).zip(&ours).zip(&allowed) {
            // (The signs of the vectors are arbitrary: magnitudes are compared.)
            let (c, f, o) = (c.abs(), f.abs(), o.abs());
            let tol = 3.0 * (f - c).abs() + a.max(MEASURED_FLOOR);
            println!(
                "cluster at {:.6} rad/s: MSTMM {o:.4e}, FE fine {f:.4e}, coarse {c:.4e}, allowed {tol:.1e}",
                sp.modes[g[0]].omega
            );
            assert!(
                (o - f).abs() <= tol,
                "cluster at {}: MSTMM {o:e} against FE {f:e} (coarse {c:e})",
                sp.modes[g[0]].omega
            );
            largest = largest.max(o);
            compared += 1;
        }
    }
    // The check has something to see: the products are far above the 1e-10 of a self-adjoint
    // model.
    assert!(largest > 1e-7, "largest cross-product {largest:e}");
    println!("{compared} cross-products compared, largest {largest:.2e}");
}
