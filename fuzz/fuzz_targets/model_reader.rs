//! libFuzzer target: arbitrary bytes through the model reader, the analyser and the compiler.
//! Every stage must return `Ok` or a typed error; a panic or a libFuzzer timeout is a finding.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mstmm_compiler::compile;
use mstmm_topology::{analyse, AnalysisOptions, Model};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(model) = Model::from_json(text) else { return };
    let Ok(analysis) = analyse(model, &AnalysisOptions::default()) else {
        return;
    };
    let _ = compile(&analysis);
});
