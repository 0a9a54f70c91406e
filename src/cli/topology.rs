//! `mstmm topology` (the analysed topology, as text or JSON) and `mstmm equations` (the overall
//! transfer equation, as text or LaTeX).

use super::{options, Failure};
use crate::{EquationsArgs, TopologyArgs};
use mstmm::compiler::{compile, Flavour};
use mstmm::topology::analyse;

pub(crate) fn topology(a: &TopologyArgs) -> Result<String, Failure> {
    let model = mstmm::read_model(&a.model.model)?;
    let opts = options(&model, &a.model)?;
    let analysis = analyse(model, &opts).map_err(|e| Failure::Input(format!("{}: {e}", a.model.model.display())))?;
    if a.json {
        let mut s = serde_json::to_string_pretty(&analysis.summary()).expect("the summary serialises");
        s.push('\n');
        Ok(s)
    } else {
        Ok(analysis.to_string())
    }
}

pub(crate) fn equations(a: &EquationsArgs) -> Result<String, Failure> {
    let model = mstmm::read_model(&a.model.model)?;
    let opts = options(&model, &a.model)?;
    let path = a.model.model.display();
    let analysis = analyse(model, &opts).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let compiled = compile(&analysis).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let mut s = compiled.dump(if a.latex { Flavour::Latex } else { Flavour::Text });
    if !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}
