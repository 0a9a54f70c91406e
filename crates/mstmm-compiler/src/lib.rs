//! # mstmm-compiler
//!
//! The equation compiler of MSTMM: from an analysed tree ([`mstmm_topology::Analysis`]) it
//! emits the overall transfer equation as the seed does in its Sect. 2.4 — the transfer
//! equations (`T` blocks, Eq. 7), the geometric equations of the dummy bodies (`G` blocks,
//! Eq. 8), the supplementary equations (`S` blocks, Eq. 9), the cut relations (Eq. 11) and the
//! assembled `U_all` (Eqs. 10 and 12) — as readable text or LaTeX, and as numbers at any `ω`
//! through a fast [`Evaluator`].
//!
//! ```
//! use mstmm_compiler::{compile, Flavour, Stage};
//! use mstmm_topology::{analyse, AnalysisOptions, Model};
//!
//! // A free-free beam on one spring to a pinned-pinned beam: a tree (no loop).
//! let json = r#"{"beams": [
//!   {"name": "a", "start": "free", "end": "free", "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 5.0}]},
//!   {"name": "b", "start": "pinned", "end": "pinned", "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 5.0}]}],
//!  "springs": [{"name": "k", "stiffness": 1.0e5, "a": {"beam": "a", "x": 1.0}, "b": {"beam": "b", "x": 1.0}}]}"#;
//! let analysis = analyse(Model::from_json(json)?, &AnalysisOptions::default())?;
//! let compiled = compile(&analysis)?;
//! let part = &compiled.parts[0];
//! assert_eq!(part.sizes.to_string(), "U_all: 8x16 -> 8x16 -> 8x8");
//! assert!(compiled.dump(Flavour::Text).contains("T_{b(1,2)-a(0,1)}"));
//! // The reduced matrix is square and real at a real ω.
//! let mut eval = part.evaluator::<f64>();
//! let u = eval.evaluate(10.0_f64.powi(2), Stage::Reduced);
//! assert_eq!((u.nrows(), u.ncols()), (8, 8));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dump;
mod error;
mod eval;
mod stacked;
mod symbolic;

pub use dump::{dump_part, latex_text, state_lines, Flavour};
pub use error::CompileError;
pub use eval::{Evaluator, Stage};
pub use stacked::{PieceNode, StackedEvaluator, MAX_SUB_PIECES, SUB_PIECE_GROWTH};
pub use symbolic::{compile_rows, sizes, BlockRow, Factor, PartEquations, RowKind, Selector, Sizes, Term};

use mstmm_elements::Scalar;
use mstmm_topology::{Analysis, Part};

/// The compiled overall transfer equations of every part of a model.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// Per connected part.
    pub parts: Vec<CompiledPart>,
}

/// One part's topology, block rows and sizes.
#[derive(Debug, Clone)]
pub struct CompiledPart {
    /// The analysed part.
    pub part: Part,
    /// Its block rows.
    pub equations: PartEquations,
    /// Sizes of its `U_all`.
    pub sizes: Sizes,
}

impl CompiledPart {
    /// A numeric evaluator over scalar `T` (`f64`, or `Complex<f64>` for complex `ω²`).
    pub fn evaluator<T: Scalar>(&self) -> Evaluator<T> {
        Evaluator::new(&self.part, &self.equations)
    }

    /// The stacked (uncondensed) evaluator over scalar `T`, with sub-pieces sized for
    /// frequencies up to `omega_design`: the same determinant up to the sign `(−1)^n_conn`,
    /// full precision at high frequency, a larger matrix.
    pub fn stacked_evaluator<T: Scalar>(&self, omega_design: f64) -> StackedEvaluator<T> {
        self.stacked_evaluator_using(omega_design, &Evaluator::<f64>::new(&self.part, &self.equations))
    }

    /// [`stacked_evaluator`](Self::stacked_evaluator) with the reduced column map of
    /// `condensed`, an evaluator of this part (so that a caller holding one does not build
    /// another for its map).
    pub fn stacked_evaluator_using<T: Scalar, C: Scalar>(
        &self,
        omega_design: f64,
        condensed: &Evaluator<C>,
    ) -> StackedEvaluator<T> {
        self.stacked_evaluator_with_growth(omega_design, SUB_PIECE_GROWTH, condensed)
    }

    /// [`stacked_evaluator_using`](Self::stacked_evaluator_using) with sub-pieces of growth at
    /// most `sub_piece_growth` ([`StackedEvaluator::with_growth`]).
    pub fn stacked_evaluator_with_growth<T: Scalar, C: Scalar>(
        &self,
        omega_design: f64,
        sub_piece_growth: f64,
        condensed: &Evaluator<C>,
    ) -> StackedEvaluator<T> {
        StackedEvaluator::with_growth(&self.part, &self.equations, omega_design, sub_piece_growth, |b, e| {
            condensed.column_of(Stage::Reduced, b, e)
        })
    }
}

/// Compiles every part of `analysis`.
///
/// # Errors
/// [`CompileError`] naming the body or part whose equations do not balance.
pub fn compile(analysis: &Analysis) -> Result<Compiled, CompileError> {
    let rows = compile_rows(analysis)?;
    Ok(Compiled {
        parts: analysis
            .parts
            .iter()
            .zip(rows)
            .map(|(p, equations)| CompiledPart {
                sizes: sizes(p, &equations),
                part: p.clone(),
                equations,
            })
            .collect(),
    })
}

impl Compiled {
    /// The dump of every part (text in the seed's notation, or LaTeX).
    pub fn dump(&self, flavour: Flavour) -> String {
        let mut out = String::new();
        for (i, p) in self.parts.iter().enumerate() {
            if self.parts.len() > 1 {
                out.push_str(&format!(
                    "{} part {}\n",
                    if flavour == Flavour::Latex { "%" } else { "#" },
                    i + 1
                ));
            }
            out.push_str(&dump_part(&p.part, &p.equations, flavour));
        }
        out
    }
}
