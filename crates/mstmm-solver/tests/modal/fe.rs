//! Modal quantities against the FE oracle's own eigenvectors (dense generalised eigenproblem of
//! its assembled `K`, `M`): the booster with its core clamped, and seeded random models.

use super::*;

/// The FE modes of a self-adjoint model: `K·φ = λ·M·φ` by Cholesky of `M` and the symmetric
/// eigenproblem of `L⁻¹·K·L⁻ᵀ`; `φ` mass-normalised, ascending `λ`.
struct FeModes {
    system: mstmm_fem::FeSystem,
    m: DMatrix<f64>,
    modes: Vec<(f64, DVector<f64>)>,
}

fn fe_modes(model: &ValidModel, mesh: Mesh) -> FeModes {
    let system = assemble(&fe_model(model), mesh).unwrap();
    let k = system.stiffness();
    let m = system.mass();
    let asym = (&k - k.transpose()).norm() / k.norm();
    assert!(asym < 1e-12, "K is not symmetric ({asym:e}): not a self-adjoint model");
    let l = m.clone().cholesky().expect("M positive definite").l();
    let linv = l.try_inverse().unwrap();
    let c = &linv * &k * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let eig = c.symmetric_eigen();
    let mut modes: Vec<(f64, DVector<f64>)> = (0..eig.eigenvalues.len())
        .map(|i| (eig.eigenvalues[i], linv.transpose() * eig.eigenvectors.column(i)))
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    FeModes { system, m, modes }
}

/// `(translation, rotation)` rigid vectors over the free DOFs, rotation about `z_ref` with
/// the beams' axial offsets.
fn rigid_vectors(fe: &FeModes, offsets: &[f64], z_ref: f64) -> (DVector<f64>, DVector<f64>) {
    let dofs = fe.system.dofs();
    let t = DVector::from_iterator(
        dofs.len(),
        dofs.iter().map(|d| f64::from(d.kind == DofKind::Deflection)),
    );
    let r = DVector::from_iterator(
        dofs.len(),
        dofs.iter().map(|d| match d.kind {
            DofKind::Deflection => offsets[d.beam] + d.x - z_ref,
            DofKind::Rotation => 1.0,
        }),
    );
    (t, r)
}

/// `M·r` for the rigid translation and rotation `r` of the unconstrained structure, restricted
/// to the free DOFs of `fe`: the participation `Γ = φᵀ·M·r` of a mode that vanishes at the
/// constrained DOFs. (Restricting `r` itself instead would change the rigid motion in the
/// elements next to a support, an `O(h)` error.) The mass matrix does not depend on the
/// supports: it is that of the same mesh with every end free.
fn rigid_loads(
    model: &ValidModel,
    fe: &FeModes,
    mesh: Mesh,
    offsets: &[f64],
    z_ref: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut free = model.clone();
    for b in free.beams.iter_mut() {
        b.start = BoundaryCondition::Free;
        b.end = BoundaryCondition::Free;
    }
    let full = fe_modes_of(assemble(&fe_model(&free), mesh).unwrap());
    let (rt, rr) = rigid_vectors(&full, offsets, z_ref);
    let (mt, mr) = (&full.m * rt, &full.m * rr);
    let pick = |v: &DVector<f64>| {
        DVector::from_iterator(
            fe.system.len(),
            fe.system
                .dofs()
                .iter()
                .map(|d| v[full.system.dof_index(d.beam, d.x, d.kind).unwrap()]),
        )
    };
    (pick(&mt), pick(&mr))
}

fn fe_modes_of(system: mstmm_fem::FeSystem) -> FeModes {
    FeModes {
        m: system.mass(),
        system,
        modes: vec![],
    }
}

