//! The FE oracle at matched accuracy (the clusters tests): Richardson on 0.25 m elements, its
//! error estimate the difference to Richardson on 0.5 m elements plus both meshes' rounding
//! levels, and every mode of a spectrum against it.

use super::fe_reference;
use mstmm_fem::Mesh;
use mstmm_solver::Spectrum;
use mstmm_testkit::fe::within;
use mstmm_topology::ValidModel;

/// The FE oracle at matched accuracy: per mode (ascending, zero modes first) its frequency and
/// error estimate, and how many are zero modes.
pub struct FeRef {
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Their error estimates, rad/s.
    pub error: Vec<f64>,
    /// How many are zero modes.
    pub zero: usize,
}

/// Richardson on 0.25 m elements (and halves), with the difference to Richardson on 0.5 m
/// elements (and halves) plus both rounding levels as the error estimate.
pub fn fe_matched(label: &str, m: &ValidModel, n: usize) -> (FeRef, f64) {
    let (coarse, t1) = fe_reference(label, m, n, Mesh::MaxElementLength(0.5));
    let (fine, t2) = fe_reference(label, m, n, Mesh::MaxElementLength(0.25));
    assert!(
        coarse.non_real.is_empty() && fine.non_real.is_empty(),
        "{label}: FE has complex eigenvalues"
    );
    assert_eq!(coarse.zero_modes, fine.zero_modes, "{label}: FE zero modes");
    assert!(fine.modes.len() >= n && coarse.modes.len() >= n, "{label}: FE modes");
    // The rounding part of an FE estimate: its error less the Richardson step.
    let rounding = |f: &mstmm_fem::FrequencyEstimate| (f.error - (f.omega - f.fine).abs()).max(0.0);
    let mut out = FeRef {
        omega: vec![],
        error: vec![],
        zero: fine.zero_modes,
    };
    for (k, (f, c)) in fine.modes.iter().zip(&coarse.modes).take(n).enumerate() {
        out.omega.push(f.omega);
        out.error.push(if k < fine.zero_modes {
            f.error.max(c.error)
        } else {
            (f.omega - c.omega).abs() + rounding(f) + rounding(c)
        });
    }
    (out, t1 + t2)
}

/// Every mode against the FE oracle: the robustness rule and 1e-8 relative. Returns the worst
/// relative difference, the worst relative FE estimate of the flexible modes, and the modes
/// whose FE estimate is above 3e-9·ω (where the 1e-8 bound decides, not the estimate).
#[track_caller]
pub fn agrees_with_matched_fe(label: &str, sp: &Spectrum, fe: &FeRef) -> (f64, f64, Vec<usize>) {
    let (mut worst, mut worst_fe) = (0.0_f64, 0.0_f64);
    let mut loose = Vec::new();
    for (k, t) in sp.modes.iter().enumerate() {
        let (f, e) = (fe.omega[k], fe.error[k]);
        if k < fe.zero {
            assert!(
                t.rigid_body,
                "{label}: mode {}: FE has a zero mode, MSTMM {}",
                k + 1,
                t.omega
            );
            continue;
        }
        assert!(!t.rigid_body, "{label}: mode {}: rigid in MSTMM, FE {f}", k + 1);
        let d = (t.omega - f).abs();
        assert!(
            within(t.omega, t.error, f, e) && d <= 1e-8 * f,
            "{label}: mode {}: MSTMM {} ± {:e} vs FE {f} ± {e:e} (relative difference {:.1e})",
            k + 1,
            t.omega,
            t.error,
            d / f
        );
        worst = worst.max(d / f);
        worst_fe = worst_fe.max(e / f);
        if e > 3e-9 * f {
            loose.push(k + 1);
        }
    }
    (worst, worst_fe, loose)
}
