//! A plant, a sensor stage and a path of your own, flown by the paper's cascade through
//! `Simulation::builder` (docs/extending.md §3–5).
//!
//! - `LaggedThrust`: the ideal plant whose thrust follows the command through a first-order
//!   lag (a slow motor model), delegating everything else to `IdealPlant`;
//! - `BiasedAltimeter`: ideal sensing with a constant bias on the measured height;
//! - `FigureEight`: a horizontal figure eight with every flat output analytic.
//!
//! The cascade holds the *measured* height on the reference, so the true height settles off by
//! the bias: what a sensor model is for. Run it:
//! `cargo run --release -p quadctl --example custom_stages`

use nalgebra::Vector3;
use quadctl::metrics::{run_scored, Keep};
use quadctl::model::{ActuatorLimits, PlantParams, PlantState};
use quadctl::path::Path;
use quadctl::plant::{Environment, IdealPlant, Plant, PlantColumns, PlantDiagnostics, PlantRow};
use quadctl::scenario::registry::{self, Context};
use quadctl::scenario::Scenario;
use quadctl::sensors::Sensors;
use quadctl::signals::{
    Actuation, ActuationLevel, ActuatorFeedback, Measurement, Reference, TrueState,
};
use quadctl::sim::{Simulation, Termination, Timing};

/// The ideal plant with a first-order lag of time constant `tau` [s] on the thrust.
#[derive(Debug)]
struct LaggedThrust {
    inner: IdealPlant,
    tau: f64,
    /// The thrust commanded and the thrust the motors give now [N].
    target: f64,
    thrust: f64,
    torque: Vector3<f64>,
}

impl Plant for LaggedThrust {
    fn kind(&self) -> &'static str {
        "lagged-thrust"
    }
    fn accepts(&self, level: ActuationLevel) -> bool {
        level == ActuationLevel::Wrench
    }
    fn feels_wind(&self) -> bool {
        false
    }
    fn reset(&mut self, body: &PlantState) {
        self.inner.reset(body);
        (self.target, self.thrust, self.torque) = (0.0, 0.0, Vector3::zeros());
    }
    fn state(&self) -> &TrueState {
        self.inner.state()
    }
    fn command(&mut self, actuation: &Actuation) -> ActuatorFeedback {
        if let Actuation::Wrench { thrust, torque } = *actuation {
            (self.target, self.torque) = (thrust, torque);
        }
        self.inner.command(&Actuation::Wrench {
            thrust: self.thrust,
            torque: self.torque,
        })
    }
    fn step(&mut self, environment: &Environment, h: f64) {
        // Exact discretisation of the lag over the step, then the rigid body with it held.
        self.thrust += (self.target - self.thrust) * (1.0 - (-h / self.tau).exp());
        self.inner.command(&Actuation::Wrench {
            thrust: self.thrust,
            torque: self.torque,
        });
        self.inner.step(environment, h);
    }
    fn row(&self) -> PlantRow {
        PlantRow::default()
    }
    fn columns(&self) -> Option<PlantColumns> {
        None
    }
    fn diagnostics(&self) -> PlantDiagnostics {
        PlantDiagnostics::default()
    }
}

/// Ideal sensing, but the height reads `bias` [m] high.
#[derive(Debug)]
struct BiasedAltimeter {
    bias: f64,
}

impl Sensors for BiasedAltimeter {
    fn kind(&self) -> &'static str {
        "biased-altimeter"
    }
    fn measure(&mut self, _t: f64, _state: &TrueState, exact: &Measurement) -> Measurement {
        let mut m = *exact;
        m.position.z += self.bias;
        m
    }
}

/// x = a sin ωt, y = (a/2) sin 2ωt at height z, yaw 0.
#[derive(Debug)]
struct FigureEight {
    a: f64,
    omega: f64,
    z: f64,
}

impl Path for FigureEight {
    fn sample(&self, t: f64) -> Reference {
        let (a, w) = (self.a, self.omega);
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.0 * w * t).sin_cos();
        let b = a / 2.0;
        let d = |k: i32, s: f64, c: f64, amp: f64, f: f64| {
            // k-th derivative of amp sin(f t).
            let m = amp * f.powi(k);
            match k % 4 {
                0 => m * s,
                1 => m * c,
                2 => -m * s,
                _ => -m * c,
            }
        };
        let v = |k: i32| {
            Vector3::new(
                d(k, s1, c1, a, w),
                d(k, s2, c2, b, 2.0 * w),
                if k == 0 { self.z } else { 0.0 },
            )
        };
        Reference {
            position: v(0),
            velocity: v(1),
            acceleration: v(2),
            jerk: v(3),
            snap: v(4),
            ..Reference::hold(v(0), 0.0)
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The paper's cascade and timing from the built-in circle, its vehicle nominal.
    let mut scenario: Scenario = quadctl::scenario::load::load("circle", &[])?;
    scenario.duration_s = 30.0;
    let timing: Timing = scenario.timing()?;
    let vehicle = scenario.vehicle.params()?;
    let ctx = Context {
        scenario: &scenario,
        timing: &timing,
        vehicle: &vehicle,
    };
    let cascade = registry::controllers().resolve("mpc-hinf")?(&ctx)?;

    let bias = 0.05;
    let plant = LaggedThrust {
        inner: IdealPlant::new(PlantParams::nominal(&vehicle)?, ActuatorLimits::default()),
        tau: 0.02,
        target: 0.0,
        thrust: 0.0,
        torque: Vector3::zeros(),
    };
    let path = FigureEight {
        a: 1.0,
        omega: 2.0 * std::f64::consts::PI / 20.0,
        z: 1.0,
    };
    let start = path.sample(0.0).position;
    let z = Vector3::zeros();
    let mut sim = Simulation::builder(timing, Box::new(plant), cascade, Box::new(path))
        .sensors(Box::new(BiasedAltimeter { bias }))
        .initial(PlantState::from_euler(start, z, z, z))
        .build()?;
    let (run, metrics) = run_scored(&mut sim, Keep::All);
    println!(
        "figure eight, lagged thrust, biased altimeter: {}; RMSE x {:.3} y {:.3} z {:.3} m",
        run.termination, metrics.rmse.x, metrics.rmse.y, metrics.rmse.z
    );
    assert_eq!(run.termination, Termination::Completed);
    // The integral action zeroes the *measured* height error: the true height sits `bias`
    // below the reference over the last 5 s.
    let tail: Vec<f64> = run
        .trace
        .rows
        .iter()
        .filter(|r| r.t >= 25.0)
        .map(|r| r.position.z - r.position_ref.z)
        .collect();
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    println!("true height error over the last 5 s: {mean:.4} m (bias {bias} m)");
    assert!((mean + bias).abs() < 0.01, "mean height error {mean}");
    Ok(())
}
