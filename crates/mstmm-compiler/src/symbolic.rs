//! Symbolic block rows of `U_all` (the seed's Eqs. 7–12) and their text and LaTeX dumps.

use crate::error::CompileError;
use mstmm_elements::{Block, Port, ShearEntry};
use mstmm_topology::{Analysis, BoundaryKind, ComponentKind, Downstream, Part, Upstream};
use std::fmt::Write;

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

// ---------------------------------------------------------------------------------------------
// Dumps.

/// Output flavour of a dump.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flavour {
    /// Plain text in the seed's notation.
    Text,
    /// LaTeX (amsmath).
    Latex,
}

struct Names<'a> {
    part: &'a Part,
    flavour: Flavour,
}

/// `s` escaped for LaTeX text mode: every character special to TeX (`\ { } # $ % & _ ^ ~`)
/// by its command, so that any item name typesets as written.
pub fn latex_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '{' | '}' | '#' | '$' | '%' | '&' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\textasciicircum{}"),
            '~' => out.push_str("\\textasciitilde{}"),
            _ => out.push(c),
        }
    }
    out
}

impl Names<'_> {
    fn label(&self, s: &str) -> String {
        match self.flavour {
            Flavour::Text => s.to_string(),
            Flavour::Latex => {
                if s.chars().all(|c| c.is_ascii_digit() || c == ',') {
                    s.to_string()
                } else {
                    format!("\\text{{{}}}", latex_text(s))
                }
            }
        }
    }
    fn bold(&self, s: &str) -> String {
        match self.flavour {
            Flavour::Text => s.to_string(),
            Flavour::Latex => format!("\\mathbf{{{s}}}"),
        }
    }
    fn input(&self, k: usize) -> String {
        match self.flavour {
            Flavour::Text => format!("I{}", k + 1),
            Flavour::Latex => format!("I_{{{}}}", k + 1),
        }
    }
    fn comp(&self, c: usize) -> String {
        self.label(&self.part.components[c].label)
    }
    fn factor(&self, f: &Factor) -> String {
        let u = self.bold("U");
        match self.part.components[f.component].kind {
            ComponentKind::Body { .. } => format!("{u}_{{{},{}}}", self.comp(f.component), self.input(f.input)),
            _ => {
                let l = self.comp(f.component);
                if self.flavour == Flavour::Text {
                    format!("{u}_{l}")
                } else {
                    format!("{u}_{{{l}}}")
                }
            }
        }
    }
    fn z(&self, b: usize) -> String {
        format!("{}_{{{}}}", self.bold("Z"), self.label(&self.part.boundaries[b].label))
    }
    /// The component a tip's block is named after (the seed's `j` in `T_{j-1}`).
    fn tip(&self, b: usize) -> String {
        self.comp(self.part.boundaries[b].component)
    }
    fn block_name(&self, row: &BlockRow, t: &Term) -> String {
        let root = self.comp(0);
        match row.kind {
            RowKind::Transfer => format!("{}_{{{}-{}}}", self.bold("T"), self.tip(t.boundary), root),
            RowKind::Geometric => {
                format!(
                    "{}_{{{}-{}}}",
                    self.bold("G"),
                    self.tip(t.boundary),
                    self.comp(row.body.unwrap_or(0))
                )
            }
            RowKind::Supplementary => {
                format!(
                    "{}_{{{}-{}}}",
                    self.bold("S"),
                    self.tip(t.boundary),
                    self.comp(row.body.unwrap_or(0))
                )
            }
        }
    }
    fn product(&self, t: &Term) -> String {
        let mut parts = Vec::new();
        if let Some((j, k, sel)) = &t.selector {
            let letter = match sel {
                Selector::H(_) => "H",
                Selector::E(_) => "E",
            };
            parts.push(format!(
                "{}_{{{},{}}}",
                self.bold(letter),
                self.comp(*j),
                self.input(*k)
            ));
        }
        parts.extend(t.factors.iter().map(|f| self.factor(f)));
        let sign = if t.sign < 0.0 { "-" } else { "" };
        if parts.is_empty() {
            // A T row whose tip is the root component's own input with no factor cannot occur
            // (the root component is always a factor); keep a readable fallback.
            format!("{sign}{}", self.bold("I"))
        } else {
            format!(
                "{sign}{}",
                parts.join(if self.flavour == Flavour::Text { " " } else { "" })
            )
        }
    }
}

