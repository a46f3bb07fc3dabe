//! Reference paths (docs/scenario-file.md §2–3): a path gives the flat outputs ξr(t) and ψr(t)
//! with their analytic derivatives, ξr to its fourth ([`Reference`]).
//!
//! - [`circle::Circle`]: the paper's parametric circle (paper §6, first simulation);
//! - [`pieces::Pieces`]: a sequence of `hold`, `line`, `arc`, `step` and `smooth` pieces (our
//!   published `stretches`).
//!
//! The `[path]` table of a scenario file, which names and configures them, is
//! `crate::scenario::PathConfig` (file formats sit above the numerics).

pub mod circle;
pub mod pieces;

pub use circle::Circle;
pub use pieces::{PieceConfig, PieceKind, PieceShape, Pieces};

use crate::signals::Reference;

/// A reference path. `sample` is pure.
pub trait Path: Send + Sync + std::fmt::Debug {
    /// The reference at time `t` \[s\]: every flat output and derivative of [`Reference`].
    fn sample(&self, t: f64) -> Reference;
}
