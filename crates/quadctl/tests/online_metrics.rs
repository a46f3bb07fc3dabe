//! The accumulated metrics (`metrics::MetricsAccumulator`, fed row by row) against the
//! trace-based definition of `docs/metrics.md`, written out here once more as a batch
//! computation over the whole trace (usable rows, trapezoidal integrals, the final window by
//! `analysis::Window::Last`), on the built-in `circle` and `stretches` and on a cut trace.

mod common;

use quadctl::analysis::{usable_rows, Window};
use quadctl::metrics::{compute, Metrics, MetricsAccumulator, FINAL_WINDOW_S};
use quadctl::sim::{Trace, TraceRow};

fn errors(r: &TraceRow) -> [f64; 6] {
    let (p, a) = (r.position_error(), r.attitude_error());
    [p.x, p.y, p.z, a.x, a.y, a.z]
}

fn inputs(r: &TraceRow) -> [f64; 4] {
    [r.thrust_cmd, r.torque_cmd.x, r.torque_cmd.y, r.torque_cmd.z]
}

/// The batch definition: every index from the slice of usable rows.
fn batch(trace: &Trace) -> Metrics {
    let rows = usable_rows(trace);
    let mut m = Metrics::default();
    let (first, last) = (rows.first().unwrap(), rows.last().unwrap());
    m.duration_s = last.t - first.t;
    let (mut ise, mut iae, mut iadu) = ([0.0; 6], [0.0; 6], [0.0; 4]);
    for w in rows.windows(2) {
        let (a, b) = (errors(&w[0]), errors(&w[1]));
        let dt = w[1].t - w[0].t;
        for i in 0..6 {
            ise[i] += 0.5 * dt * (a[i] * a[i] + b[i] * b[i]);
            iae[i] += 0.5 * dt * (a[i].abs() + b[i].abs());
        }
        let (ua, ub) = (inputs(&w[0]), inputs(&w[1]));
        for i in 0..4 {
            iadu[i] += (ub[i] - ua[i]).abs();
        }
    }
    let mut fm = [0.0f64; 6];
    for r in Window::Last(FINAL_WINDOW_S).rows(trace) {
        for (f, e) in fm.iter_mut().zip(errors(r)) {
            *f = f.max(e.abs());
        }
    }
    m.ise = quadctl::metrics::PerCoordinate::from_array(ise);
    m.iae = quadctl::metrics::PerCoordinate::from_array(iae);
    m.rmse = quadctl::metrics::PerCoordinate::from_array(ise.map(|v| (v / m.duration_s).sqrt()));
    m.final_max_error = quadctl::metrics::PerCoordinate::from_array(fm);
    m.iadu = quadctl::metrics::PerInput {
        thrust: iadu[0],
        tau_phi: iadu[1],
        tau_theta: iadu[2],
        tau_psi: iadu[3],
    };
    let steps = if rows.len() < trace.rows.len() {
        rows
    } else {
        &rows[..rows.len() - 1]
    };
    m.actuator_saturation_fraction =
        steps.iter().filter(|r| r.actuator_saturated).count() as f64 / steps.len() as f64;
    let updates = rows.iter().filter(|r| r.position_update).count() as f64;
    m.thrust_limit_fraction = rows.iter().filter(|r| r.thrust_limited).count() as f64 / updates;
    m.tilt_limit_fraction = rows.iter().filter(|r| r.tilt_limited).count() as f64 / updates;
    m
}

fn scalars(m: &Metrics) -> Vec<f64> {
    let mut v = vec![m.duration_s];
    for p in [&m.ise, &m.iae, &m.rmse, &m.final_max_error] {
        v.extend(p.to_array());
    }
    v.extend(m.iadu.to_array());
    v.extend([
        m.actuator_saturation_fraction,
        m.thrust_limit_fraction,
        m.tilt_limit_fraction,
    ]);
    v
}

fn assert_close(a: &Metrics, b: &Metrics, what: &str) {
    for (i, (x, y)) in scalars(a).iter().zip(scalars(b)).enumerate() {
        let tol = 1e-12 * y.abs().max(1.0);
        assert!((x - y).abs() <= tol, "{what}: scalar {i}: {x} vs {y}");
    }
}

fn accumulated(trace: &Trace) -> Metrics {
    let mut acc = MetricsAccumulator::new(trace.plant_step);
    for r in &trace.rows {
        acc.push(r);
    }
    acc.finish()
}

#[test]
fn accumulated_metrics_equal_the_batch_definition_on_circle_and_stretches() {
    for name in ["circle", "stretches"] {
        let mut s = common::builtin(name);
        // Saturation on: some actuator clamps, so the fractions are not all zero.
        s.plant.mass_scale = 1.3;
        let run = s.build().unwrap().run();
        assert!(run.termination.is_completed(), "{name}");
        let reference = batch(&run.trace);
        assert!(reference.ise.x > 0.0 && reference.final_max_error.x > 0.0);
        assert_close(&accumulated(&run.trace), &reference, name);
        assert_close(&compute(&run.trace), &reference, name);
    }
}

#[test]
fn a_cut_trace_uses_the_rows_before_its_first_non_finite_row() {
    let mut s = common::builtin("circle");
    s.duration_s = 6.0;
    let run = s.build().unwrap().run();
    let mut trace = run.trace.clone();
    trace.rows.truncate(5_001);
    let mut cut = trace.clone();
    cut.rows[4_000].position.x = f64::NAN;
    let reference = batch(&cut);
    assert_eq!(usable_rows(&cut).len(), 4_000);
    assert_close(&accumulated(&cut), &reference, "cut");
    // The cut changes the answer (the test can fail): the rows after the NaN are not used.
    assert_ne!(accumulated(&cut).ise.x, accumulated(&trace).ise.x);
}

#[test]
fn a_run_without_a_trace_gives_the_metrics_and_rows_of_the_run_with_one() {
    use quadctl::sim::ThinnedRows;
    for name in ["circle", "stretches"] {
        let mut s = common::builtin(name);
        s.duration_s = 8.0;
        let mut sim = s.build().unwrap();
        let full = sim.run();
        let mut sink = (
            MetricsAccumulator::new(sim.timing().plant_step()),
            ThinnedRows::new(100, sim.timing().steps()),
        );
        let end = sim.run_with(&mut sink);
        assert_eq!(end.termination, full.termination);
        let (acc, thinned) = sink;
        let (online, batch_m) = (acc.finish(), batch(&full.trace));
        assert_close(&online, &batch_m, name);
        assert_eq!(online, compute(&full.trace), "{name}: not bit-identical");
        let rows = thinned.into_rows();
        let expected: Vec<TraceRow> = full
            .trace
            .rows
            .iter()
            .enumerate()
            .filter(|(i, r)| r.step % 100 == 0 || *i + 1 == full.trace.rows.len())
            .map(|(_, r)| *r)
            .collect();
        assert_eq!(rows, expected, "{name}: thinned rows");
    }
}
