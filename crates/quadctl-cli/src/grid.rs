//! The run grid of `quadctl paper` (paper §6) and the results of its runs: the types `paper`
//! (which runs the grid) and `report` (which reads the results) share, so that neither imports
//! the other's module.
//!
//! Grid: `circle` for mass/inertia scales {1.0, 0.7, 1.3} × integral action {on, off}, and
//! `stretches` with `mpc-hinf` and with `backstepping`. Every run is its built-in scenario edited
//! by [`configure`], the one place where a grid run changes a [`Scenario`]; runs are found by
//! their names ([`circle_name`], [`stretches_name`]).

use quadctl::metrics::{ControlTime, Metrics};
use quadctl::scenario::{ControllerKind, Scenario};
use quadctl::sim::RunOutput;

/// Which part of paper §6 a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The first simulation (Figs. 3–7).
    Circle,
    /// The second simulation (Figs. 8–12, Tables 1–2).
    Stretches,
}

impl Group {
    /// Its name in `summary.json`, which is also the name of its built-in scenario.
    pub fn name(self) -> &'static str {
        match self {
            Group::Circle => "circle",
            Group::Stretches => "stretches",
        }
    }
}

/// One run of the grid: what it changes in its group's built-in scenario.
#[derive(Debug, Clone)]
pub struct GridRun {
    /// Folder name under `runs/`, and the run's identity.
    pub name: String,
    /// Legend text.
    pub label: String,
    /// Which simulation (and so which built-in scenario).
    pub group: Group,
    /// Mass and inertia scale 1 + δ (`plant.mass_scale`, `plant.inertia_scale`).
    pub vehicle_scale: f64,
    /// `controller.integral_action`.
    pub integral_action: bool,
    /// `controller.kind`.
    pub controller: ControllerKind,
}

/// The scenario keys the grid varies (they cannot be overridden with `paper --set`).
pub const GRID_KEYS: [&str; 4] = [
    "plant.mass_scale",
    "plant.inertia_scale",
    "controller.integral_action",
    "controller.kind",
];

/// The vehicle scales of the circle runs, nominal first (δm = δJ = 0, −30 %, +30 %).
pub const CIRCLE_SCALES: [f64; 3] = [1.0, 0.7, 1.3];

/// The name of a circle run.
pub fn circle_name(scale: f64, integral_action: bool) -> String {
    format!(
        "circle-scale-{scale:.1}{}",
        if integral_action { "" } else { "-no-integral" }
    )
}

/// The name of a stretches run.
pub fn stretches_name(controller: ControllerKind) -> String {
    format!("stretches-{}", controller.name())
}

/// The grid, in report order.
pub fn grid() -> Vec<GridRun> {
    let mut runs = Vec::new();
    for integral_action in [true, false] {
        for scale in CIRCLE_SCALES {
            let delta = ((scale - 1.0) * 100.0f64).round();
            let params = if delta == 0.0 {
                "nominal".to_string()
            } else {
                format!("δm = δJ = {delta:+} %")
            };
            runs.push(GridRun {
                name: circle_name(scale, integral_action),
                label: if integral_action {
                    params
                } else {
                    format!("{params}, no integral action")
                },
                group: Group::Circle,
                vehicle_scale: scale,
                integral_action,
                controller: ControllerKind::MpcHinf,
            });
        }
    }
    for controller in [ControllerKind::MpcHinf, ControllerKind::Backstepping] {
        runs.push(GridRun {
            name: stretches_name(controller),
            label: label(controller).into(),
            group: Group::Stretches,
            vehicle_scale: 1.0,
            integral_action: true,
            controller,
        });
    }
    runs
}

/// The scenario of `run`: `base` (its group's built-in, with the user's `--set`s applied) with
/// the keys of [`GRID_KEYS`] set as the run says. The only typed edit of a scenario in the grid.
pub fn configure(base: &Scenario, run: &GridRun) -> Scenario {
    let mut s = base.clone();
    s.plant.mass_scale = run.vehicle_scale;
    s.plant.inertia_scale = run.vehicle_scale;
    s.controller.integral_action = run.integral_action;
    s.controller.set_kind(run.controller);
    s
}

/// A finished run.
pub struct Finished {
    /// Its place in the grid.
    pub run: GridRun,
    /// The scenario as run.
    pub scenario: Scenario,
    /// Trace and termination.
    pub output: RunOutput,
    /// Its indexes (a function of the trace).
    pub metrics: Metrics,
    /// Its measured control times (wall clock, not reproducible).
    pub control_time: ControlTime,
}

/// How the report names a controller.
pub fn label(controller: ControllerKind) -> &'static str {
    match controller {
        ControllerKind::MpcHinf => "MPC + nonlinear H∞",
        ControllerKind::Backstepping => "integral backstepping",
        ControllerKind::Se3 => "geometric SE(3)",
        ControllerKind::Px4 => "PX4 cascade",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_has_eight_runs_with_distinct_names() {
        let g = grid();
        assert_eq!(g.len(), 8);
        let mut names: Vec<&str> = g.iter().map(|r| r.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 8);
        assert!(names.contains(&"circle-scale-0.7-no-integral"));
        assert!(names.contains(&"stretches-backstepping"));
    }

    #[test]
    fn configure_sets_the_grid_keys_and_nothing_else() {
        let base: Scenario = toml::from_str(crate::builtin::find("circle").unwrap()).unwrap();
        let run = grid()
            .into_iter()
            .find(|r| r.name == circle_name(1.3, false))
            .unwrap();
        let s = configure(&base, &run);
        assert_eq!((s.plant.mass_scale, s.plant.inertia_scale), (1.3, 1.3));
        assert!(!s.controller.integral_action);
        assert_eq!(s.controller.kind(), Some(ControllerKind::MpcHinf));
        // Put the four keys back: the rest is the base, untouched.
        let mut back = s.clone();
        back.plant.mass_scale = base.plant.mass_scale;
        back.plant.inertia_scale = base.plant.inertia_scale;
        back.controller.integral_action = base.controller.integral_action;
        assert_eq!(back, base);
    }
}
