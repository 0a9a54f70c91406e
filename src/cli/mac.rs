//! `mstmm mac`: the modal assurance criterion between two mode sets, as CSV and optionally an
//! SVG heat map.

use super::{write_file, Failure};
use crate::MacArgs;
use std::path::Path;

pub(crate) fn mac(a: &MacArgs) -> Result<String, Failure> {
    let read = |p: &Path| -> Result<mstmm::mac::ModeSet, Failure> {
        let text = if p.as_os_str() == "-" {
            let mut t = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut t)
                .map_err(|e| Failure::Input(format!("-: {e}")))?;
            t
        } else {
            std::fs::read_to_string(p).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))?
        };
        mstmm::mac::read_mode_set(&text).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))
    };
    let (sa, sb) = (read(&a.a)?, read(&a.b)?);
    let (m, shared) = mstmm::mac::mac_matrix(&sa, &sb)
        .map_err(|e| Failure::Input(format!("{} and {}: {e}", a.a.display(), a.b.display())))?;
    if shared.len() < sa.modes.len().max(sb.modes.len()) {
        eprintln!(
            "warning: {} shared {} for {} and {} modes: the MAC cannot tell every mode apart",
            shared.len(),
            sa.kind,
            sa.modes.len(),
            sb.modes.len()
        );
    }
    if let Some(svg) = &a.svg {
        let title = format!(
            "MAC: {} (rows) against {} (columns), {} shared {}",
            a.a.display(),
            a.b.display(),
            shared.len(),
            sa.kind
        );
        write_file(svg, &mstmm::mac::mac_svg(&sa, &sb, &m, &title))?;
    }
    Ok(mstmm::mac::mac_csv(&sa, &sb, &m))
}