/// Compares the lowest `n` modes of `model` with the FE's: effective masses, cumulative
/// fractions, kinetic energy per beam, spring strain energies, and the shape `Y` at every FE
/// node. Returns the worst differences (effective masses of the total mass / inertia, energy
/// fractions, shape of its largest entry); `None` when the FE does not resolve the model (an
/// elastic `ω²` more than `10⁻⁶` off ours: very short elements cost it digits) or uses
/// relative DOFs.
fn compare_with_fe(model: &ValidModel, n: usize, reference: &Reference, mesh: Mesh, label: &str) -> Option<[f64; 4]> {
    let (mut solver, modal, omegas) = solve(model, n, reference, 200);
    let g = &modal.geometry;
    let fe = fe_modes(model, mesh);
    // Runs of short elements are assembled in relative DOFs (`Dof::relative`): their entries
    // are not the physical deflections and rotations this comparison reads.
    if fe.system.dofs().iter().any(|d| d.relative) {
        println!("{label}: the FE mesh has relative DOFs (short elements): not compared");
        return None;
    }
    let (lt, lr) = rigid_loads(model, &fe, mesh, &g.offsets, g.reference);
    let dofs = fe.system.dofs().to_vec();
    let spectrum = solver.solve(Target::Lowest(n)).unwrap();
    let top = omegas[n - 1].powi(2);
    for i in 0..n {
        let (lam, w2) = (fe.modes[i].0, omegas[i].powi(2));
        if (lam - w2).abs() > 1e-6 * w2 + 1e-6 * top {
            println!(
                "{label}: not resolved by the FE (mode {}: ω² {w2} against {lam})",
                i + 1
            );
            return None;
        }
    }
    let (mut w_eff, mut w_cum, mut w_energy, mut w_shape) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut cum = (0.0, 0.0);
    for i in 0..n {
        let (lam, phi) = &fe.modes[i];
        let (gt, gr) = (lt.dot(phi), lr.dot(phi));
        cum.0 += gt * gt;
        cum.1 += gr * gr;
        let p = modal.modes[i].as_ref().unwrap();
        // Frequencies first: the same mode.
        assert!(
            (lam - omegas[i].powi(2)).abs() <= 2e-4 * omegas[i].powi(2) + 1e-6 * top,
            "{label} mode {}: ω² {} vs FE {lam}",
            i + 1,
            omegas[i].powi(2)
        );
        // Close pairs (sym./antisym. boosters 0.06 % apart are still apart).
        let apart = |j: usize| j >= n || (fe.modes[j].0 - lam).abs() > 1e-4 * lam.abs().max(fe.modes[2].0);
        let distinct = lam.abs() > 1e-6 * fe.modes[2].0 && apart(i + 1) && (i == 0 || apart(i - 1));
        if apart(i + 1) {
            w_cum = w_cum
                .max((p.cumulative.translation - cum.0 / g.total_mass).abs())
                .max((p.cumulative.rotation - cum.1 / g.inertia).abs());
        }
        if !distinct {
            continue;
        }
        w_eff = w_eff
            .max((p.effective_mass.translation - gt * gt).abs() / g.total_mass)
            .max((p.effective_mass.rotation - gr * gr).abs() / g.inertia);
        // Kinetic energy per beam (M couples no two beams) and each spring's strain energy.
        let elastic = p.stiffness_terms.bending + p.stiffness_terms.springs;
        for (b, beam) in model.beams.iter().enumerate() {
            let idx: Vec<usize> = (0..dofs.len()).filter(|&j| dofs[j].beam == b).collect();
            let kin: f64 = idx
                .iter()
                .map(|&r| idx.iter().map(|&c| phi[r] * fe.m[(r, c)] * phi[c]).sum::<f64>())
                .sum();
            w_energy = w_energy.max((p.energy.kinetic[&beam.name] - kin).abs());
        }
        let y_at = |beam: usize, x: f64| {
            fe.system
                .dof_index(beam, x, DofKind::Deflection)
                .map_or(0.0, |j| phi[j])
        };
        for s in &model.springs {
            let e = s.element.stiffness() * (y_at(s.a.beam, s.a.x) - y_at(s.b.beam, s.b.x)).powi(2);
            w_energy = w_energy.max((p.energy.strain[&s.name] * elastic - e).abs() / lam);
        }
        // The shape at every FE node, sign aligned.
        let shape = solver.mode_shape(&spectrum.modes[i], 200).unwrap();
        let ours: Vec<(f64, f64)> = dofs
            .iter()
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Deflection)
            .map(|(j, d)| (modal::state_at(model, &shape, d.beam, d.x).unwrap()[0], phi[j]))
            .collect();
        let sign = if ours.iter().map(|(a, b)| a * b).sum::<f64>() >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let peak = ours.iter().map(|(_, b)| b.abs()).fold(0.0, f64::max);
        let mut e_shape = 0.0_f64;
        for (a, b) in &ours {
            e_shape = e_shape.max((a - sign * b).abs() / peak);
        }
        if std::env::var("MODAL_DEBUG").is_ok() {
            println!(
                "  mode {}: ω² {:.9e} FE {lam:.9e} eff_t {:.6e} vs {:.6e}, eff_r {:.6e} vs {:.6e}, shape {e_shape:.2e}",
                i + 1,
                omegas[i].powi(2),
                p.effective_mass.translation,
                gt * gt,
                p.effective_mass.rotation,
                gr * gr
            );
        }
        w_shape = w_shape.max(e_shape);
        // The stations at FE nodes are the shape there. (The properties of this very shape:
        // a mode's sign may differ between two computations of it, see issue 13.)
        let p = &modal::properties(model, g, &shape);
        let tpeak = (0..dofs.len())
            .filter(|&j| dofs[j].kind == DofKind::Rotation)
            .map(|j| phi[j].abs())
            .fold(0.0, f64::max);
        for st in &model.stations {
            let at = &p.stations[&st.name];
            for (kind, what, value, peak) in [
                (DofKind::Deflection, "Y", at.y, peak),
                (DofKind::Rotation, "Θ", at.theta, tpeak),
            ] {
                if let Some(j) = fe.system.dof_index(st.at.beam, st.at.x, kind) {
                    let e = (value - sign * phi[j]).abs() / peak;
                    if std::env::var("MODAL_DEBUG").is_ok() && e > 1e-5 {
                        println!("  station {} {what} {value} vs FE {}", st.name, sign * phi[j]);
                    }
                    w_shape = w_shape.max(e);
                }
            }
        }
    }
    println!(
        "{label}: {n} modes against the FE: effective masses {w_eff:.2e}, cumulative {w_cum:.2e}, energies {w_energy:.2e}, shapes {w_shape:.2e}"
    );
    Some([w_eff, w_cum, w_energy, w_shape])
}

