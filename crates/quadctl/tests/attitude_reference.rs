//! The attitude loop (S20–S22) against docs/control.md's closed-form numbers and the independent
//! implementation in `tests/data/control.json` (`hinf`, `filter`).

mod common;
use common::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeController, AttitudeFilter, AttitudeInput, AttitudeReference, FilterKind, HinfAttitude,
    HinfGains, HinfTuning,
};
use quadctl::model::{EulerTrig, VehicleParams};

/// control.json's README: 1e-9 relative.
const REL_TOL: f64 = 1e-9;

#[test]
fn hinf_gains_at_hover_equal_control_md() {
    let v = VehicleParams::paper();
    let gains = HinfGains::new(&HinfTuning::default(), IntegralAction::On).unwrap();
    let terms = v
        .rotational_model()
        .terms(&EulerTrig::new(&Vector3::zeros()), &Vector3::zeros());
    let k = gains.feedback_matrices(&terms).unwrap();
    // docs/control.md §4: roll/pitch (K_D, K_P, K_I) = (143.9745, 3741.4837, 10000), yaw
    // (85.7734, 1828.8018, 4761.9048), printed to 4 decimals.
    let expect = [
        (143.9745, 3741.4837, 10000.0),
        (143.9745, 3741.4837, 10000.0),
        (85.7734, 1828.8018, 4761.9048),
    ];
    for (i, (kd, kp, ki)) in expect.iter().enumerate() {
        assert!(
            (k.k_d[(i, i)] - kd).abs() < 5e-5,
            "K_D[{i}] = {}",
            k.k_d[(i, i)]
        );
        assert!(
            (k.k_p[(i, i)] - kp).abs() < 5e-5,
            "K_P[{i}] = {}",
            k.k_p[(i, i)]
        );
        assert!(
            (k.k_i[(i, i)] - ki).abs() < 5e-5,
            "K_I[{i}] = {}",
            k.k_i[(i, i)]
        );
    }
    // Exact values from the definitions (S22) at C = 0, to 1e-9: a + 1/(ωu² I), …
    let a = (9.0f64 + 2.0 * 0.1 * 9.0).sqrt() / 0.1;
    for (i, inertia) in [0.004, 0.004, 0.0084].iter().enumerate() {
        let g = 1.0 / (1.5 * 1.5 * inertia);
        assert!((k.k_d[(i, i)] - (a + g)).abs() < 1e-9);
        assert!((k.k_p[(i, i)] - (90.0 + a * g)).abs() < 1e-9);
        assert!((k.k_i[(i, i)] - 90.0 * g).abs() < 1e-9);
    }
    assert!((k.k_d - Matrix3::from_diagonal(&k.k_d.diagonal())).amax() == 0.0);
    // The closed-loop poles: −1/(ωu² I) and the roots of ω1 s² + √(ω2²+2ω1ω3) s + ω3, printed in
    // docs/control.md to 5 digits; each is a root of s³ + K_D s² + K_P s + K_I.
    let (w1, w3) = (0.1, 9.0);
    let lin = (9.0f64 + 2.0 * w1 * w3).sqrt();
    let disc = (lin * lin - 4.0 * w1 * w3).sqrt();
    let slow = [(-lin - disc) / (2.0 * w1), (-lin + disc) / (2.0 * w1)];
    for (axis, printed) in [
        (0, [-111.11, -29.848, -3.0153]),
        (2, [-52.910, -29.848, -3.0153]),
    ] {
        let fast = -1.0 / (1.5 * 1.5 * [0.004, 0.004, 0.0084][axis]);
        for (exact, shown) in [fast, slow[0], slow[1]].iter().zip(printed) {
            assert!(
                (exact - shown).abs() < 1e-4 * shown.abs(),
                "{exact} vs {shown}"
            );
            let p = exact.powi(3)
                + k.k_d[(axis, axis)] * exact * exact
                + k.k_p[(axis, axis)] * exact
                + k.k_i[(axis, axis)];
            assert!(
                p.abs() < 1e-9 * exact.abs().powi(3).max(1e4),
                "residual {p} at {exact}"
            );
        }
    }
}

fn state() -> impl Strategy<Value = [f64; 15]> {
    proptest::array::uniform15(-1.0..1.0f64)
}

proptest! {
    #[test]
    fn hinf_law_equals_k_form(x in state()) {
        let v = VehicleParams::paper();
        let gains = HinfGains::new(&HinfTuning::default(), IntegralAction::On).unwrap();
        let eta = Vector3::new(x[0], x[1], 3.0 * x[2]);
        let eta_dot = Vector3::new(x[3], x[4], x[5]) * 3.0;
        let reference = AttitudeReference {
            eta: eta + Vector3::new(x[6], x[7], x[8]) * 0.3,
            eta_dot: Vector3::new(x[9], x[10], x[11]),
            eta_ddot: Vector3::new(x[12], x[13], x[14]) * 10.0,
        };
        let sigma = Vector3::new(x[8], x[9], x[10]) * 0.1;
        let terms = v.rotational_model().terms(&EulerTrig::new(&eta), &eta_dot);
        let e = eta - reference.eta;
        let e_dot = eta_dot - reference.eta_dot;
        let tau = gains.torque(&terms, &eta_dot, &reference, &e, &e_dot, &sigma);
        let k = gains.feedback_matrices(&terms).unwrap();
        let k_form = terms.mass * reference.eta_ddot + terms.coriolis * eta_dot
            - terms.mass * (k.k_d * e_dot + k.k_p * e + k.k_i * sigma);
        prop_assert!((tau - k_form).amax() <= 1e-12 * (1.0 + tau.amax()), "{} vs {}", tau, k_form);
    }
}

