//! Helpers shared by the command-line tests: run the built `mstmm` binary, locate the example
//! models, solve them through the library for reference numbers, and make scratch folders.

#![allow(dead_code)]

use mstmm::solver::{Solver, Spectrum, Target};
use mstmm::topology::AnalysisOptions;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What one run of the binary gave.
#[derive(Debug)]
pub struct Run {
    /// Exit code.
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs `mstmm` with `args` from the repository root.
#[track_caller]
pub fn mstmm(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_mstmm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the mstmm binary runs");
    Run {
        code: out.status.code().expect("exited normally, not by a signal"),
        stdout: String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        stderr: String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    }
}

/// Runs `mstmm` and asserts exit code 0 and an empty stderr.
#[track_caller]
pub fn ok(args: &[&str]) -> String {
    let r = mstmm(args);
    assert_eq!(r.code, 0, "mstmm {args:?} failed:\n{}", r.stderr);
    assert!(r.stderr.is_empty(), "mstmm {args:?} wrote to stderr:\n{}", r.stderr);
    r.stdout
}

/// Runs `mstmm`, asserts exit code `code`, an empty stdout and a stderr containing every one
/// of `needles`; returns stderr.
#[track_caller]
pub fn fails(args: &[&str], code: i32, needles: &[&str]) -> String {
    let r = mstmm(args);
    assert_eq!(
        r.code, code,
        "mstmm {args:?}: expected exit {code}\nstdout:\n{}\nstderr:\n{}",
        r.stdout, r.stderr
    );
    assert!(
        r.stdout.is_empty(),
        "mstmm {args:?} printed on stdout although it failed:\n{}",
        r.stdout
    );
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "mstmm {args:?}: stderr does not name `{n}`:\n{}",
            r.stderr
        );
    }
    r.stderr
}

/// Path (relative to the repository root) of an example model.
pub fn model(name: &str) -> String {
    format!("examples/models/{name}.json")
}

/// The two example models.
pub const MODELS: [&str; 2] = ["two_beam_three_springs", "triple_beam_booster"];

/// The spectrum of an example model computed through the library.
#[track_caller]
pub fn library_spectrum(name: &str, target: Target) -> (Solver, Spectrum) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(model(name));
    let m = mstmm::read_model(&path).expect("example model reads");
    let mut solver = Solver::new(m, &AnalysisOptions::default()).expect("example model compiles");
    let spectrum = solver.solve(target).expect("example model solves");
    (solver, spectrum)
}

/// A fresh, empty scratch folder for test `name`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Asserts `a ≈ b` to the relative tolerance `rel` (absolute near 0).
#[track_caller]
pub fn close(a: f64, b: f64, rel: f64) {
    assert!(
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-12),
        "{a} vs {b} (relative tolerance {rel})"
    );
}

/// Parses `text` as SVG, checks that it is well-formed XML whose root element is `svg` in
/// the SVG namespace, and returns the texts of every `<text>` element of class `class`.
#[track_caller]
pub fn svg_texts(text: &str, class: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "root element");
    assert_eq!(root.tag_name().namespace(), Some("http://www.w3.org/2000/svg"));
    assert!(root.attribute("viewBox").is_some(), "viewBox");
    doc.descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("class") == Some(class))
        .map(|n| {
            n.descendants()
                .filter(|d| d.is_text())
                .filter_map(|d| d.text())
                .collect::<String>()
        })
        .collect()
}

/// Counts the elements of class `class` in the SVG `text`.
pub fn svg_count(text: &str, class: &str) -> usize {
    let doc = roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count()
}