/// Which state vector the blocks of `part` use (per group of beam pieces: `Q` under the seed's
/// axial model, `V` otherwise), and the follower forces inside pieces.
pub fn state_lines(part: &Part) -> Vec<String> {
    let mut groups: Vec<(ShearEntry, Vec<&str>)> = Vec::new();
    for c in &part.components {
        if let ComponentKind::Piece { segments, .. } = &c.kind {
            let e = segments.first().map_or(ShearEntry::Q, |s| s.shear_entry());
            match groups.iter_mut().find(|g| g.0 == e) {
                Some(g) => g.1.push(&c.label),
                None => groups.push((e, vec![&c.label])),
            }
        }
    }
    let meaning = |e: ShearEntry| match e {
        ShearEntry::Q => "Q = EI·Y''' continuous: the seed's axial model",
        ShearEntry::V => "V = EI·Y''' − S·Y' continuous: axial model inertial or dead",
    };
    let mut lines: Vec<String> = if groups.len() == 1 {
        let e = groups[0].0;
        vec![format!(
            "beam states: Z = [Y, Θ, M, {}] on every beam piece ({})",
            e.name(),
            meaning(e)
        )]
    } else {
        groups
            .iter()
            .map(|(e, labels)| {
                format!(
                    "beam states: Z = [Y, Θ, M, {}] on {} ({})",
                    e.name(),
                    labels.join(", "),
                    meaning(*e)
                )
            })
            .collect()
    };
    for f in &part.followers {
        lines.push(format!(
            "follower thrust T = {} N at x = {} of {}: U_{} includes F = I + T·e4·e2^T there",
            f.thrust,
            mstmm_topology::fmt_x(f.x),
            part.components[f.component].label,
            part.components[f.component].label
        ));
    }
    lines
}

