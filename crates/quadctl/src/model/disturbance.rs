//! Disturbances on the six degrees of freedom (S10): the paper's gusts Ax, Ay, Az (forces,
//! inertial frame) and Ap, Aq, Ar (torques, body frame).
//!
//! Times are integer plant-step counts (docs/simulation.md): a step with onset step n acts on plant
//! steps k ≥ n; a value is held over a plant step at its value at t_k.

use nalgebra::Vector3;

/// One of the six disturbance channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Force along inertial x, Ax \[N\].
    ForceX,
    /// Force along inertial y, Ay \[N\].
    ForceY,
    /// Force along inertial z, Az \[N\].
    ForceZ,
    /// Torque about body x, Ap [N·m].
    TorqueX,
    /// Torque about body y, Aq [N·m].
    TorqueY,
    /// Torque about body z, Ar [N·m].
    TorqueZ,
}
crate::error::word_enum!(Channel {
    ForceX = "force_x",
    ForceY = "force_y",
    ForceZ = "force_z",
    TorqueX = "torque_x",
    TorqueY = "torque_y",
    TorqueZ = "torque_z",
});

/// The time profile of a disturbance, with its times as plant-step counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// `value` from step `start` on, for ever (the paper's persistent gusts).
    Step {
        /// The level, in the unit of the channel (N, N·m; m/s for a wind gust).
        value: f64,
        /// First plant step it acts on.
        start: u64,
    },
    /// `value` on steps [start, end).
    Pulse {
        /// The level, in the unit of the channel (N, N·m; m/s for a wind gust).
        value: f64,
        /// First plant step it acts on.
        start: u64,
        /// First plant step it no longer acts on (exclusive).
        end: u64,
    },
    /// amplitude · sin(2π f t + phase) with absolute t, on steps k ≥ start and k < end if given.
    Sine {
        /// Peak value, in the unit of the channel (N, N·m; m/s for a wind gust).
        amplitude: f64,
        /// Frequency f \[Hz\].
        frequency_hz: f64,
        /// Phase at t = 0 \[rad\].
        phase_rad: f64,
        /// First plant step it acts on.
        start: u64,
        /// First plant step it no longer acts on (exclusive); `None`: for ever.
        end: Option<u64>,
    },
}

impl Profile {
    /// The value at plant step `k`, time `t` = k h \[s\].
    #[inline]
    pub fn value(&self, k: u64, t: f64) -> f64 {
        match *self {
            Profile::Step { value, start } => {
                if k >= start {
                    value
                } else {
                    0.0
                }
            }
            Profile::Pulse { value, start, end } => {
                if k >= start && k < end {
                    value
                } else {
                    0.0
                }
            }
            Profile::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                start,
                end,
            } => {
                if k >= start && end.is_none_or(|e| k < e) {
                    amplitude * (2.0 * std::f64::consts::PI * frequency_hz * t + phase_rad).sin()
                } else {
                    0.0
                }
            }
        }
    }
}

/// One disturbance: a profile on a channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    /// Where it acts.
    pub channel: Channel,
    /// How it varies.
    pub profile: Profile,
}

/// Force [N, inertial] and torque [N·m, body] acting on the plant over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// F_d in the inertial frame \[N\].
    pub force_w: Vector3<f64>,
    /// τ_d in the body frame [N·m].
    pub torque_b: Vector3<f64>,
}

/// The sum of a scenario's disturbances.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Disturbances {
    items: Vec<Disturbance>,
}

impl Disturbances {
    /// A set of disturbances (they add up).
    pub fn new(items: Vec<Disturbance>) -> Self {
        Self { items }
    }

    /// The total wrench at plant step `k`, t = k h \[s\].
    #[inline]
    pub fn wrench(&self, k: u64, t: f64) -> Wrench {
        let mut w = Wrench::default();
        for d in &self.items {
            let v = d.profile.value(k, t);
            match d.channel {
                Channel::ForceX => w.force_w.x += v,
                Channel::ForceY => w.force_w.y += v,
                Channel::ForceZ => w.force_w.z += v,
                Channel::TorqueX => w.torque_b.x += v,
                Channel::TorqueY => w.torque_b.y += v,
                Channel::TorqueZ => w.torque_b.z += v,
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_switch_on_integer_steps_and_add_up() {
        let d = Disturbances::new(vec![
            Disturbance {
                channel: Channel::ForceX,
                profile: Profile::Step {
                    value: 1.0,
                    start: 5,
                },
            },
            Disturbance {
                channel: Channel::ForceX,
                profile: Profile::Pulse {
                    value: 0.5,
                    start: 3,
                    end: 6,
                },
            },
            Disturbance {
                channel: Channel::TorqueZ,
                profile: Profile::Sine {
                    amplitude: 2.0,
                    frequency_hz: 0.25,
                    phase_rad: 0.0,
                    start: 0,
                    end: Some(4),
                },
            },
        ]);
        let h = 0.5;
        let fx: Vec<f64> = (0..8)
            .map(|k| d.wrench(k, k as f64 * h).force_w.x)
            .collect();
        assert_eq!(fx, vec![0.0, 0.0, 0.0, 0.5, 0.5, 1.5, 1.0, 1.0]);
        // sin(2π · 0.25 · 1.0) = 1 at k = 2 (t = 1 s); off from k = 4.
        assert!((d.wrench(2, 1.0).torque_b.z - 2.0).abs() < 1e-15);
        assert_eq!(d.wrench(4, 2.0).torque_b.z, 0.0);
        assert_eq!(d.wrench(2, 1.0).force_w.y, 0.0);
    }
}
