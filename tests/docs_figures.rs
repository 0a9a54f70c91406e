//! The figures committed in `docs/figures/` are valid SVG and still tell the truth: the
//! booster's mode-shape figure carries the frequencies the solver computes now (regenerate it
//! with `cargo run --release --example triple_beam_booster docs/figures` if this fails), and
//! the seed's Fig. 8a/8b reproductions parse and carry their legends.

mod common;

use common::{library_spectrum, svg_count, svg_texts};
use mstmm::output::fmt_sig;
use mstmm::solver::Target;

fn figure(name: &str) -> String {
    std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("docs/figures")
            .join(name),
    )
    .unwrap_or_else(|e| panic!("docs/figures/{name}: {e}"))
}

#[test]
fn booster_modes_figure_has_the_current_frequencies() {
    let svg = figure("booster_modes.svg");
    let titles = svg_texts(&svg, "panel-title");
    let (_, lib) = library_spectrum("triple_beam_booster", Target::Lowest(12));
    assert_eq!(titles.len(), 12);
    for (t, m) in titles.iter().zip(&lib.modes) {
        assert!(
            t.contains(&format!("{} Hz", fmt_sig(m.hz(), 5))),
            "{t} vs mode {} at {} Hz",
            m.index,
            m.hz()
        );
    }
    let labels = svg_texts(&svg, "beam-label");
    for beam in ["core", "booster_a", "booster_b"] {
        assert_eq!(labels.iter().filter(|l| *l == beam).count(), 12, "{beam}");
    }
}

#[test]
fn two_beam_figures_parse() {
    let b = figure("two_beam_fig8b.svg");
    assert!(svg_texts(&b, "figure-title")[0].starts_with("Fig. 8b"));
    let legend = svg_texts(&b, "tick-label");
    assert!(legend.iter().any(|t| t == "symmetric") && legend.iter().any(|t| t == "antisymmetric"));
    let a = figure("two_beam_fig8a.svg");
    assert!(svg_texts(&a, "figure-title")[0].starts_with("Fig. 8a"));
    assert_eq!(svg_count(&a, "root-line"), 8);
}