/// Writes the dump of one part's equations.
pub fn dump_part(part: &Part, eq: &PartEquations, flavour: Flavour) -> String {
    let n = Names { part, flavour };
    let mut out = String::new();
    let s = sizes(part, eq);
    let (open, close, eqsign) = match flavour {
        Flavour::Text => ("", "", " = "),
        Flavour::Latex => ("$$", "$$", " = "),
    };
    let _ = writeln!(
        out,
        "{}",
        match flavour {
            Flavour::Text => s.to_string(),
            Flavour::Latex => format!(
                "$$\\mathbf{{U}}_\\text{{all}}: {}\\times{} \\to {}\\times{} \\to {}\\times{}$$",
                s.rows, s.columns, s.rows, s.columns_after_cuts, s.rows, s.unknowns
            ),
        }
    );
    let mut columns: Vec<usize> = part.tips().collect();
    columns.push(0);
    let zs: Vec<String> = columns.iter().map(|&b| n.z(b)).collect();
    let _ = writeln!(out, "{open}{}_{{all}}{eqsign}[{}]^T{close}", n.bold("Z"), zs.join(", "));
    let comment = if flavour == Flavour::Latex { "% " } else { "# " };
    for line in state_lines(part) {
        let _ = writeln!(out, "{comment}{line}");
    }
    for row in &eq.rows {
        let title = match row.kind {
            RowKind::Transfer => "transfer equations (T), Eq. (7)".to_string(),
            RowKind::Geometric => {
                let (a, r) = row.pair.unwrap_or((0, 0));
                format!(
                    "geometric equations (G), Eq. (8), body {}: {} of {} = {} of {}",
                    part.components[row.body.unwrap_or(0)].label,
                    row.entries.join(", "),
                    n.input(r).replace(['{', '}', '_'], ""),
                    row.entries.join(", "),
                    n.input(a).replace(['{', '}', '_'], "")
                )
            }
            RowKind::Supplementary => format!(
                "supplementary equation (S), Eq. (9), body {}: balance of {}",
                part.components[row.body.unwrap_or(0)].label,
                row.entries.join(", ")
            ),
        };
        let _ = writeln!(
            out,
            "\n{}{}",
            if flavour == Flavour::Latex { "% " } else { "# " },
            title
        );
        let lhs: Vec<String> = row
            .terms
            .iter()
            .map(|t| format!("{} {}", n.block_name(row, t), n.z(t.boundary)))
            .collect();
        match row.kind {
            RowKind::Transfer => {
                let _ = writeln!(out, "{open}{}{eqsign}{}{close}", n.z(0), lhs.join(" + "));
            }
            _ => {
                let _ = writeln!(out, "{open}{} = 0{close}", lhs.join(" + "));
            }
        }
        for t in &row.terms {
            let _ = writeln!(out, "{open}{}{eqsign}{}{close}", n.block_name(row, t), n.product(t));
        }
    }
    if !part.cuts.is_empty() {
        let _ = writeln!(
            out,
            "\n{}cut relations, Eq. (11)",
            if flavour == Flavour::Latex { "% " } else { "# " }
        );
        for c in &part.cuts {
            let _ = writeln!(
                out,
                "{open}{} = {} {}{close}",
                n.z(c.body_boundary),
                n.bold("C"),
                n.z(c.spring_boundary)
            );
        }
        let _ = writeln!(
            out,
            "{open}{} = {}{close}",
            n.bold("C"),
            if flavour == Flavour::Text {
                "diag(1, -1)"
            } else {
                "\\operatorname{diag}(1, -1)"
            }
        );
    }
    // Block layout before (Eq. 10) and after (Eq. 12) the cut relations.
    for after_cuts in [false, true] {
        let _ = writeln!(
            out,
            "\n{}block layout of U_all {}",
            if flavour == Flavour::Latex { "% " } else { "# " },
            if after_cuts {
                "after the cut relations, Eq. (12)"
            } else {
                "before the cut relations, Eq. (10)"
            }
        );
        let cols: Vec<usize> = columns
            .iter()
            .copied()
            .filter(|&b| !(after_cuts && matches!(part.boundaries[b].kind, BoundaryKind::CutBody { .. })))
            .collect();
        let header: Vec<String> = cols.iter().map(|&b| n.z(b)).collect();
        if flavour == Flavour::Text {
            let _ = writeln!(out, "columns: {}", header.join(" | "));
        }
        let mut lines = Vec::new();
        for row in &eq.rows {
            let cells: Vec<String> = cols
                .iter()
                .map(|&b| {
                    if b == 0 {
                        return if row.kind == RowKind::Transfer {
                            format!("-{}", n.bold("I"))
                        } else {
                            "0".into()
                        };
                    }
                    let mut parts: Vec<String> = Vec::new();
                    let mut add = |bb: usize, suffix: &str| {
                        if let Some(t) = row.terms.iter().find(|t| t.boundary == bb) {
                            parts.push(format!("{}{}", n.block_name(row, t), suffix));
                        }
                    };
                    if after_cuts {
                        if let BoundaryKind::CutSpring { cut } = part.boundaries[b].kind {
                            let body_side = part.cuts[cut].body_boundary;
                            add(body_side, &format!(" {}", n.bold("C")));
                        }
                    }
                    add(b, "");
                    if parts.is_empty() {
                        "0".into()
                    } else {
                        parts.join(" + ")
                    }
                })
                .collect();
            lines.push(cells);
        }
        match flavour {
            Flavour::Text => {
                for cells in lines {
                    let _ = writeln!(out, "[ {} ]", cells.join(" | "));
                }
            }
            Flavour::Latex => {
                let _ = writeln!(out, "$$\\begin{{bmatrix}}");
                for cells in lines {
                    let _ = writeln!(out, "{} \\\\", cells.join(" & "));
                }
                let _ = writeln!(out, "\\end{{bmatrix}}$$");
            }
        }
    }
    out
}
