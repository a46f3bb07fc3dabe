//! The draws of a campaign (docs/campaign.md "The campaign file", "Determinism"): the
//! distributions a `[[vary]]` table can name ([`distribution`]), the rules their parameters
//! keep and the errors that name the key ([`rules`]), and the plan that draws by index
//! ([`plan`]).
//!
//! **Counter-based streams.** Draw i uses its own generator: ChaCha8 seeded from the campaign
//! seed (`seed_from_u64`) with its stream set to i (`set_stream(i)`). The varied keys take their
//! values in file order from that stream alone, so draw i depends only on (seed, i): not on the
//! number of threads, on which draws were computed before it, or on a shard or a resume. ChaCha8
//! and the sampling below are portable: the same seed gives the same numbers on every platform
//! (the transcendental functions come from `libm`, not from the platform's C library).
//!
//! **Sampling.** uniform: low + (high − low)·u with u uniform on [0, 1); normal: mean + std·z with
//! z standard normal (ziggurat of `rand_distr`); a truncated normal (bounds given) by **rejection**:
//! z is drawn again until the value lies in [low, high], and a truncation that keeps less than
//! [`MIN_TRUNCATED_MASS`] of the normal's mass is refused at load (at most ~1000 tries expected);
//! lognormal(median, sigma): median·exp(sigma·z); choice: an index uniform, or by the weights'
//! cumulative sums; integer: uniform on low..=high; seed: the top 63 bits of one 64-bit word, so
//! that every seed is a TOML integer (≥ 0, ≤ 2⁶³ − 1) and reads back from `campaign.toml` and
//! `--set`. `round_to` rounds a continuous value to the nearest multiple of the step.

pub mod distribution;
pub mod plan;
pub mod rules;

pub use distribution::{round_to_step, Distribution, End, Support, DISTRIBUTION_NAMES};
pub use plan::{Draw, DrawPlan, Source, Varied};
pub use rules::{DistributionRule, VaryError, MIN_TRUNCATED_MASS};
