use mstmm_solver::{column_order, Solver, SparseDetWorkspace};
use mstmm_testkit::models::BOOSTER_JSON;
use mstmm_topology::{AnalysisOptions, Model};
#[test]
fn dump() {
    let model = Model::from_json(BOOSTER_JSON).unwrap();
    let mut s = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let p = &mut s.parts[0];
    for w in [100.0, 300.0, 2600.0] {
        p.design_for(w);
        let m = p.stacked_matrix(w);
        let mut t = Vec::new();
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if m[(i, j)] != 0.0 {
                    t.push((i, j, m[(i, j)]));
                }
            }
        }
        let mut ws = SparseDetWorkspace::<f64>::new(m.nrows());
        ws.set_column_order(Some(&column_order(m.nrows(), &t)));
        let t0 = std::time::Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(ws.scaled_det(m.nrows(), &t));
        }
        let e1 = t0.elapsed().as_secs_f64() / 1000.0;
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            std::hint::black_box(p.det_stacked(w));
        }
        let e2 = t0.elapsed().as_secs_f64() / 200.0;
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            std::hint::black_box(p.det_condensed(w));
        }
        let e3 = t0.elapsed().as_secs_f64() / 200.0;
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            std::hint::black_box(p.det_complex(mstmm_elements::Complex::new(w * w, 0.3 * w * w)));
        }
        let e4 = t0.elapsed().as_secs_f64() / 200.0;
        println!(
            "{w}: n = {} nnz {} sparse LU {:.1} us, det_stacked {:.1} us, condensed {:.1} us complex {:.1} us",
            m.nrows(),
            t.len(),
            e1 * 1e6,
            e2 * 1e6,
            e3 * 1e6,
            e4 * 1e6
        );
    }
}