#[test]
fn clamped_booster_matches_the_fe_oracle_and_its_sums_converge() {
    for (label, axial) in [
        ("booster, core clamped, no thrust", None),
        ("booster, core clamped, dead thrust", Some("dead")),
    ] {
        let model = booster(true, axial);
        let reference = Reference::Point("core".into(), 0.0);
        let h: f64 = std::env::var("MODAL_H")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.25);
        let w = compare_with_fe(&model, 20, &reference, Mesh::MaxElementLength(h), label).expect("resolved");
        // The bounds are the FE's accuracy: at h = 0.25 m the differences to ours were 4.2e-9
        // (4.0e-8 under the dead thrust), 3.5e-9 (4.0e-8), 2.2e-7 and 2.0e-6; the shapes' at
        // h = 0.125 m rose to 9e-7 in the lowest modes (the rounding of the dense FE problem,
        // whose condition grows like h⁻⁴) and fell in the higher ones.
        assert!(
            w[0] < 2e-7 && w[1] < 2e-7 && w[2] < 2e-6 && w[3] < 1e-5,
            "{label}: {w:?}"
        );
    }
    // The sums over many modes: the FE's complete sum is `rᵀMr` over its free DOFs, which
    // tends to the total mass (and inertia about the clamp) as the mesh is refined; ours
    // converge towards it as modes are added.
    let model = booster(true, None);
    let n = 40;
    let (_, modal, _) = solve(&model, n, &Reference::Point("core".into(), 0.0), 200);
    let cum: Vec<_> = modal.modes.iter().map(|p| p.as_ref().unwrap().cumulative).collect();
    let h = 0.25;
    let system = assemble(&fe_model(&model), Mesh::MaxElementLength(h)).unwrap();
    let fe = FeModes {
        m: system.mass(),
        system,
        modes: vec![],
    };
    let (rt, rr) = rigid_vectors(&fe, &modal.geometry.offsets, 0.0);
    let all_t = rt.dot(&(&fe.m * &rt)) / modal.geometry.total_mass;
    let all_r = rr.dot(&(&fe.m * &rr)) / modal.geometry.inertia;
    println!(
        "clamped booster: cumulative after 10, 20, 40 modes: translation {:.6} {:.6} {:.6}, rotation {:.8} {:.8} {:.8}; FE complete sums {all_t:.6} {all_r:.8}",
        cum[9].translation, cum[19].translation, cum[39].translation, cum[9].rotation, cum[19].rotation, cum[39].rotation
    );
    assert!(cum
        .windows(2)
        .all(|w| w[1].translation >= w[0].translation && w[1].rotation >= w[0].rotation));
    assert!(cum[n - 1].translation < all_t && cum[n - 1].rotation < 1.0);
    // The remaining fraction falls like 1/N (the cantilever's tail is 8/(π²N)): measured
    // 0.0367 after 20 modes, 0.0181 after 40.
    let rest = |k: usize| 1.0 - cum[k - 1].translation;
    assert!(
        rest(40) < 0.6 * rest(20) && rest(40) > 0.4 * rest(20),
        "{} {}",
        rest(20),
        rest(40)
    );
    assert!(rest(40) < 0.02 && 1.0 - cum[n - 1].rotation < 1e-4);
    // The FE's complete sum misses exactly the consistent mass of the clamped node's
    // deflection, (156 + 2·54)/420·m̄·h of the core's first element (the rotation misses
    // nothing at first order: its lever arm vanishes at the clamp).
    let missing = 264.0 / 420.0 * 3000.0 * h / modal.geometry.total_mass;
    assert!((1.0 - all_t - missing).abs() < 1e-12, "{} vs {missing}", 1.0 - all_t);
    assert!((all_r - 1.0).abs() < 1e-6);
}

