//! Estimation latency (S47): the controller sees the estimate as it was `latency.estimate_s`
//! ago. [`Delayed`] wraps any sensing stage and hands on its measurement of d plant steps
//! before (the measurement of step 0 until d steps have passed), from a ring buffer of d + 1
//! measurements allocated once. The actuator feedback is the current one: the vehicle knows what
//! its motors were last told; only its estimate of the state is old.

use super::ring::Ring;
use super::Sensors;
use crate::error::ParamError;
use crate::signals::{Measurement, TrueState};

/// A sensing stage whose measurements reach the controller `delay` plant steps late.
#[derive(Debug)]
pub struct Delayed {
    inner: Box<dyn Sensors>,
    delay: u64,
    ring: Ring<Measurement>,
}

impl Delayed {
    /// `inner` delayed by `delay` plant steps.
    ///
    /// # Errors
    /// A [`ParamError`] at `estimate_s` when the buffer would be too long.
    pub fn new(inner: Box<dyn Sensors>, delay: u64) -> Result<Self, ParamError> {
        let capacity = usize::try_from(delay.saturating_add(1)).unwrap_or(usize::MAX);
        Ok(Self {
            inner,
            delay,
            ring: Ring::new("estimate_s", capacity)?,
        })
    }

    /// The delay in plant steps.
    pub fn delay(&self) -> u64 {
        self.delay
    }

    /// The stage it delays.
    pub fn inner(&self) -> &dyn Sensors {
        self.inner.as_ref()
    }
}

impl Sensors for Delayed {
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.ring.clear();
    }

    #[inline]
    fn measure(&mut self, t: f64, state: &TrueState, exact: &Measurement) -> Measurement {
        let now = if self.inner.is_exact() {
            *exact
        } else {
            self.inner.measure(t, state, exact)
        };
        self.ring.push(now);
        let mut old = self.ring.front().copied().unwrap_or(now);
        old.feedback = exact.feedback;
        old
    }
}