#[test]
fn hinf_law_matches_reference_vectors() {
    let data = vectors("control.json");
    let h = &data["hinf"];
    let tuning = HinfTuning {
        w1: f(&h["w1"]),
        w2: f(&h["w2"]),
        w3: f(&h["w3"]),
        wu: f(&h["wu"]),
    };
    let inertia = vec3(&h["inertia_kg_m2"]);
    let paper = VehicleParams::paper();
    let vehicle =
        VehicleParams::new(paper.mass(), paper.arm_length(), paper.gravity(), inertia).unwrap();
    let cases = h["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for (n, c) in cases.iter().enumerate() {
        let mut ctl =
            HinfAttitude::new(&vehicle, &tuning, f(&h["h_att_s"]), IntegralAction::On).unwrap();
        ctl.set_integral(vec3(&c["sigma"]));
        let input = AttitudeInput {
            eta: vec3(&c["eta"]),
            eta_dot: vec3(&c["eta_dot"]),
            reference: AttitudeReference {
                eta: vec3(&c["eta_r"]),
                eta_dot: vec3(&c["eta_r_dot"]),
                eta_ddot: vec3(&c["eta_r_ddot"]),
            },
            torque_saturated: [false; 3],
        };
        let tau = ctl.update(&input).unwrap();
        let d = max_rel_diff(tau.as_slice(), vec3(&c["tau_eta"]).as_slice(), 1e-3);
        assert!(d < REL_TOL, "case {n}: tau differs by {d:e} (rel)");
        let d = max_rel_diff(
            ctl.integral().as_slice(),
            vec3(&c["sigma_after"]).as_slice(),
            1e-6,
        );
        assert!(d < REL_TOL, "case {n}: sigma_after differs by {d:e}");
    }
}

#[test]
fn filter_matches_reference_vectors() {
    let data = vectors("control.json");
    let fv = &data["filter"];
    let filter = AttitudeFilter::new(
        FilterKind::ThirdOrder {
            omega: f(&fv["omega_rad_s"]),
        },
        f(&fv["h_att_s"]),
    )
    .unwrap();
    let d = max_rel_diff(
        filter.transition().transpose().as_slice(),
        mat3(&fv["Phi"]).transpose().as_slice(),
        1e-3,
    );
    assert!(d < REL_TOL, "Phi differs by {d:e}");
    let d = max_rel_diff(
        filter.input().as_slice(),
        vec3(&fv["Gamma"]).as_slice(),
        1e-6,
    );
    assert!(d < REL_TOL, "Gamma differs by {d:e}");

    let step = &fv["step_response"];
    assert_eq!(step["order"], "use then advance");
    let mut filter = filter;
    filter.reset(&vec3(&step["start"]));
    let command = vec3(&step["eta_c"]);
    let samples = step["samples"].as_array().unwrap();
    let mut k = 0;
    for s in samples {
        let want_k = s["k"].as_u64().unwrap();
        let mut used = filter.update(&command);
        while k < want_k {
            k += 1;
            used = filter.update(&command);
        }
        k += 1;
        for (got, key) in [
            (used.eta, "eta_r"),
            (used.eta_dot, "eta_r_dot"),
            (used.eta_ddot, "eta_r_ddot"),
        ] {
            let d = max_abs_diff(got.as_slice(), vec3(&s[key]).as_slice());
            let scale = vec3(&s[key]).amax().max(1e-9);
            assert!(
                d / scale < REL_TOL,
                "sample {want_k}: {key} differs by {d:e}"
            );
        }
    }
}

#[test]
fn filter_none_passes_the_command_through() {
    let mut f = AttitudeFilter::new(FilterKind::None, 0.001).unwrap();
    let r = f.update(&Vector3::new(0.1, 0.2, 0.3));
    assert_eq!(r, AttitudeReference::constant(Vector3::new(0.1, 0.2, 0.3)));
}

#[test]
fn hinf_refuses_non_finite_input_and_bad_tuning() {
    let v = VehicleParams::paper();
    let mut ctl = HinfAttitude::new(&v, &HinfTuning::default(), 0.001, IntegralAction::On).unwrap();
    let mut input = AttitudeInput {
        eta: Vector3::new(f64::NAN, 0.0, 0.0),
        eta_dot: Vector3::zeros(),
        reference: AttitudeReference::constant(Vector3::zeros()),
        torque_saturated: [false; 3],
    };
    assert!(ctl.update(&input).is_err());
    input.eta = Vector3::zeros();
    input.reference.eta_ddot[1] = f64::INFINITY;
    assert!(ctl.update(&input).is_err());
    assert_eq!(
        *ctl.integral(),
        Vector3::zeros(),
        "a refused update must not integrate"
    );
    let bad = HinfTuning {
        w1: 0.0,
        ..HinfTuning::default()
    };
    assert_eq!(
        HinfGains::new(&bad, IntegralAction::On).unwrap_err().name,
        "w1"
    );
}
