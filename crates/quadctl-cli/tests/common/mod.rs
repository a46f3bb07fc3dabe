//! Helpers shared by the end-to-end tests of the `quadctl` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs the binary with `args`.
pub fn quadctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadctl"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A fresh empty folder under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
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

/// Its standard error, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The normative columns of `trace.csv`, in order (`docs/simulation.md`).
pub const COLUMNS: &str =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,r_rad_s,\
x_ref_m,y_ref_m,z_ref_m,phi_ref_rad,theta_ref_rad,psi_ref_rad,\
thrust_cmd_n,tau_phi_cmd_n_m,tau_theta_cmd_n_m,tau_psi_cmd_n_m,\
thrust_n,tau_x_n_m,tau_y_n_m,tau_z_n_m,\
phi_cmd_rad,theta_cmd_rad,psi_cmd_rad";

pub fn read_trace(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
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

/// A PNG: signature, IHDR of the expected size, IEND at the end.
pub fn assert_png(path: &Path) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    assert_eq!((w, h), (1200, 900), "{}", path.display());
    assert_eq!(&b[b.len() - 8..b.len() - 4], b"IEND", "{}", path.display());
}

/// An SVG: one <svg> element, closed, with drawn lines and text in it.
pub fn assert_svg(path: &Path) {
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

/// The parsed JSON file `dir/name`.
pub fn json(dir: &Path, name: &str) -> serde_json::Value {
    let p = dir.join(name);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
