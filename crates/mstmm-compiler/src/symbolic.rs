//! Symbolic block rows of `U_all` (the seed's Eqs. 7–12) and the sizes of its stages; their
//! text and LaTeX dumps are in `dump.rs`.

use crate::error::CompileError;
use mstmm_elements::{Block, Port};
use mstmm_topology::{Analysis, ComponentKind, Downstream, Part, Upstream};

/// Kind of a block row of `U_all`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    /// Transfer equations `Z_root = Σ T Z_tip` (Eq. 7).
    Transfer,
    /// Geometric equations of a dummy body (Eq. 8).
    Geometric,
    /// Supplementary equations of a dummy body (Eq. 9).
    Supplementary,
}

/// A factor of a transfer product: `U_c` of a chain element, or `U_{c,Ik}` of a body input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Factor {
    /// Component index in the part.
    pub component: usize,
    /// Input index at that component (0 for chain elements).
    pub input: usize,
}

/// Which selector matrix opens a geometric or supplementary term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selector {
    /// `H_{j,Ik}` (geometric).
    H(Block),
    /// `E_{j,Ik}` (supplementary).
    E(Block),
}

/// One block of a block row: `sign · [selector] · Π factors`, multiplying `Z_boundary`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Tip boundary index in the part.
    pub boundary: usize,
    /// `+1` or `−1`.
    pub sign: f64,
    /// `(body, input, selector)` for G and S rows; `None` for T rows.
    pub selector: Option<(usize, usize, Selector)>,
    /// The factors after the selector, from the root side down to the tip.
    pub factors: Vec<Factor>,
}

/// One block row of `U_all`.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockRow {
    /// T, G or S.
    pub kind: RowKind,
    /// The body (component index) of a G or S row.
    pub body: Option<usize>,
    /// Names of the rows (`Y Θ M Q` for T, the shared entries for G, `M` for S).
    pub entries: Vec<&'static str>,
    /// For G rows: `(reference input, further input)`.
    pub pair: Option<(usize, usize)>,
    /// The blocks, in column order of the tips.
    pub terms: Vec<Term>,
}

impl BlockRow {
    /// Number of scalar rows.
    pub fn height(&self) -> usize {
        self.entries.len()
    }
}

/// The overall transfer equation of one part.
#[derive(Debug, Clone, PartialEq)]
pub struct PartEquations {
    /// Block rows: the T row, then G rows, then S rows (bodies in the part's row order).
    pub rows: Vec<BlockRow>,
    /// For each tip boundary (index = boundary), its path from the root: `(component, input)`.
    pub paths: Vec<Vec<Factor>>,
}

/// Compiles the block rows of every part and checks that the counts balance.
///
/// # Errors
/// [`CompileError::BodyBalance`] naming a body whose blocks give the wrong number of relations,
/// [`CompileError::NotSquare`] naming the part if equations and unknowns differ.
pub fn compile_rows(analysis: &Analysis) -> Result<Vec<PartEquations>, CompileError> {
    analysis
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| compile_part(i, p))
        .collect()
}

