//! Campaigns: seeded Monte Carlo over scenario keys, every controller flown on the same draws,
//! and the statistics that compare them (docs/campaign.md).
//!
//! - [`value`]: a scenario value as a campaign file writes it and a draw produces it;
//! - [`draws`]: the distributions, their supports and the counter-based per-draw streams;
//! - [`statistics`]: Wilson interval, summaries, bootstrap of the median paired difference, win
//!   share; [`wilcoxon`]: the signed-rank test as `scipy.stats.wilcoxon` computes it;
//! - [`spec`] (feature `serde`): the campaign file's tables and their validation.

#![deny(missing_docs)]

pub mod draws;
#[cfg(feature = "serde")]
pub mod spec;
pub mod statistics;
pub mod value;
pub mod wilcoxon;

pub use draws::{Distribution, Draw, DrawPlan, Source, Support, Varied, VaryError};
#[cfg(feature = "serde")]
pub use spec::{CampaignFile, CampaignSpec, SpecError};
pub use value::Value;