#[test]
fn seeded_random_models_match_the_fe_oracle() {
    let mut rng = fastrand::Rng::with_seed(20_261_216);
    let (mut compared, mut worst) = (0, [0.0_f64; 4]);
    for case in 0..16 {
        let model = random_model(&mut rng, &Options::modal()).validate().unwrap();
        if std::env::var("MODAL_DEBUG").is_ok() {
            println!("{}", serde_json::to_string(&model.spec).unwrap());
        }
        // A model the dead compression makes unstable has no complete set of real modes.
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
        let Ok(spectrum) = solver.solve(Target::Lowest(6)) else {
            continue;
        };
        if spectrum
            .modes
            .iter()
            .any(|m| m.stability != mstmm_solver::Stability::Stable)
        {
            continue;
        }
        let label = format!("random model {case}");
        let Some(w) = compare_with_fe(
            &model,
            6,
            &Reference::CentreOfMass,
            Mesh::MaxElementLength(0.05),
            &label,
        ) else {
            continue;
        };
        for k in 0..4 {
            worst[k] = worst[k].max(w[k]);
        }
        compared += 1;
    }
    println!("{compared} random models: worst {worst:?}");
    assert!(compared >= 8, "{compared}");
    assert!(
        worst[0] < 2e-7 && worst[1] < 2e-7 && worst[2] < 2e-6 && worst[3] < 1e-4,
        "{worst:?}"
    );
}
