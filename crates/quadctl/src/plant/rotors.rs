//! The rotor plant (S24–S27): four first-order motors and their aerodynamics on the rigid body
//! ([`crate::model::rotors::RotorPlant`]), fed by the allocation (S27) when it is commanded a
//! wrench, or directly by rotor-speed commands.

use super::{mean_rate, Environment, Plant, PlantColumns, PlantDiagnostics, PlantRow};
use crate::grid::share;
use crate::model::allocation::{AllocationMode, Allocator};
use crate::model::rotors::{RotorPlant, RotorState};
use crate::model::PlantState;
use crate::signals::{Actuation, ActuationLevel, ActuatorFeedback, Limit, TrueState};
use nalgebra::{Vector3, Vector4};

/// The columns a rotor-plant run adds after the columns every run has (docs/vehicle.md §7):
/// Ω_i at t_k, the rotor-speed commands and the wind held over the step.
pub const ROTOR_COLUMNS: [&str; 11] = [
    "omega_1_rad_s",
    "omega_2_rad_s",
    "omega_3_rad_s",
    "omega_4_rad_s",
    "omega_cmd_1_rad_s",
    "omega_cmd_2_rad_s",
    "omega_cmd_3_rad_s",
    "omega_cmd_4_rad_s",
    "wind_x_m_s",
    "wind_y_m_s",
    "wind_z_m_s",
];

/// [`ROTOR_COLUMNS`] and how a row fills them.
pub const ROTOR_GROUP: PlantColumns = PlantColumns {
    names: &ROTOR_COLUMNS,
    fill: |row, out| {
        let (w, c, v) = (&row.speeds, &row.speed_commands, &row.wind);
        out.copy_from_slice(&[
            w[0], w[1], w[2], w[3], c[0], c[1], c[2], c[3], v.x, v.y, v.z,
        ]);
    },
};

/// A channel of the achieved wrench counts as limited when it differs from the request by
/// more than this, relative to 1 + |request|: far above the rounding of A A⁻¹ (~1e-15), far
/// below any allocation change that matters.
const ACHIEVED_TOLERANCE: f64 = 1e-9;

/// The command held: rotor-speed commands and the allocation's flags.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Held {
    commands: Vector4<f64>,
    saturated: bool,
    yaw_dropped: bool,
}

/// The rotor plant with the allocation that feeds it, its state and its statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorVehicle {
    plant: RotorPlant,
    allocator: Allocator,
    /// The thrust \[N\] the rotors carry at a reset (their speeds allocate it with no torque).
    start_thrust: f64,
    state: TrueState,
    held: Held,
    steps: u64,
    saturated_steps: u64,
    yaw_dropped_steps: u64,
}

impl RotorVehicle {
    /// The plant (S24–S26, its own perturbed coefficients), the allocation from the nominal
    /// ones (S27), and the thrust `start_thrust` \[N\] its rotors carry at a reset (e.g. the
    /// nominal hover thrust m g).
    pub fn new(plant: RotorPlant, allocator: Allocator, start_thrust: f64) -> Self {
        let mut v = Self {
            plant,
            allocator,
            start_thrust,
            state: TrueState::new(
                PlantState::from_euler(
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                ),
                Some(Vector4::zeros()),
            ),
            held: Held {
                commands: Vector4::zeros(),
                saturated: false,
                yaw_dropped: false,
            },
            steps: 0,
            saturated_steps: 0,
            yaw_dropped_steps: 0,
        };
        let body = v.state.body;
        v.reset(&body);
        v
    }

    /// The rotor dynamics.
    pub fn rotor_plant(&self) -> &RotorPlant {
        &self.plant
    }

    /// The allocation.
    pub fn allocator(&self) -> &Allocator {
        &self.allocator
    }

    /// The limit each rotor's speed command hit.
    fn rotor_limits(&self, commands: &Vector4<f64>) -> [Limit; 4] {
        let r = self.plant.rotors();
        std::array::from_fn(|i| {
            if commands[i] <= r.speed_min {
                Limit::Lower
            } else if commands[i] >= r.speed_max {
                Limit::Upper
            } else {
                Limit::Free
            }
        })
    }
}

