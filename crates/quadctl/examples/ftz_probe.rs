//! temporary probe
#![allow(missing_docs)]
use quadctl::metrics::MetricsAccumulator;
use quadctl::scenario::Scenario;
use quadctl::sim::ColumnWriter;
use std::mem::MaybeUninit;
use std::time::Instant;
fn main() {
    let s: Scenario = toml::from_str(quadctl::scenario::builtin::find("circle").unwrap()).unwrap();
    let (mut a, mut b) = (vec![], vec![]);
    for _ in 0..41 {
        let t = Instant::now();
        let mut sim = s.build().unwrap();
        std::hint::black_box(sim.run_logged(1));
        a.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        let mut sim = s.build().unwrap();
        let cols = sim.trace_columns();
        let rows = ColumnWriter::rows_for(sim.timing.steps, 1);
        let mut table: Vec<MaybeUninit<f64>> = Vec::with_capacity(rows * cols.len());
        // SAFETY: MaybeUninit needs no initialisation.
        unsafe { table.set_len(rows * cols.len()) };
        let w = ColumnWriter::new(cols, 1, rows, &mut table).unwrap();
        let mut sink = (MetricsAccumulator::new(0.001), w);
        std::hint::black_box(sim.run_with(&mut sink));
        std::hint::black_box(sink.1.finish());
        std::hint::black_box(sink.0.finish());
        drop(table);
        b.push(t.elapsed().as_secs_f64() * 1e3);
    }
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    println!("run_logged {:.3} ms, writer run {:.3} ms", a[20], b[20]);
}
