//! Text and LaTeX dumps of the symbolic block rows (`mstmm equations`): every row in the
//! seed's notation, the states, the cut relations and the sizes of `U_all`.

use crate::symbolic::{sizes, BlockRow, Factor, PartEquations, RowKind, Selector, Term};
use mstmm_elements::{PointElement, ShearEntry};
use mstmm_topology::{BoundaryKind, ComponentKind, Part};
use std::fmt::Write;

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
    // Timoshenko pieces (theory §2.7): their Θ is the section rotation ψ.
    let timoshenko: Vec<&str> = part
        .components
        .iter()
        .filter(|c| matches!(&c.kind, ComponentKind::Piece { segments, .. } if segments.iter().any(|s| !s.is_euler_bernoulli())))
        .map(|c| c.label.as_str())
        .collect();
    if !timoshenko.is_empty() {
        lines.push(format!(
            "Timoshenko segments (shear stiffness, rotary inertia) in {}: their Θ is the section rotation ψ, Y' = ψ + γ",
            timoshenko.join(", ")
        ));
    }
    for f in &part.followers {
        lines.push(format!(
            "follower thrust T = {} N at x = {} of {}: U_{} includes F = I + T·e4·e2^T there",
            f.thrust,
            mstmm_topology::fmt_x(f.x),
            part.components[f.component].label,
            part.components[f.component].label
        ));
    }
    lines.extend(rigid_body_lines(part));
    lines
}

/// The components of rigid bodies with offsets (`docs/theory.md` §4.1): the inertia of a body
/// whose centre of mass is off its mount, ground springs at a body's point, and dummy bodies
/// whose spring ports sit at arms.
fn rigid_body_lines(part: &Part) -> Vec<String> {
    let x = mstmm_topology::fmt_x;
    let mut lines = Vec::new();
    for c in &part.components {
        match &c.kind {
            ComponentKind::Point {
                element:
                    PointElement::LumpedMass {
                        mass,
                        rotary_inertia,
                        offset,
                    },
                ..
            } if *offset != 0.0 => lines.push(format!(
                "rigid body {}: m = {mass} kg, J = {rotary_inertia} kg·m² at its centre of mass c = {} m from the mount: \
                 U_{} = I ± N, N = ω²·[[−m·c, −(J + m·c²)], [m, m·c]] in rows M, Q and columns Y, Θ",
                c.label,
                x(*offset),
                c.label
            )),
            ComponentKind::Point {
                element: PointElement::GroundSpring { stiffness, arm },
                ..
            } if *arm != 0.0 => lines.push(format!(
                "ground spring {} at a rigid body's point, arm a = {} m: U_{} = I ± N, N = K·[[a, a²], [−1, −a]] in rows M, Q and \
                 columns Y, Θ (K = {stiffness} N/m)",
                c.label,
                x(*arm),
                c.label
            )),
            ComponentKind::Point {
                element: PointElement::DampedGroundSpring { stiffness, damping, arm },
                ..
            } => lines.push(format!(
                "damped ground spring {}: U_{} = I ± N, N = K(ω)·[[a, a²], [−1, −a]] in rows M, Q and columns Y, Θ with the dynamic \
                 stiffness K(ω) = K·(1 + iη·sgn Re ω) + iωc (K = {stiffness} N/m, η = {}, c = {} N·s/m, a = {} m)",
                c.label,
                c.label,
                damping.loss_factor,
                damping.coefficient,
                x(*arm)
            )),
            ComponentKind::Spring { element, .. } if element.is_damped() => lines.push(format!(
                "damped spring {}: U_{} = [[1, −1/K(ω)], [0, 1]] (Eq. 5) with the dynamic stiffness K(ω) = K·(1 + iη·sgn Re ω) + iωc \
                 (K = {} N/m, η = {}, c = {} N·s/m)",
                c.label,
                c.label,
                element.stiffness(),
                element.damping().loss_factor,
                element.damping().coefficient
            )),
            ComponentKind::Body {
                body,
                output_port,
                input_ports,
                ..
            } if body.has_arms() => {
                let mut ports = Vec::new();
                if body.output_arm() != 0.0 {
                    ports.push(format!("{output_port:?} (output) a = {}", x(body.output_arm())));
                }
                for (k, p) in input_ports.iter().enumerate() {
                    if body.arm(k) != 0.0 {
                        ports.push(format!("{p:?} (I{}) a = {}", k + 1, x(body.arm(k))));
                    }
                }
                lines.push(format!(
                    "body {}: spring ports at a rigid body's points, {}: Y_spring = Y + a·Θ and the spring force q adds \
                     the couple a·q (U, H and E blocks carry the arm terms)",
                    c.label,
                    ports.join(", ")
                ));
            }
            _ => {}
        }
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