impl Plant for RotorVehicle {
    fn kind(&self) -> &'static str {
        "rotors"
    }

    fn accepts(&self, _level: ActuationLevel) -> bool {
        true
    }

    fn feels_wind(&self) -> bool {
        true
    }

    fn reset(&mut self, body: &PlantState) {
        let speeds = self.plant.clip_commands(
            &self
                .allocator
                .allocate(self.start_thrust, &Vector3::zeros())
                .rotor_speed_commands,
        );
        self.state = TrueState::new(*body, Some(speeds));
        self.held = Held {
            commands: Vector4::zeros(),
            saturated: false,
            yaw_dropped: false,
        };
        self.steps = 0;
        self.saturated_steps = 0;
        self.yaw_dropped_steps = 0;
    }

    #[inline]
    fn state(&self) -> &TrueState {
        &self.state
    }

    fn command(&mut self, actuation: &Actuation) -> ActuatorFeedback {
        match actuation {
            Actuation::Wrench { thrust, torque } => {
                let a = self.allocator.allocate(*thrust, torque);
                self.held = Held {
                    commands: a.rotor_speed_commands,
                    saturated: a.saturated,
                    yaw_dropped: a.yaw_dropped,
                };
                // A NaN difference counts as limited (upper).
                let limit = |achieved: f64, requested: f64| {
                    let d = (achieved - requested).abs();
                    if d.is_nan() || d > ACHIEVED_TOLERANCE * (1.0 + requested.abs()) {
                        if achieved > requested {
                            Limit::Lower
                        } else {
                            Limit::Upper
                        }
                    } else {
                        Limit::Free
                    }
                };
                ActuatorFeedback {
                    thrust: a.thrust,
                    torque_body: a.torque_body,
                    wrench: [
                        limit(a.thrust, *thrust),
                        limit(a.torque_body.x, torque.x),
                        limit(a.torque_body.y, torque.y),
                        limit(a.torque_body.z, torque.z),
                    ],
                    rotors: self.rotor_limits(&a.rotor_speed_commands),
                }
            }
            Actuation::RotorSpeeds(commands) => {
                let clipped = self.plant.clip_commands(commands);
                let w = self.allocator.wrench_of_speeds(&clipped);
                let rotors = self.rotor_limits(commands);
                self.held = Held {
                    commands: *commands,
                    saturated: rotors.iter().any(|l| l.hit()),
                    yaw_dropped: false,
                };
                ActuatorFeedback {
                    thrust: w[0],
                    torque_body: Vector3::new(w[1], w[2], w[3]),
                    wrench: [Limit::Free; 4],
                    rotors,
                }
            }
        }
    }

    #[inline(always)]
    fn step(&mut self, environment: &Environment, h: f64) {
        let before = self.state.body;
        let next = self.plant.step(
            &RotorState {
                body: before,
                rotor_speeds: self.state.rotor_speeds.unwrap_or_else(Vector4::zeros),
            },
            &self.held.commands,
            &environment.wind,
            &environment.disturbance,
            h,
        );
        self.state = TrueState {
            body: next.body,
            acceleration: mean_rate(&before.velocity, &next.body.velocity, h),
            angular_acceleration: mean_rate(&before.body_rate, &next.body.body_rate, h),
            rotor_speeds: Some(next.rotor_speeds),
        };
        self.steps += 1;
        self.saturated_steps += u64::from(self.held.saturated);
        self.yaw_dropped_steps += u64::from(self.held.yaw_dropped);
    }

    fn row(&self) -> PlantRow {
        PlantRow {
            speeds: self.state.rotor_speeds.unwrap_or_else(Vector4::zeros),
            speed_commands: self.held.commands,
            wind: Vector3::zeros(),
            saturated: self.held.saturated,
            yaw_dropped: self.held.yaw_dropped,
        }
    }

    fn columns(&self) -> Option<PlantColumns> {
        Some(ROTOR_GROUP)
    }

    fn diagnostics(&self) -> PlantDiagnostics {
        PlantDiagnostics {
            rotor_saturation_fraction: Some(share(self.saturated_steps, self.steps)),
            allocation_yaw_dropped_fraction: (self.allocator.mode() == AllocationMode::Prioritized)
                .then(|| share(self.yaw_dropped_steps, self.steps)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::presets::VehiclePreset;
    use crate::model::PlantParams;

    fn rotors(mode: AllocationMode) -> RotorVehicle {
        let p = VehiclePreset::Paper;
        let r = p.rotors();
        let body = PlantParams::nominal(&p.vehicle()).unwrap();
        RotorVehicle::new(
            RotorPlant::new(body, &r, 1.0, true).unwrap(),
            Allocator::from_rotors(&r, mode).unwrap(),
            p.vehicle().hover_thrust(),
        )
    }

    #[test]
    fn it_starts_at_hover_speeds_and_achieves_a_feasible_wrench_unflagged() {
        let mut plant = rotors(AllocationMode::Prioritized);
        let v = VehiclePreset::Paper.vehicle();
        let z = Vector3::zeros();
        plant.reset(&PlantState::from_euler(z, z, z, z));
        let omega = (v.hover_thrust() / 4.0 / 2.2222e-6f64).sqrt();
        let speeds = plant.state().rotor_speeds.unwrap();
        assert!((speeds - Vector4::repeat(omega)).amax() < 1e-9);
        let torque = Vector3::new(0.01, 0.02, -0.01);
        let f = plant.command(&Actuation::Wrench {
            thrust: 7.0,
            torque,
        });
        assert!((f.torque_body - torque).amax() < 1e-12 && (f.thrust - 7.0).abs() < 1e-12);
        assert!(!f.any() && f.rotors.iter().all(|l| !l.hit()));
        plant.step(&Environment::default(), 1e-3);
        assert!(plant.state().is_finite());
        assert_eq!(plant.diagnostics().rotor_saturation_fraction, Some(0.0));
    }

    #[test]
    fn an_unreachable_yaw_request_is_flagged_with_its_side_and_counted() {
        let mut plant = rotors(AllocationMode::Prioritized);
        let f = plant.command(&Actuation::Wrench {
            thrust: 7.0,
            torque: Vector3::new(0.0, 0.0, 1.0),
        });
        // More yaw asked than the rotors give: the upper side of τz.
        assert_eq!(
            f.wrench,
            [Limit::Free, Limit::Free, Limit::Free, Limit::Upper]
        );
        assert!(plant.row().saturated && plant.row().yaw_dropped);
        plant.step(&Environment::default(), 1e-3);
        plant.step(&Environment::default(), 1e-3);
        let d = plant.diagnostics();
        assert_eq!(d.rotor_saturation_fraction, Some(1.0));
        assert_eq!(d.allocation_yaw_dropped_fraction, Some(1.0));
        // A negative request beyond reach hits the lower side.
        let f = plant.command(&Actuation::Wrench {
            thrust: 7.0,
            torque: Vector3::new(0.0, 0.0, -1.0),
        });
        assert_eq!(f.wrench[3], Limit::Lower);
        // A reset zeroes the counts.
        let z = Vector3::zeros();
        plant.reset(&PlantState::from_euler(z, z, z, z));
        assert_eq!(plant.diagnostics().rotor_saturation_fraction, Some(0.0));
    }

    #[test]
    fn rotor_speed_commands_are_taken_and_their_limits_flagged() {
        let mut plant = rotors(AllocationMode::Clip);
        let max = plant.rotor_plant().rotors().speed_max;
        let f = plant.command(&Actuation::RotorSpeeds(Vector4::new(
            400.0, 400.0, 400.0, 1e6,
        )));
        assert_eq!(
            f.rotors,
            [Limit::Free, Limit::Free, Limit::Free, Limit::Upper]
        );
        assert!(f.thrust > 0.0);
        plant.step(&Environment::default(), 1e-3);
        assert!(plant.state().rotor_speeds.unwrap()[3] <= max);
    }
}
