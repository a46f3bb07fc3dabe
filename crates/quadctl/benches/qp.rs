//! Benchmarks of the constrained E-SSPC's QPs (S30–S32). Run with
//! `cargo bench -p quadctl --bench qp`.
//!
//! The QPs are the ones the controller built on the built-in `saturation` scenario (mass +30 %,
//! thrust ≤ 13 N, tilt ≤ 0.35 rad, a 2 m / 1.5 m step and back, two smooth moves; 30 s), recorded
//! with the warm start the controller prepared for each; only the samples with at least one
//! active row are kept (the others cost one Cholesky and one check of the rows). Each
//! benchmark iteration solves the next recorded QP, cycling:
//!
//! - `xy_active_set` (20 variables, 80 tilt-polygon rows), warm-started as in the controller;
//! - `xy_active_set_boxed`: the same through `Box<dyn QpSolver>`, as the controller holds it;
//! - `xy_active_set_cold`: the same, without warm start;
//! - `xy_clarabel`: the same QPs through clarabel (interior point, builds its solver per solve);
//! - `height_active_set`, `height_clarabel`: the height QP (3 variables, 6 thrust rows);
//! - `saturation_run`: the whole 30 s `saturation` run (plant, both loops, trace) with
//!   `constraints = "none"` and `"qp"` (the bound: `qp` ≤ 3 × `none`).

use divan::{black_box, Bencher};
use quadctl::control::esspc::{ConstraintSettings, Constraints, QpSolverKind};
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeFilter, Cascade, Esspc, HinfAttitude, PositionCommand, PositionController,
};
use quadctl::error::ControlError;
use quadctl::qp::{ActiveSetSolver, ClarabelSolver, QpProblem, QpSolver};
use quadctl::scenario::ControlLaw;
use quadctl::signals::Measurement;
use quadctl::signals::Reference;
use std::sync::{Arc, Mutex, OnceLock};

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    divan::main();
}

/// (problem, warm start prepared at the sample before) per loop and sample.
type Recorded = Vec<(QpProblem, Vec<usize>)>;

struct Recorder {
    esspc: Esspc,
    warm: [Vec<usize>; 2],
    out: Arc<Mutex<[Recorded; 2]>>,
}

impl PositionController for Recorder {
    fn reset(&mut self) {
        self.esspc.reset();
        self.warm = [Vec::new(), Vec::new()];
    }

    fn update(&mut self, m: &Measurement, r: &Reference) -> Result<PositionCommand, ControlError> {
        let c = self.esspc.update(m, r)?;
        let snaps = self.esspc.qp_snapshots().expect("qp");
        let mut out = self.out.lock().unwrap();
        for (i, s) in snaps.iter().enumerate() {
            let warm = std::mem::replace(&mut self.warm[i], s.next_warm_start.to_vec());
            out[i].push((s.problem.clone(), warm));
        }
        Ok(c)
    }
}

/// The recorded QPs with an active row, [height, x–y].
fn samples() -> &'static [Recorded; 2] {
    static SAMPLES: OnceLock<[Recorded; 2]> = OnceLock::new();
    SAMPLES.get_or_init(|| {
        let s = common::builtin("saturation");
        let c = &s.controller;
        let vehicle = s.vehicle.params().unwrap();
        let settings = ConstraintSettings::qp(QpSolverKind::ActiveSet);
        let esspc = Esspc::new(
            &vehicle,
            c.esspc().expect("an mpc-hinf controller"),
            &c.limits(&s.vehicle.tuning()).unwrap(),
            s.timing.position_step_s,
            IntegralAction::new(c.integral_action, c.anti_windup),
        )
        .unwrap()
        .with_constraints(&settings)
        .unwrap();
        let out = Arc::new(Mutex::new([Vec::new(), Vec::new()]));
        let h_att = s.timing.attitude_step_s;
        let attitude = HinfAttitude::new(
            &vehicle,
            &c.hinf()
                .expect("an mpc-hinf controller")
                .tuning(&s.vehicle.tuning()),
            h_att,
            IntegralAction::new(c.integral_action, c.anti_windup),
        )
        .unwrap();
        let filter = AttitudeFilter::new(c.filter.kind(), h_att).unwrap();
        let sim = s.build().unwrap();
        let recorder = Recorder {
            esspc,
            warm: [Vec::new(), Vec::new()],
            out: Arc::clone(&out),
        };
        let position_every = (s.timing.position_step_s / h_att).round() as u64;
        let mut sim = sim
            .with_controller(Box::new(Cascade::new(
                "recorder",
                Box::new(recorder),
                filter,
                Box::new(attitude),
                h_att,
                position_every,
            )))
            .unwrap();
        sim.run();
        let all = std::mem::take(&mut *out.lock().unwrap());
        all.map(|loop_samples| {
            let mut solver = ActiveSetSolver::new(20, 120, 50).unwrap();
            loop_samples
                .into_iter()
                .filter(|(p, _)| !solver.solve(p, &[]).unwrap().active().is_empty())
                .collect()
        })
    })
}

fn bench_solver<S: QpSolver + ?Sized>(b: Bencher, loop_index: usize, solver: &mut S, warm: bool) {
    let qps = &samples()[loop_index];
    assert!(!qps.is_empty());
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % qps.len();
        let (p, w) = &qps[i];
        let guess: &[usize] = if warm { w } else { &[] };
        black_box(solver.solve(black_box(p), guess).unwrap().x()[0])
    });
}

/// x–y QP (20 variables, 80 polygon rows), active set, warm start as in the controller.
#[divan::bench]
fn xy_active_set(b: Bencher) {
    bench_solver(b, 1, &mut ActiveSetSolver::new(20, 120, 50).unwrap(), true);
}

/// The same through `Box<dyn QpSolver>`, as the controller holds it (one virtual call per
/// solve).
#[divan::bench]
fn xy_active_set_boxed(b: Bencher) {
    let mut solver: Box<dyn QpSolver> = QpSolverKind::ActiveSet.solver(20, 120, 50).unwrap();
    bench_solver(b, 1, solver.as_mut(), true);
}

/// x–y QP, active set, cold start.
#[divan::bench]
fn xy_active_set_cold(b: Bencher) {
    bench_solver(b, 1, &mut ActiveSetSolver::new(20, 120, 50).unwrap(), false);
}

/// x–y QP through clarabel.
#[divan::bench(sample_count = 20)]
fn xy_clarabel(b: Bencher) {
    bench_solver(b, 1, &mut ClarabelSolver::new(20, 120, 50).unwrap(), false);
}

/// Height QP (3 variables, 6 rows), active set, warm start as in the controller.
#[divan::bench]
fn height_active_set(b: Bencher) {
    bench_solver(b, 0, &mut ActiveSetSolver::new(3, 12, 50).unwrap(), true);
}

/// Height QP through clarabel.
#[divan::bench(sample_count = 20)]
fn height_clarabel(b: Bencher) {
    bench_solver(b, 0, &mut ClarabelSolver::new(3, 12, 50).unwrap(), false);
}

/// The 30 s `saturation` run with `controller.esspc.constraints` = `none` or `qp`.
#[divan::bench(args = ["none", "qp"], sample_count = 10)]
fn saturation_run(b: Bencher, constraints: &str) {
    let mut s = common::builtin("saturation");
    if let ControlLaw::MpcHinf { esspc, .. } = &mut s.controller.law {
        esspc.constraints = Constraints::from_name(constraints).unwrap();
    }
    let mut sim = s.build().unwrap();
    b.bench_local(|| black_box(sim.run().trace.rows.len()));
}
