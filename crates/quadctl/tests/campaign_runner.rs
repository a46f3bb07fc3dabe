//! The library's campaign API (docs/campaign.md §5): rows sorted by (draw, base, controller),
//! identical whatever the threads and however the draws are split, a row per run with the drawn
//! values, the whole-trace metrics of the same run, and refusals at load naming the key.

use quadctl::campaign::{csv_line, metric_columns, Campaign, CampaignError, RunRow, Summary};
use quadctl::metrics::compute;
use std::sync::atomic::{AtomicUsize, Ordering};

const FILE: &str = r#"
[campaign]
name = "tiny"
base = ["circle", "stretches"]
runs = 5
seed = 3
controllers = ["mpc-hinf", { name = "bs", set = { "controller.kind" = "backstepping" } }]
set = { "duration_s" = 0.5 }

[[vary]]
key = "plant.mass_scale"
dist = "uniform"
low = 0.8
high = 1.2

[[vary]]
key = "plant.cross_inertia_kg_m2[1]"
dist = "normal"
mean = 4.0e-4
std = 1.0e-4
low = 0.0
high = 8.0e-4
"#;

fn lines(rows: &[RunRow]) -> String {
    rows.iter().map(csv_line::line).collect()
}

#[test]
fn rows_are_sorted_and_the_same_for_any_threads_and_split() {
    let c = Campaign::from_text("tiny.toml", FILE).unwrap();
    assert_eq!(c.draw_count(), 5);
    assert_eq!(c.runs_per_draw(), 4);
    let columns = c.columns();
    assert_eq!(
        &columns[..5],
        [
            "draw",
            "base",
            "controller",
            "plant.mass_scale",
            "plant.cross_inertia_kg_m2[1]"
        ]
    );
    assert_eq!(columns.len(), 7 + metric_columns().len());
    let calls = AtomicUsize::new(0);
    let all = c
        .run_range(0..10, 1, &|_| {
            calls.fetch_add(1, Ordering::SeqCst);
        })
        .unwrap();
    assert_eq!(all.len(), 20, "draws past the count are skipped");
    assert_eq!(calls.load(Ordering::SeqCst), 20);
    let order: Vec<(u64, &str, &str)> = all
        .iter()
        .map(|r| (r.draw, r.base.as_str(), r.controller.as_str()))
        .collect();
    assert_eq!(
        &order[..4],
        [
            (0, "circle", "mpc-hinf"),
            (0, "circle", "bs"),
            (0, "stretches", "mpc-hinf"),
            (0, "stretches", "bs")
        ]
    );
    let two = c.run_range(0..5, 2, &|_| {}).unwrap();
    assert_eq!(lines(&all), lines(&two));
    let mut split = c.run_draws(&[4, 1, 3], 2, &|_| {}).unwrap();
    split.extend(c.run_range(0..1, 2, &|_| {}).unwrap());
    split.extend(c.run_draws(&[2], 1, &|_| {}).unwrap());
    c.sort_rows(&mut split);
    assert_eq!(lines(&all), lines(&split));
    // The draw's values are in the row and in the scenario flown; the row's metrics are those
    // of the whole trace of the same run.
    let r = &all[6]; // draw 1, stretches, mpc-hinf
    assert_eq!(
        (r.draw, r.base.as_str(), r.controller.as_str()),
        (1, "stretches", "mpc-hinf")
    );
    let (s, run) = c.trace(1, 1, 0).unwrap();
    assert_eq!(Some(s.plant.mass_scale), r.values[0].as_f64());
    assert_eq!(
        s.plant.cross_inertia_kg_m2.map(|c| c[1]),
        r.values[1].as_f64()
    );
    let m = compute(&run.trace);
    assert_eq!(r.metric("ise_x"), Some(m.ise.x));
    assert_eq!(r.metric("iadu_tau_psi"), Some(m.iadu.tau_psi));
    assert_eq!(r.position_ise(), m.ise.x + m.ise.y + m.ise.z);
    // Different draws differ.
    assert_ne!(all[0].values, all[4].values);
    // A row reads back from its line.
    let back = csv_line::parse(csv_line::line(r).trim_end(), 2, metric_columns().len()).unwrap();
    assert_eq!(&back, r);
    // The summary has both bases, both controllers, the pair.
    let summary = Summary::from_rows(&c, &all);
    assert_eq!(summary.bases.len(), 2);
    assert_eq!(summary.bases[0].controllers[1].controller, "bs");
    assert_eq!(summary.bases[0].pairs[0].paired_draws, 5);
    assert_eq!(summary, Summary::from_rows(&c, &split));
}

fn refused(text: &str) -> CampaignError {
    Campaign::from_text("bad.toml", text).unwrap_err()
}

#[test]
fn a_support_reaching_an_invalid_value_is_refused_at_load_naming_the_key() {
    let e = refused(&FILE.replace("low = 0.8", "low = 0.0"));
    assert!(
        matches!(&e, CampaignError::Support { key, .. } if key == "plant.mass_scale"),
        "{e}"
    );
    assert!(e.to_string().contains("plant.mass_scale"), "{e}");
    // An unbounded normal reaches negative cross inertia, which makes J_p indefinite.
    let e = refused(&FILE.replace("low = 0.0\nhigh = 8.0e-4\n", ""));
    assert!(
        e.to_string().contains("plant.cross_inertia_kg_m2[1]"),
        "{e}"
    );
    let e = refused(&FILE.replace("plant.mass_scale\"\ndist", "plant.mass_scael\"\ndist"));
    assert!(e.to_string().contains("mass_scael"), "{e}");
    let e = refused(&FILE.replace("\"duration_s\" = 0.5", "\"duration_s\" = -1.0"));
    assert!(matches!(e, CampaignError::Scenario { .. }), "{e}");
    assert!(e.to_string().contains("duration_s"), "{e}");
    let e = Campaign::load("no-such-campaign").unwrap_err();
    assert!(e.to_string().contains("no-such-campaign"), "{e}");
    assert_eq!(Campaign::load("paper-mc").unwrap().draw_count(), 1000);
}

#[test]
fn a_campaign_is_a_built_in_by_name_and_a_file_by_path() {
    let by_name = Campaign::builtin("paper-mc").unwrap();
    assert_eq!(
        by_name.draw_count(),
        Campaign::load("paper-mc").unwrap().draw_count()
    );
    let e = Campaign::builtin("tiny.toml").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("tiny.toml: no built-in campaign named"),
        "{e}"
    );
    // `paper-mc` as a path is the file `./paper-mc` (there is none), never the built-in.
    let e = Campaign::from_file(std::path::Path::new("paper-mc")).unwrap_err();
    assert!(matches!(e, CampaignError::Read { .. }), "{e}");
    assert!(
        e.to_string().starts_with("paper-mc: cannot read the file"),
        "{e}"
    );
    let dir = std::env::temp_dir().join(format!("quadctl-campaign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("paper-mc");
    std::fs::write(&file, FILE).unwrap();
    assert_eq!(Campaign::from_file(&file).unwrap().draw_count(), 5);
    std::fs::remove_dir_all(&dir).unwrap();
}
