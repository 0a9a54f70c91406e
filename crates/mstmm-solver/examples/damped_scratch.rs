use mstmm_solver::{Solver, Target};
use mstmm_topology::{AnalysisOptions, Model};
fn main() {
    let c: f64 = std::env::args().nth(1).map(|a| a.parse().unwrap()).unwrap_or(10.0);
    let json = format!(r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
      "segments": [{{"length": 1.0, "EI": 1.0e9, "mass_per_length": 1.0}}]}}],
      "masses": [{{"beam": "b", "x": 0.5, "mass": 99.0}}],
      "springs": [{{"name": "k", "stiffness": 1.0e4, "a": {{"beam": "b", "x": 0.5}}}}],
      "dampers": [{{"name": "d", "coefficient": {c}, "a": {{"beam": "b", "x": 0.5}}}}]}}"#);
    let mut solver = Solver::new(Model::from_json(&json).unwrap(), &AnalysisOptions::default()).unwrap();
    probe(&mut solver);
    let t = std::time::Instant::now();
    match solver.solve(Target::Lowest(4)) {
        Ok(s) => {
            for m in &s.modes { println!("{:?}", m); }
            println!("{:?}", s.checks);
            println!("evals {} {} in {:?}", s.real_evaluations, s.complex_evaluations, t.elapsed());
        }
        Err(e) => println!("error: {e}"),
    }
    let (m, k) = (100.0_f64, 1.0e4_f64);
    let disc = k / m - c * c / (4.0 * m * m);
    if disc > 0.0 { println!("closed form: {} + {}i", disc.sqrt(), c / (2.0 * m)); }
    else { println!("closed form: i{} , i{}", c/(2.0*m) + (-disc).sqrt(), c/(2.0*m) - (-disc).sqrt()); }
}
#[allow(dead_code)]
pub fn probe(solver: &mut Solver) {
    let root = mstmm_elements::Complex::new(9.99987499921874, 0.05);
    for rad in [1e-1, 1e-3, 1e-5] {
        let n = 2000;
        let mut total = 0.0;
        let mut prev = solver.parts[0].det_at(root + mstmm_elements::Complex::new(rad, 0.0)).phase.arg();
        let mut minlog = f64::INFINITY;
        for i in 1..=n {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let v = solver.parts[0].det_at(root + mstmm_elements::Complex::new(rad * t.cos(), rad * t.sin()));
            let p = v.phase.arg();
            minlog = minlog.min(v.log_abs);
            let mut d = p - prev;
            while d > std::f64::consts::PI { d -= 2.0 * std::f64::consts::PI; }
            while d < -std::f64::consts::PI { d += 2.0 * std::f64::consts::PI; }
            total += d;
            prev = p;
        }
        println!("radius {rad}: winding {} minlog {minlog}", total / (2.0 * std::f64::consts::PI));
    }
    for k in 0..12 {
        let d = 10f64.powi(-(k as i32));
        let z = root + mstmm_elements::Complex::new(d, 0.3 * d);
        let v = solver.parts[0].det_at(z);
        println!("dist {d:e}: log {} phase {}", v.log_abs, v.phase);
    }
}
