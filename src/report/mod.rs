//! Presentation: everything the command line, the examples and the Python bindings print or
//! write, apart from the computation behind it.
//!
//! - [`text`]: the spectrum table, completeness lines, modal summary, stability warnings and
//!   [`fmt_sig`](text::fmt_sig);
//! - [`csv`]: the spectrum and mode shapes as CSV; [`records`]: the JSON documents;
//! - [`svg`]: the SVG writer the figures share; [`chart`]: the x–y chart; [`mode_figure`]: the
//!   mode-shape figure; [`det`]: the `|Δ(ω)|` scan as CSV or chart; [`mac`]: the MAC matrix
//!   as CSV or heat map.
//!
//! The figures are written by our own SVG writer rather than a plotting crate: the mode figure
//! (beams at slots, supports, springs drawn as zigzags) is no chart, and the figures' tests
//! read the documents' structure (classes, titles, element counts) that the writer keeps
//! stable. [`crate::output`] and [`crate::svg`] gather these modules under the paths the
//! tests, examples and Python bindings use.

pub mod chart;
pub mod csv;
pub mod det;
pub mod mac;
pub mod mode_figure;
pub mod records;
pub mod svg;
pub mod text;
