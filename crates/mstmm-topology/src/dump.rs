//! A readable dump of an analysed topology, and a machine-readable summary.

use crate::analysis::{fmt_x, Analysis, BoundaryKind, ComponentKind, Downstream, Part, PortRef, Upstream};
use crate::model::{BeamEnd, SpringEnd};
use mstmm_elements::{Direction, PointElement};
use serde::Serialize;
use std::fmt::{self, Write};

/// Machine-readable summary of an analysis (`mstmm topology --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TopologySummary {
    /// Root boundary of the first part, e.g. `Z_{core.start}`.
    pub root: String,
    /// Independent loops.
    pub loops: usize,
    /// Virtual cuts, `Z_{body side} = C Z_{spring side}`.
    pub cuts: Vec<String>,
    /// Boundary state vectors after cutting.
    pub boundaries: usize,
    /// Unknown boundary entries after boundary conditions and cut relations.
    pub unknowns: usize,
    /// Per connected part.
    pub parts: Vec<PartSummary>,
}

/// Summary of one connected part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartSummary {
    /// Beam names.
    pub beams: Vec<String>,
    /// Root boundary.
    pub root: String,
    /// Independent loops.
    pub loops: usize,
    /// Cuts.
    pub cuts: Vec<String>,
    /// Boundaries after cutting.
    pub boundaries: usize,
    /// Unknowns.
    pub unknowns: usize,
    /// Components.
    pub components: usize,
}

impl Analysis {
    /// The summary printed by `mstmm topology --json`.
    pub fn summary(&self) -> TopologySummary {
        let parts: Vec<PartSummary> = self
            .parts
            .iter()
            .map(|p| PartSummary {
                beams: p.beams.iter().map(|&b| self.model.beams[b].name.clone()).collect(),
                root: format!("Z_{{{}}}", p.root().label),
                loops: p.loops,
                cuts: cut_lines(p),
                boundaries: p.boundaries.len(),
                unknowns: p.unknowns(),
                components: p.components.len(),
            })
            .collect();
        TopologySummary {
            root: parts.first().map(|p| p.root.clone()).unwrap_or_default(),
            loops: self.loops(),
            cuts: parts.iter().flat_map(|p| p.cuts.clone()).collect(),
            boundaries: self.boundaries(),
            unknowns: self.unknowns(),
            parts,
        }
    }
}

fn cut_lines(p: &Part) -> Vec<String> {
    p.cuts
        .iter()
        .map(|c| {
            format!(
                "Z_{{{}}} = C Z_{{{}}}",
                p.boundaries[c.body_boundary].label, p.boundaries[c.spring_boundary].label
            )
        })
        .collect()
}

fn dir(d: Direction) -> &'static str {
    match d {
        Direction::Along => "along x",
        Direction::Against => "against x",
    }
}

