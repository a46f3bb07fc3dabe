//! The `quadctl` binary end to end: the files of `run`, exit codes, and messages for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

fn quadctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadctl"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A fresh empty folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "quadctl-cli-{}-{}-{tag}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The normative columns of interfaces.md, in order.
const COLUMNS: &str =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,r_rad_s,\
x_ref_m,y_ref_m,z_ref_m,phi_ref_rad,theta_ref_rad,psi_ref_rad,\
thrust_cmd_n,tau_phi_cmd_n_m,tau_theta_cmd_n_m,tau_psi_cmd_n_m,\
thrust_n,tau_x_n_m,tau_y_n_m,tau_z_n_m,\
phi_cmd_rad,theta_cmd_rad,psi_cmd_rad";

fn read_trace(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(dir.join("trace.csv")).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|f| f.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn run_writes_the_three_files_of_interfaces_md() {
    let out = temp_dir("run");
    let o = quadctl(&[
        "run",
        "circle",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "duration_s=2.0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_trace(&out);
    assert!(
        header.join(",").starts_with(COLUMNS),
        "{}",
        header.join(",")
    );
    assert_eq!(rows.len(), 2001, "rows k = 0 … N");
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[2000][0], 2.0);
    assert_eq!(rows[0][1..4], [0.0, 0.5, 0.5]);

    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["scenario"], "circle");
    assert_eq!(metrics["controller"], "mpc-hinf");
    assert_eq!(metrics["termination"]["kind"], "completed");
    assert_eq!(metrics["duration_s"], 2.0);
    for table in ["ise", "iae", "rmse", "final_max_error"] {
        for k in ["x", "y", "z", "phi", "theta", "psi"] {
            assert!(metrics[table][k].is_number(), "{table}.{k}");
        }
    }
    for k in ["thrust", "tau_phi", "tau_theta", "tau_psi"] {
        assert!(metrics["iadu"][k].is_number());
    }
    for k in [
        "actuator_saturation_fraction",
        "thrust_limit_fraction",
        "tilt_limit_fraction",
    ] {
        assert!(metrics[k].is_number());
    }
    for part in ["position", "attitude"] {
        assert!(metrics["control_time_us"][part]["median"].as_f64().unwrap() > 0.0);
        assert!(metrics["control_time_us"][part]["p99"].is_number());
    }

    // scenario.toml repeats the run exactly.
    let again = temp_dir("again");
    let o = quadctl(&[
        "run",
        out.join("scenario.toml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(out.join("trace.csv")).unwrap(),
        std::fs::read(again.join("trace.csv")).unwrap()
    );
    let resolved = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(resolved.contains("duration_s = 2.0") && resolved.contains("[controller.esspc.xy]"));
}

#[test]
fn log_every_thins_the_trace_but_keeps_the_last_row() {
    let out = temp_dir("thin");
    let o = quadctl(&[
        "run",
        "circle",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "duration_s=1.0",
        "--set",
        "simulation.log_every=300",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = read_trace(&out);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(t, vec![0.0, 0.3, 0.6, 0.9, 1.0]);
}

#[test]
fn diverged_runs_exit_1_name_their_reason_and_still_write_their_files() {
    let cases: [(&[&str], &str); 3] = [
        // A 1 N thrust cannot hold a 0.74 kg vehicle: it falls away from the path.
        (
            &[
                "plant.thrust_max_n=1.0",
                "termination.max_position_error_m=3.0",
            ],
            "position",
        ),
        // A tilt limit near π/2 and a far start: the vehicle tips over.
        (
            &[
                "controller.tilt_max_rad=1.55",
                "initial.position_m=[30.0, 0.0, 3.0]",
                "termination.max_position_error_m=1000.0",
            ],
            "tilt",
        ),
        // An overflowing torque gust: the state becomes infinite.
        (&["disturbance[1].value=1e308"], "non_finite"),
    ];
    for (sets, reason) in cases {
        let out = temp_dir(reason);
        let mut args = vec!["run", "circle", "--out", out.to_str().unwrap()];
        for s in sets {
            args.push("--set");
            args.push(s);
        }
        let o = quadctl(&args);
        assert_eq!(o.status.code(), Some(1), "{reason}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("diverged ({reason})")),
            "{}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("panicked"));
        let metrics: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap())
                .unwrap();
        assert_eq!(metrics["termination"]["kind"], "diverged");
        assert_eq!(metrics["termination"]["reason"], reason);
        let t = metrics["termination"]["t_s"].as_f64().unwrap();
        let mut r = csv::Reader::from_path(out.join("trace.csv")).unwrap();
        let last = r.records().last().unwrap().unwrap();
        assert_eq!(
            last[0].parse::<f64>().unwrap(),
            t,
            "{reason}: the trace ends at the divergence"
        );
    }
}

/// (file text, or None for the built-in circle edited by the assignments; the text the message
/// must hold).
fn bad_inputs() -> Vec<(Option<String>, Vec<&'static str>, &'static str)> {
    let base = "name = \"x\"\nduration_s = 1.0\n[path]\nkind = \"circle\"\n";
    let file = |extra: &str| Some(format!("{base}{extra}"));
    vec![
        (
            file("[plant]\nmass_scale = -1.0\n"),
            vec![],
            "plant.mass_scale: must be > 0",
        ),
        (
            file("[vehicle]\nmass_kg = 0.0\n"),
            vec![],
            "vehicle.mass_kg: must be > 0",
        ),
        (
            file("[controller.esspc.height]\nhorizon = 0\ncontrol_horizon = 0\n"),
            vec![],
            "controller.esspc.height.horizon: must be >= 1",
        ),
        (
            file("[timing]\nposition_step_s = 0.0333\n"),
            vec![],
            "timing.position_step_s",
        ),
        (
            file("[controller.hinf]\nw1 = nan\n"),
            vec![],
            "controller.hinf.w1: must be a finite number",
        ),
        (
            file("[controller]\nkind = \"pid\"\n"),
            vec![],
            "controller.kind: unknown variant `pid`",
        ),
        (
            file("[plant]\nmass = 1.0\n"),
            vec![],
            "plant.mass: unknown field `mass`",
        ),
        (
            file("[initial]\neuler_rad = [0.0, 1.6, 0.0]\n"),
            vec![],
            "initial.euler_rad[1]: must be in (-pi/2, pi/2)",
        ),
        (
            file("[controller]\ntilt_max_rad = 1.6\n"),
            vec![],
            "controller.tilt_max_rad",
        ),
        (
            Some("name = \"x\"\nduration_s = 1.0\n[path\n".into()),
            vec![],
            "line 3, column",
        ),
        (
            Some("name = \"x\"\n[path]\nkind = \"circle\"\n".into()),
            vec![],
            "missing field `duration_s`",
        ),
        (
            None,
            vec!["controller.hinf.w9=1"],
            "controller.hinf.w9: unknown field",
        ),
        (
            None,
            vec!["plant.mass_scale=nope"],
            "plant.mass_scale: invalid type",
        ),
        (
            None,
            vec!["disturbance[0].start_s=5.0005"],
            "disturbance[0].start_s",
        ),
        (
            None,
            vec!["controller.esspc.xy.control_horizon=11"],
            "controller.esspc.xy.control_horizon: must be <= controller.esspc.xy.horizon",
        ),
        (
            None,
            vec!["plant.cross_inertia_kg_m2=[0.01, 0.0, 0.0]"],
            "plant.cross_inertia_kg_m2",
        ),
        (None, vec!["plant=[2.0]"], "plant: must be a table, got array"),
        (None, vec!["timing=[0.002]"], "timing: must be a table"),
        (None, vec!["controller.kind=3"], "controller.kind: invalid type: integer `3`, expected one of the words `mpc-hinf` or `backstepping`"),
        (None, vec!["duration_s=1e308"], "duration_s: 1e308 s is too long"),
        (None, vec!["path.period_s=1e-300"], "path: the reference (position, velocity, acceleration, yaw) is not finite"),
        (None, vec!["controller.hinf.wu=1e-200"], "controller.hinf.wu: this tuning overflows"),
        (Some(String::new()), vec![], "missing field `name`"),
        // Every rule of interfaces.md's validation list, one bad value each.
        (None, vec!["duration_s=inf"], "duration_s: must be a finite number"),
        (None, vec!["duration_s=0.0"], "duration_s: must be > 0"),
        (None, vec!["duration_s=10.0005"], "duration_s: 10.0005 s is not an integer multiple of timing.plant_step_s"),
        (None, vec!["timing.plant_step_s=0.0"], "timing.plant_step_s: must be > 0"),
        (None, vec!["timing.attitude_step_s=0.0015"], "timing.attitude_step_s: 0.0015 s is not an integer multiple"),
        (None, vec!["timing.attitude_step_s=0.002", "timing.position_step_s=0.005"], "timing.position_step_s: 0.005 s is not an integer multiple of timing.attitude_step_s"),
        (None, vec!["vehicle.inertia_kg_m2=[0.004, 0.004, -0.0084]"], "vehicle.inertia_kg_m2[2]: must be > 0"),
        (None, vec!["vehicle.inertia_kg_m2=[0.004, 0.004]"], "vehicle.inertia_kg_m2: invalid length 2"),
        (None, vec!["vehicle.gravity_m_s2=-9.81"], "vehicle.gravity_m_s2: must be > 0"),
        (None, vec!["plant.inertia_scale=0.0"], "plant.inertia_scale: must be > 0"),
        (None, vec!["plant.thrust_min_n=20.0"], "plant.thrust_min_n: must be < plant.thrust_max_n"),
        (None, vec!["plant.torque_max_n_m=[2.0, 0.0, 2.0]"], "plant.torque_max_n_m[1]: must be > 0"),
        (None, vec!["plant.actuator=rotor"], "plant.actuator: unknown variant `rotor`"),
        (None, vec!["controller.thrust_min_n=5.0", "controller.thrust_max_n=5.0"], "controller.thrust_min_n: must be < controller.thrust_max_n"),
        (None, vec!["controller.tilt_max_rad=0.0"], "controller.tilt_max_rad: must be in (0, pi/2)"),
        (None, vec!["controller.esspc.height.r=0.0"], "controller.esspc.height.r: must be > 0"),
        (None, vec!["controller.esspc.xy.q=[26, -35, 20, 26, 35, 20]"], "controller.esspc.xy.q[1]: must be >= 0"),
        (None, vec!["controller.esspc.xy.r=[75.0]"], "controller.esspc.xy.r: invalid length 1"),
        (None, vec!["controller.esspc.terminal=lqr"], "controller.esspc.terminal: unknown variant `lqr`"),
        (None, vec!["controller.esspc.reference_thrust=approx"], "controller.esspc.reference_thrust: unknown variant"),
        (None, vec!["controller.hinf.w2=0.0"], "controller.hinf.w2: must be > 0"),
        (None, vec!["controller.hinf.w3=-1.0"], "controller.hinf.w3: must be >= 0"),
        (None, vec!["controller.hinf.wu=-1.5"], "controller.hinf.wu: must be > 0"),
        // Backstepping gains on the mpc-hinf controller are keys of another kind.
        (None, vec!["controller.backstepping.z=[2.3, 1.0, 2.9]"], "controller: `backstepping` is not a key of a controller of kind \"mpc-hinf\""),
        (None, vec!["controller.filter.kind=second-order"], "controller.filter.kind: unknown variant"),
        (None, vec!["controller.filter.omega_rad_s=0.0"], "controller.filter.omega_rad_s: must be > 0"),
        (None, vec!["controller.kind=backstepping", "controller.backstepping.z=[2.3, 0.0, 2.9]"], "controller.backstepping.z[1]: must be > 0"),
        (None, vec!["controller.kind=backstepping", "controller.backstepping.psi=[1.0, 1.0, -1.0]"], "controller.backstepping.psi[2]: must be >= 0"),
        (None, vec!["initial.euler_rad=[-1.6, 0.0, 0.0]"], "initial.euler_rad[0]: must be in (-pi/2, pi/2)"),
        (None, vec!["initial.velocity_m_s=[0.0, nan, 0.0]"], "initial.velocity_m_s[1]: must be a finite number"),
        (None, vec!["simulation.log_every=0"], "simulation.log_every: must be >= 1"),
        (None, vec!["termination.max_position_error_m=0.0"], "termination.max_position_error_m: must be > 0"),
        (None, vec!["disturbance[0].channel=force_w"], "disturbance[0].channel: unknown variant `force_w`"),
        (None, vec!["disturbance[0].kind=pulse"], "disturbance[0]: `end_s` is required for a disturbance of kind \"pulse\""),
        (None, vec!["disturbance[0].kind=pulse", "disturbance[0].end_s=4.0"], "disturbance[0].end_s: must be > start_s"),
        (None, vec!["disturbance[0].end_s=9.0"], "disturbance[0]: `end_s` is not a key of a disturbance of kind \"step\""),
        (None, vec!["disturbance[0].kind=sine", "disturbance[0].amplitude=1.0", "disturbance[0].frequency_hz=1.0"], "disturbance[0]: `value` is not a key of a disturbance of kind \"sine\""),
        (None, vec!["disturbance[1].kind=sine", "disturbance[1].value=-1e400"], "disturbance[1]"),
        (None, vec!["path.period_s=-40.0"], "path.period_s: must be > 0"),
        (None, vec!["path.start_m=[0.0, 0.0, 0.0]"], "path: `start_m` is not a key of a path of kind \"circle\""),
        (None, vec!["path.kind=pieces"], "path: `center_m` is not a key of a path of kind \"pieces\""),
        (None, vec!["name=\"\""], "name: must not be empty"),
        (file("[path]\n"), vec![], "duplicate key"),
        (Some("name = \"x\"\nduration_s = 1.0\n[path]\nkind = \"pieces\"\n".into()), vec![], "path: `start_m` is required for a path of kind \"pieces\""),
        (Some("name = \"x\"\nduration_s = 1.0\n[path]\nkind = \"pieces\"\nstart_m = [0, 0, 1]\n[[path.piece]]\nkind = \"arc\"\nduration_s = 1.0\nsweep_rad = 1.0\n".into()), vec![], "path.piece[0]: `center_m` is required for a piece of kind \"arc\""),
        (Some("name = \"x\"\nduration_s = 1.0\n[path]\nkind = \"pieces\"\nstart_m = [0, 0, 1]\n".into()), vec![], "path.piece: a path of kind \"pieces\" needs at least one"),
    ]
}

/// The built-in circle as a TOML document, with `KEY=VALUE` assignments applied (dotted keys,
/// `[i]` indices; the value parsed as TOML, a bare word as a string) — the test's own editor,
/// so that every bad value can be written into a bad *file*.
fn circle_with(assignments: &[&str]) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/circle.toml"
    ))
    .unwrap();
    let mut doc: toml::Value = toml::Value::Table(text.parse().unwrap());
    for a in assignments {
        let (key, raw) = a.split_once('=').unwrap();
        let value = format!("v = {raw}")
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        let mut here = &mut doc;
        let parts: Vec<&str> = key.split('.').collect();
        for (n, part) in parts.iter().enumerate() {
            let (name, index) = match part.split_once('[') {
                Some((name, rest)) => (
                    name,
                    Some(rest.trim_end_matches(']').parse::<usize>().unwrap()),
                ),
                None => (*part, None),
            };
            let last = n + 1 == parts.len();
            let table = here.as_table_mut().unwrap();
            if last && index.is_none() {
                table.insert(name.to_string(), value.clone());
                break;
            }
            here = table
                .entry(name.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let Some(i) = index {
                here = &mut here.as_array_mut().unwrap()[i];
                if last {
                    *here = value.clone();
                }
            }
        }
    }
    toml::to_string(&doc).unwrap()
}

#[test]
fn bad_input_exits_2_with_a_message_naming_file_key_and_rule() {
    let dir = temp_dir("bad");
    for (i, (text, sets, want)) in bad_inputs().into_iter().enumerate() {
        // Every case is a bad file: the text given, or the built-in circle edited.
        let text = text.unwrap_or_else(|| circle_with(&sets));
        let file = dir.join(format!("bad{i}.toml"));
        std::fs::write(&file, &text).unwrap();
        let o = quadctl(&["validate", file.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "case {i}: {err}");
        assert!(err.contains(want), "case {i}: want `{want}` in: {err}");
        assert!(!err.contains("panicked"), "case {i}: {err}");
        assert!(
            err.contains(&format!("bad{i}.toml")),
            "case {i}: the file is named: {err}"
        );
        assert!(
            err.trim_end().lines().count() <= 6,
            "case {i}: a few lines, not {err}"
        );
    }
}

#[test]
fn bad_set_values_name_the_key_and_the_set() {
    for (sets, want) in [
        (
            &["controller.hinf.w9=1"][..],
            "controller.hinf.w9: unknown field",
        ),
        (&["plant.mass_scale=nope"], "plant.mass_scale: invalid type"),
        (&["plant.mass_scale=-1"], "plant.mass_scale: must be > 0"),
        (&["disturbance[7].value=1"], "out of range"),
        (&["disturbance.0.start_s=5.0005"], "disturbance[0].start_s"),
        (&["noequals"], "expected KEY=VALUE"),
        (&["a.b.c=1"], "a: unknown field"),
        (&["plant=[2.0]"], "plant: must be a table"),
        (
            &["path.kind=3"],
            "path.kind: invalid type: integer `3`, expected one of the words `circle` or `pieces`",
        ),
    ] {
        let mut args = vec!["validate", "circle"];
        for s in sets {
            args.push("--set");
            args.push(s);
        }
        let o = quadctl(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{sets:?}: {err}");
        assert!(err.contains(want), "{sets:?}: want `{want}` in: {err}");
        if want != "expected KEY=VALUE" && !want.contains("out of range") {
            assert!(
                err.contains("(set by --set"),
                "{sets:?}: the --set is named: {err}"
            );
        }
    }
}

#[test]
fn paper_refuses_to_override_the_keys_its_grid_varies() {
    for key in [
        "controller.kind=backstepping",
        "plant.mass_scale=2.0",
        "controller.integral_action=false",
    ] {
        let o = quadctl(&[
            "paper",
            "--out",
            temp_dir("paper-refuse").to_str().unwrap(),
            "--set",
            key,
        ]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("is set by the paper grid itself"),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn run_plot_draws_the_six_figures_of_a_run() {
    let out = temp_dir("plot");
    let o = quadctl(&[
        "run",
        "stretches",
        "--plot",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "duration_s=2.0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "path",
        "position",
        "position-error",
        "orientation",
        "orientation-error",
        "inputs",
    ] {
        assert_png(&out.join(format!("{name}.png")));
        assert_svg(&out.join(format!("{name}.svg")));
    }
}

#[test]
fn unreadable_and_non_utf8_files_are_refused() {
    let dir = temp_dir("unreadable");
    let bin = dir.join("bin.toml");
    std::fs::write(&bin, [0xff, 0xfe, 0x00]).unwrap();
    for (arg, want) in [
        (bin.to_str().unwrap().to_string(), "not valid UTF-8"),
        (
            dir.join("missing.toml").to_str().unwrap().to_string(),
            "cannot read",
        ),
        ("no-such-scenario".to_string(), "no built-in scenario"),
    ] {
        let o = quadctl(&["run", &arg, "--out", dir.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains(want), "{}", stderr(&o));
    }
    let o = quadctl(&["run"]);
    assert_eq!(o.status.code(), Some(2), "usage error");
}

#[test]
fn scenarios_and_show_list_and_print_the_built_ins() {
    let o = quadctl(&["scenarios"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("circle") && text.contains("stretches"));
    let o = quadctl(&["show", "stretches"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("[[path.piece]]"));
    assert_eq!(quadctl(&["show", "nope"]).status.code(), Some(2));
}

/// A PNG: signature, IHDR of the expected size, IEND at the end.
fn assert_png(path: &Path) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    assert_eq!((w, h), (1200, 900), "{}", path.display());
    assert_eq!(&b[b.len() - 8..b.len() - 4], b"IEND", "{}", path.display());
}

/// An SVG: one <svg> element, closed, with drawn lines and text in it.
fn assert_svg(path: &Path) {
    let t = std::fs::read_to_string(path).unwrap();
    let t = t.trim();
    assert!(
        t.starts_with("<svg") || t.starts_with("<?xml"),
        "{}",
        path.display()
    );
    assert!(t.ends_with("</svg>"), "{}", path.display());
    assert_eq!(t.matches("<svg").count(), 1);
    assert!(
        t.contains("<polyline") || t.contains("<path"),
        "{}: no lines",
        path.display()
    );
    assert!(t.contains("<text"), "{}: no text", path.display());
}

#[test]
fn paper_on_a_short_grid_writes_every_file_and_consistent_tables() {
    let out = temp_dir("paper");
    let o = quadctl(&[
        "paper",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "duration_s=6.0",
        "--set",
        "simulation.log_every=50",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Progress goes to stderr as plain lines when it is not a terminal.
    assert!(stderr(&o).contains("[1/"), "{}", stderr(&o));

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    for r in runs {
        let name = r["name"].as_str().unwrap();
        let dir = out.join("runs").join(name);
        for f in ["trace.csv", "metrics.json", "scenario.toml"] {
            assert!(dir.join(f).is_file(), "{name}/{f}");
        }
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap())
                .unwrap();
        for table in ["ise", "iadu", "final_max_error"] {
            assert_eq!(r["metrics"][table], m[table], "{name}: {table}");
        }
    }
    // Tables 1 and 2 are the stretches runs' metrics.
    let metrics = |run: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(out.join("runs").join(run).join("metrics.json")).unwrap(),
        )
        .unwrap()
    };
    let (mpc, bs) = (
        metrics("stretches-mpc-hinf"),
        metrics("stretches-backstepping"),
    );
    for k in ["x", "y", "z", "phi", "theta", "psi"] {
        assert_eq!(summary["table1_ise"][k]["mpc_hinf"], mpc["ise"][k]);
        assert_eq!(summary["table1_ise"][k]["backstepping"], bs["ise"][k]);
        let (p, b) = (
            mpc["ise"][k].as_f64().unwrap(),
            bs["ise"][k].as_f64().unwrap(),
        );
        let red = summary["table1_ise"][k]["reduction_pct"].as_f64().unwrap();
        assert!((red - 100.0 * (b - p) / b).abs() < 1e-9);
    }
    for k in ["thrust", "tau_phi", "tau_theta", "tau_psi"] {
        assert_eq!(summary["table2_iadu"][k]["mpc_hinf"], mpc["iadu"][k]);
        assert_eq!(summary["table2_iadu"][k]["backstepping"], bs["iadu"][k]);
    }
    assert!(
        summary["table1_ise"]["x"]["paper_mpc_hinf"]
            .as_f64()
            .unwrap()
            == 18.2883
    );
    let claims = summary["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 5);
    for c in claims {
        let v = c["verdict"].as_str().unwrap();
        assert!(v == "reproduced" || v == "not reproduced");
        assert!(!c["evidence"].as_str().unwrap().is_empty());
    }

    let figures: Vec<PathBuf> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let pngs: Vec<&PathBuf> = figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    let svgs: Vec<&PathBuf> = figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!((pngs.len(), svgs.len()), (12, 12));
    for p in &pngs {
        assert_png(p);
    }
    for s in &svgs {
        assert_svg(s);
    }
    for fig in [
        "fig03-path",
        "fig04-position",
        "fig05-position-error",
        "fig06-orientation",
        "fig07-orientation-error",
        "fig08-path",
        "fig09-position",
        "fig10-position-error",
        "fig11-orientation",
        "fig12-inputs",
    ] {
        assert!(
            out.join("figures").join(format!("{fig}.png")).is_file(),
            "{fig}"
        );
    }

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "Table 1: ISE",
        "Table 2: IADU",
        "The paper's claims",
        "figures/fig10-position-error.png",
        "18.2883",
        "30.05 %",
    ] {
        assert!(md.contains(needle), "report.md lacks {needle}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 12, "every figure inlined");
    assert!(
        !html.contains("<img") && !html.contains("src=\"http"),
        "self-contained"
    );
}
