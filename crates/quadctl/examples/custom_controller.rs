//! A controller of your own, flown from a scenario file (docs/extending.md §2).
//!
//! `pd-hover` is a small cascade written against the open core: a PD position loop gives the
//! force m (p̈_r + k_p (p_r − p) + k_d (ṗ_r − ṗ) + g e3); its direction and the reference yaw
//! give the attitude to hold, a PD on the Euler angles gives the body torque J (k_a (η_d − η) −
//! k_w ω). Its gains are the keys of `[controller.custom]`, read into a typed table. It is
//! registered under its kind word and flown on the paper's circle from a scenario file, like
//! any built-in controller.
//!
//! Run it: `cargo run --release -p quadctl --example custom_controller`

use nalgebra::Vector3;
use quadctl::control::{ControlRecord, Controller};
use quadctl::metrics::{run_scored, Keep};
use quadctl::scenario::load::{parse, Source};
use quadctl::scenario::registry::{self, read_custom, ControllerContext};
use quadctl::scenario::ControlLaw;
use quadctl::signals::{Actuation, Measurement, Reference};
use quadctl::{ConfigError, ControlError};

/// `[controller.custom]` of `pd-hover`: every key optional, unknown keys refused.
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
struct PdGains {
    /// Position stiffness k_p [1/s²].
    kp: f64,
    /// Position damping k_d [1/s].
    kd: f64,
    /// Attitude stiffness k_a [1/s²].
    ka: f64,
    /// Attitude damping k_w [1/s].
    kw: f64,
}

impl Default for PdGains {
    fn default() -> Self {
        Self {
            kp: 4.0,
            kd: 3.0,
            ka: 100.0,
            kw: 20.0,
        }
    }
}

/// The controller: its gains, what it knows of the vehicle, and the record of its last update.
#[derive(Debug)]
struct PdHover {
    gains: PdGains,
    /// Nominal mass [kg], gravity [m/s²] and diagonal inertia [kg·m²] (the design model).
    mass: f64,
    gravity: f64,
    inertia: Vector3<f64>,
    /// Update period [s].
    period: f64,
    record: ControlRecord,
}

impl Controller for PdHover {
    fn name(&self) -> &str {
        "pd-hover"
    }

    fn period(&self) -> f64 {
        self.period
    }

    fn reset(&mut self, m: &Measurement) {
        self.record = ControlRecord::at_rest(m.eta);
    }

    fn update(
        &mut self,
        _t: f64,
        m: &Measurement,
        r: &Reference,
    ) -> Result<Actuation, ControlError> {
        let g = &self.gains;
        let force = self.mass
            * (r.acceleration
                + (r.position - m.position) * g.kp
                + (r.velocity - m.velocity) * g.kd
                + Vector3::z() * self.gravity);
        // The attitude whose thrust axis R e3 points along the force, with the reference yaw
        // (R = Rz Ry Rx: cψ x + sψ y = sθ cφ |F|, sψ x − cψ y = sφ |F|).
        let (s, c) = r.yaw.sin_cos();
        let norm = force.norm().max(1e-9);
        let roll = ((s * force.x - c * force.y) / norm).clamp(-0.5, 0.5).asin();
        let pitch = (c * force.x + s * force.y).atan2(force.z).clamp(-0.5, 0.5);
        let eta_d = Vector3::new(roll, pitch, r.yaw);
        // Thrust along the current body axis.
        let thrust = force.dot(&(m.attitude * Vector3::z()));
        let mut e = m.eta - eta_d;
        e.z = quadctl::model::kinematics::wrap_angle(e.z);
        let torque = self
            .inertia
            .component_mul(&(-e * g.ka - m.body_rate * g.kw));
        if !(thrust.is_finite() && torque.iter().all(|v| v.is_finite())) {
            return Err(ControlError::External {
                controller: "pd-hover".into(),
                message: "non-finite command".into(),
            });
        }
        self.record = ControlRecord {
            attitude_ref: eta_d,
            attitude_cmd: eta_d,
            thrust_cmd: thrust,
            torque_cmd: torque,
            outer_update: true,
            thrust_limited: false,
            tilt_limited: false,
        };
        Ok(Actuation::Wrench { thrust, torque })
    }

    fn record(&self) -> ControlRecord {
        self.record
    }
}

/// The factory the registry calls for `controller.kind = "pd-hover"`.
fn build(ctx: &ControllerContext<'_>) -> Result<Box<dyn Controller>, ConfigError> {
    let ControlLaw::Registered(table) = &ctx.scenario.controller.law else {
        unreachable!("the registry calls this factory for its own kind only");
    };
    let gains: PdGains = read_custom("controller.custom", table)?;
    let v = ctx.vehicle;
    Ok(Box::new(PdHover {
        gains,
        mass: v.mass(),
        gravity: v.gravity(),
        inertia: v.inertia(),
        period: ctx.timing.attitude_step(),
        record: ControlRecord::at_rest(Vector3::zeros()),
    }))
}

const SCENARIO: &str = r#"
name = "circle-pd"
description = "The paper's circle flown by a controller registered by the user"
duration_s = 20.0

[path]
kind = "circle"

[initial]
position_m = [0.5, 0.0, 1.0]

[controller]
kind = "pd-hover"

[controller.custom]
kp = 4.0
kd = 3.0
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    registry::register_controller("pd-hover", build)?;
    let source = Source {
        name: "circle-pd.toml".into(),
        text: SCENARIO.into(),
    };
    let scenario = parse(&source, &[])?;
    let mut sim = scenario.build()?;
    let (run, metrics) = run_scored(&mut sim, Keep::Nothing);
    println!(
        "{} flown by {}: {}; position RMSE x {:.4} m, y {:.4} m, z {:.4} m",
        scenario.name,
        sim.controller().name(),
        run.termination,
        metrics.rmse.x,
        metrics.rmse.y,
        metrics.rmse.z
    );
    assert!(run.termination.is_completed(), "{}", run.termination);
    // A PD with feed-forward of the reference acceleration tracks the slow circle closely.
    let worst = metrics.rmse.x.max(metrics.rmse.y).max(metrics.rmse.z);
    assert!(worst < 0.05, "position RMSE {worst} m");

    // A key its table does not have is refused, naming it (exit 2 on the command line).
    let typo = Source {
        name: "typo.toml".into(),
        text: SCENARIO.replace("kd = 3.0", "kdd = 3.0"),
    };
    let err = parse(&typo, &[]).unwrap_err();
    println!("a misspelt gain is refused: {err}");
    assert_eq!(err.key(), Some("controller.custom.kdd"));
    Ok(())
}