impl fmt::Display for Analysis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.model;
        writeln!(f, "model: {}", m.spec.name)?;
        writeln!(
            f,
            "parts: {} (each part is analysed on its own; the spectra are merged)",
            self.parts.len()
        )?;
        writeln!(
            f,
            "loops: {}, boundaries: {}, unknowns: {}",
            self.loops(),
            self.boundaries(),
            self.unknowns()
        )?;
        for (pi, p) in self.parts.iter().enumerate() {
            let beams: Vec<&str> = p.beams.iter().map(|&b| m.beams[b].name.as_str()).collect();
            writeln!(f, "\npart {}: beams {}", pi + 1, beams.join(", "))?;
            writeln!(
                f,
                "  loops: {}, cuts: {}, boundaries: {}, unknowns: {}",
                p.loops,
                p.cuts.len(),
                p.boundaries.len(),
                p.unknowns()
            )?;
            writeln!(
                f,
                "  components (depth-first from the root; output <- inputs, dominant first):"
            )?;
            for c in &p.components {
                let out = match c.output {
                    Downstream::Root => format!("Z_{{{}}}", p.root().label),
                    Downstream::Component { id, input } => format!("{} I{}", p.components[id].label, input + 1),
                };
                let ins: Vec<String> = c
                    .inputs
                    .iter()
                    .map(|i| match i {
                        Upstream::Component(k) => p.components[*k].label.clone(),
                        Upstream::Boundary(b) => format!("Z_{{{}}}", p.boundaries[*b].label),
                    })
                    .collect();
                let mut what = String::new();
                match &c.kind {
                    ComponentKind::Piece {
                        beam,
                        x0,
                        x1,
                        segments,
                        direction,
                    } => {
                        write!(
                            what,
                            "beam piece {} [{}, {}] m, {} segment(s), {}",
                            m.beams[*beam].name,
                            fmt_x(*x0),
                            fmt_x(*x1),
                            segments.len(),
                            dir(*direction)
                        )?;
                        let timoshenko = segments.iter().filter(|s| !s.is_euler_bernoulli()).count();
                        if timoshenko > 0 {
                            write!(what, ", {timoshenko} Timoshenko")?;
                        }
                    }
                    ComponentKind::Spring {
                        spring,
                        element,
                        input_end,
                    } => {
                        write!(
                            what,
                            "spring {}, K = {}, input end {}",
                            m.springs[*spring].name,
                            element.stiffness(),
                            if *input_end == SpringEnd::A { "a" } else { "b" }
                        )?;
                        let d = element.damping();
                        if d.loss_factor != 0.0 {
                            write!(what, ", loss factor η = {}", d.loss_factor)?;
                        }
                        if d.coefficient != 0.0 {
                            write!(what, ", dashpot c = {} N·s/m", d.coefficient)?;
                        }
                    }
                    ComponentKind::Point {
                        beam,
                        x,
                        direction,
                        item,
                        ..
                    } => {
                        write!(
                            what,
                            "point element {} on {} at {} m, {}",
                            m.points[*item].name,
                            m.beams[*beam].name,
                            fmt_x(*x),
                            dir(*direction)
                        )?;
                        if let Some(rb) = m.rigid_bodies.iter().find(|r| r.item == *item) {
                            write!(
                                what,
                                ", rigid body m = {} kg, J = {} kg·m² about its centre of mass at {} m from the mount",
                                rb.mass,
                                rb.inertia,
                                fmt_x(rb.centre_offset)
                            )?;
                        } else if let PointElement::GroundSpring { arm, .. } = m.points[*item].element {
                            if arm != 0.0 {
                                write!(what, ", at a rigid body's point, arm {} m", fmt_x(arm))?;
                            }
                        } else if let PointElement::DampedGroundSpring {
                            stiffness,
                            damping,
                            arm,
                        } = m.points[*item].element
                        {
                            write!(what, ", to ground: K = {stiffness}")?;
                            if damping.loss_factor != 0.0 {
                                write!(what, ", loss factor η = {}", damping.loss_factor)?;
                            }
                            if damping.coefficient != 0.0 {
                                write!(what, ", dashpot c = {} N·s/m", damping.coefficient)?;
                            }
                            if arm != 0.0 {
                                write!(what, ", at a rigid body's point, arm {} m", fmt_x(arm))?;
                            }
                        }
                    }
                    ComponentKind::Body {
                        beam,
                        x,
                        output_port,
                        input_ports,
                        body,
                    } => {
                        // A spring port at a rigid body's point shows its arm.
                        let port = |p: &PortRef, arm: f64| {
                            if arm == 0.0 {
                                format!("{p:?}")
                            } else {
                                format!("{p:?} arm {}", fmt_x(arm))
                            }
                        };
                        let ports: Vec<String> = input_ports
                            .iter()
                            .enumerate()
                            .map(|(k, p)| port(p, body.arm(k)))
                            .collect();
                        write!(
                            what,
                            "dummy body on {} at {} m, output port {}, input ports [{}]",
                            m.beams[*beam].name,
                            fmt_x(*x),
                            port(output_port, body.output_arm()),
                            ports.join(", ")
                        )?;
                    }
                }
                writeln!(f, "    {:<22} {}", c.label, what)?;
                writeln!(f, "    {:<22}   -> {} <- [{}]", "", out, ins.join(", "))?;
            }
            writeln!(f, "  boundaries (root first, then tips in column order):")?;
            for (i, b) in p.boundaries.iter().enumerate() {
                let role = if i == 0 { "root" } else { "tip " };
                let what = match b.kind {
                    BoundaryKind::BeamEnd { beam, end, condition } => format!(
                        "{} {}, {}",
                        m.beams[beam].name,
                        if end == BeamEnd::Start { "start" } else { "end" },
                        condition.name()
                    ),
                    BoundaryKind::CutBody { cut } => format!("cut {}, body side", cut + 1),
                    BoundaryKind::CutSpring { cut } => format!("cut {}, spring side", cut + 1),
                };
                let names: &[&str] = if b.dim() == 4 {
                    &["Y", "Θ", "M", "Q"]
                } else {
                    &["Y", "Q"]
                };
                let unknown: Vec<&str> = if matches!(b.kind, BoundaryKind::CutBody { .. }) {
                    vec![]
                } else {
                    names
                        .iter()
                        .zip(b.known_zero())
                        .filter(|(_, k)| !k)
                        .map(|(n, _)| *n)
                        .collect()
                };
                writeln!(
                    f,
                    "    {role} Z_{{{}}} ({}): {}; unknown [{}]",
                    b.label,
                    b.dim(),
                    what,
                    unknown.join(", ")
                )?;
            }
            if !p.cuts.is_empty() {
                writeln!(f, "  cuts (C = diag(1, -1)):")?;
                for (c, line) in p.cuts.iter().zip(cut_lines(p)) {
                    writeln!(
                        f,
                        "    {}  (spring {} cut at end {} from body {})",
                        line,
                        m.springs[c.spring].name,
                        if c.end == SpringEnd::A { "a" } else { "b" },
                        p.components[c.body].label
                    )?;
                }
            }
        }
        Ok(())
    }
}