fn compile_part(index: usize, part: &Part) -> Result<PartEquations, CompileError> {
    let mut paths = vec![Vec::new(); part.boundaries.len()];
    for b in part.tips() {
        let mut c = part.boundaries[b].component;
        let mut k = part.components[c]
            .inputs
            .iter()
            .position(|u| *u == Upstream::Boundary(b))
            .expect("a tip feeds its component");
        let mut path = Vec::new();
        loop {
            path.push(Factor { component: c, input: k });
            match part.components[c].output {
                Downstream::Root => break,
                Downstream::Component { id, input } => {
                    c = id;
                    k = input;
                }
            }
        }
        path.reverse();
        paths[b] = path;
    }
    // Tips under input k of body j, with the factors below it.
    let below = |j: usize, k: usize| -> Vec<(usize, Vec<Factor>)> {
        part.tips()
            .filter_map(|b| {
                let p = &paths[b];
                p.iter()
                    .position(|f| f.component == j && f.input == k)
                    .map(|i| (b, p[i + 1..].to_vec()))
            })
            .collect()
    };
    let mut rows = vec![BlockRow {
        kind: RowKind::Transfer,
        body: None,
        entries: vec!["Y", "Θ", "M", "Q"],
        pair: None,
        terms: part
            .tips()
            .map(|b| Term {
                boundary: b,
                sign: 1.0,
                selector: None,
                factors: paths[b].clone(),
            })
            .collect(),
    }];
    let mut s_rows = Vec::new();
    for &j in &part.bodies {
        let ComponentKind::Body { body, .. } = &part.components[j].kind else {
            continue;
        };
        let ge = body.geometric_equations();
        let se = body.supplementary_equations();
        // Local balance: port entries minus the junction's physical unknowns.
        let ports: Vec<Port> = std::iter::once(body.output())
            .chain(body.inputs().iter().copied())
            .collect();
        let n_beam = ports.iter().filter(|p| matches!(p, Port::Beam(_))).count();
        let n_spring = ports.len() - n_beam;
        // Every port's Y and every beam port's Θ equal the junction's (ports − 1 and
        // beam ports − 1 relations), one force balance and, with a beam port, one moment
        // balance: 2·(beam ports) + (spring ports).
        let relations = 2 * n_beam + n_spring;
        let equations = body.output().dim() + ge.iter().map(|g| g.entries.len()).sum::<usize>() + se.len();
        if equations != relations {
            return Err(CompileError::BodyBalance {
                component: part.components[j].label.clone(),
                equations,
                relations,
            });
        }
        for g in ge {
            let mut terms = Vec::new();
            for (k, sign, h) in [(g.reference, -1.0, g.h_reference), (g.input, 1.0, g.h_input)] {
                for (b, factors) in below(j, k) {
                    terms.push(Term {
                        boundary: b,
                        sign,
                        selector: Some((j, k, Selector::H(h))),
                        factors,
                    });
                }
            }
            terms.sort_by_key(|t| t.boundary);
            rows.push(BlockRow {
                kind: RowKind::Geometric,
                body: Some(j),
                entries: g.entries.clone(),
                pair: Some((g.reference, g.input)),
                terms,
            });
        }
        for s in se {
            let mut terms = Vec::new();
            for (k, sign, e) in s.terms {
                for (b, factors) in below(j, k) {
                    terms.push(Term {
                        boundary: b,
                        sign,
                        selector: Some((j, k, Selector::E(e))),
                        factors,
                    });
                }
            }
            terms.sort_by_key(|t| t.boundary);
            s_rows.push(BlockRow {
                kind: RowKind::Supplementary,
                body: Some(j),
                entries: vec![s.entry],
                pair: None,
                terms,
            });
        }
    }
    rows.extend(s_rows);
    let equations: usize = rows.iter().map(|r| r.height()).sum();
    let unknowns = part.unknowns();
    if equations != unknowns {
        return Err(CompileError::NotSquare {
            part: index + 1,
            root: part.root().label.clone(),
            equations,
            unknowns,
        });
    }
    Ok(PartEquations { rows, paths })
}

/// Sizes of `U_all`: before the cut relations, after them (Eq. 12) and after the boundary
/// conditions (the solver's square matrix).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// Scalar rows.
    pub rows: usize,
    /// Columns of `Z_all` with every boundary (Eq. 10).
    pub columns: usize,
    /// Columns after the cut relations (Eq. 12).
    pub columns_after_cuts: usize,
    /// Unknowns after the boundary conditions.
    pub unknowns: usize,
}

impl std::fmt::Display for Sizes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "U_all: {}x{} -> {}x{} -> {}x{}",
            self.rows, self.columns, self.rows, self.columns_after_cuts, self.rows, self.unknowns
        )
    }
}

/// Sizes of a part's `U_all`.
pub fn sizes(part: &Part, eq: &PartEquations) -> Sizes {
    let columns: usize = part.boundaries.iter().map(|b| b.dim()).sum();
    Sizes {
        rows: eq.rows.iter().map(|r| r.height()).sum(),
        columns,
        columns_after_cuts: columns - 2 * part.cuts.len(),
        unknowns: part.unknowns(),
    }
}
