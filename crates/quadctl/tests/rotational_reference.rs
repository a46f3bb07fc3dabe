//! The design model (S1–S6) against `tests/data/rotational.json` (sympy + numpy, independent of
//! quadctl), the printed Christoffel entries of (S5), and the identity Ṁ − 2C skew-symmetric.

mod common;
use common::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use quadctl::model::design::{body_from_generalized_torque, generalized_from_body_torque};
use quadctl::model::kinematics::{euler_rate_matrix, rotation};
use quadctl::model::{EulerTrig, RotationalModel};

/// The vectors' README: absolute tolerance 1e-12 (entries are of order 1e-3).
const VECTOR_TOL: f64 = 1e-12;

#[test]
fn kinematics_and_rotational_model_match_reference_vectors() {
    let cases = vectors("rotational.json");
    let cases = cases.as_array().unwrap();
    assert_eq!(cases.len(), 6);
    for case in cases {
        let name = case["case"].as_str().unwrap();
        let j = mat3(&case["J"]);
        let eta = vec3(&case["eta"]);
        let eta_dot = vec3(&case["eta_dot"]);
        let eta_ddot = vec3(&case["eta_ddot"]);
        let model = RotationalModel::new(j);
        let trig = EulerTrig::new(&eta);
        let terms = model.terms(&trig, &eta_dot);
        let check = |what: &str, got: &Matrix3<f64>, key: &str| {
            let d = max_abs_diff(
                got.transpose().as_slice(),
                mat3(&case[key]).transpose().as_slice(),
            );
            assert!(d <= VECTOR_TOL, "{name}: {what} differs by {d:e}");
        };
        check("R", &rotation(&eta), "R");
        check("W", &euler_rate_matrix(&eta), "W");
        check("M", &terms.mass, "M");
        check("C (Christoffel)", &terms.coriolis, "C_christoffel");
        check("Mdot", &model.mass_matrix_rate(&trig, &eta_dot), "Mdot");
        let tau = model.generalized_torque(&eta, &eta_dot, &eta_ddot);
        let d = max_abs_diff(tau.as_slice(), vec3(&case["tau_eta"]).as_slice());
        assert!(d <= VECTOR_TOL, "{name}: tau_eta differs by {d:e}");
        let omega = euler_rate_matrix(&eta) * eta_dot;
        let d = max_abs_diff(omega.as_slice(), vec3(&case["omega"]).as_slice());
        assert!(d <= VECTOR_TOL, "{name}: omega differs by {d:e}");
        if !case["C_printed_paper"].is_null() {
            // The printed factorisation gives the same vector C η̇ (spec README, typo 3).
            let printed = mat3(&case["C_printed_paper"]);
            let d = max_abs_diff(
                (printed * eta_dot).as_slice(),
                (terms.coriolis * eta_dot).as_slice(),
            );
            assert!(d <= VECTOR_TOL, "{name}: printed C η̇ differs by {d:e}");
            // ... but not the same matrix, by ½cθ(Ixx + (Iyy − Izz)cos2φ)·S(η̇) (spec README).
            let k =
                0.5 * eta[1].cos() * (j[(0, 0)] + (j[(1, 1)] - j[(2, 2)]) * (2.0 * eta[0]).cos());
            let s = eta_dot.cross_matrix();
            let diff = printed - terms.coriolis;
            let d = max_abs_diff(diff.as_slice(), (k * s).as_slice())
                .min(max_abs_diff(diff.as_slice(), (-k * s).as_slice()));
            assert!(
                d <= VECTOR_TOL,
                "{name}: printed − Christoffel is not ±k S(η̇): {d:e}"
            );
        }
    }
}

/// The entries of (S5) as printed in the spec, for a diagonal J.
fn christoffel_printed_in_spec(
    j: &Vector3<f64>,
    eta: &Vector3<f64>,
    ed: &Vector3<f64>,
) -> Matrix3<f64> {
    let (ixx, iyy, izz) = (j[0], j[1], j[2]);
    let a = iyy - izz;
    let (sf, cf) = eta[0].sin_cos();
    let (st, ct) = eta[1].sin_cos();
    let c2f = (2.0 * eta[0]).cos();
    let (fd, td, pd) = (ed[0], ed[1], ed[2]);
    Matrix3::new(
        0.0,
        a * sf * cf * td - 0.5 * ct * (ixx + a * c2f) * pd,
        -0.5 * ct * (ixx + a * c2f) * td - a * sf * cf * ct * ct * pd,
        -a * sf * cf * td + 0.5 * ct * (ixx + a * c2f) * pd,
        -a * sf * cf * fd,
        0.5 * ct * (ixx + a * c2f) * fd + st * ct * (iyy * sf * sf + izz * cf * cf - ixx) * pd,
        -0.5 * ct * (ixx - a * c2f) * td + a * sf * cf * ct * ct * pd,
        -0.5 * ct * (ixx - a * c2f) * fd - a * sf * cf * st * td
            + st * ct * (ixx - iyy * sf * sf - izz * cf * cf) * pd,
        a * sf * cf * ct * ct * fd + st * ct * (ixx - iyy * sf * sf - izz * cf * cf) * td,
    )
}

fn angles() -> impl Strategy<Value = Vector3<f64>> {
    (-1.4..1.4f64, -1.4..1.4f64, -3.1..3.1f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn rates() -> impl Strategy<Value = Vector3<f64>> {
    (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

proptest! {
    #[test]
    fn m_dot_minus_two_c_is_skew_symmetric(eta in angles(), eta_dot in rates(),
                                            ixy in -3e-4..3e-4f64, ixz in -3e-4..3e-4f64) {
        for j in [
            Matrix3::from_diagonal(&Vector3::new(0.004, 0.004, 0.0084)),
            Matrix3::new(0.004, -ixy, -ixz, -ixy, 0.005, -2e-4, -ixz, -2e-4, 0.0084),
        ] {
            let model = RotationalModel::new(j);
            let trig = EulerTrig::new(&eta);
            let n = model.mass_matrix_rate(&trig, &eta_dot) - 2.0 * model.terms(&trig, &eta_dot).coriolis;
            prop_assert!((n + n.transpose()).amax() < 1e-15);
        }
    }

    #[test]
    fn christoffel_equals_the_spec_closed_form_for_diagonal_inertia(eta in angles(), eta_dot in rates()) {
        let j = Vector3::new(0.004, 0.005, 0.0084);
        let c = RotationalModel::diagonal(&j).terms(&EulerTrig::new(&eta), &eta_dot).coriolis;
        prop_assert!((c - christoffel_printed_in_spec(&j, &eta, &eta_dot)).amax() < 1e-15);
    }

    #[test]
    fn diagonal_closed_form_equals_the_general_formula(eta in angles(), eta_dot in rates(),
                                                       jx in 0.002..0.01f64, jz in 0.002..0.02f64) {
        let model = RotationalModel::diagonal(&Vector3::new(jx, 0.005, jz));
        let trig = EulerTrig::new(&eta);
        let fast = model.terms(&trig, &eta_dot);
        let general = model.general_terms(&trig, &eta_dot);
        prop_assert!((fast.mass - general.mass).amax() < 1e-17);
        prop_assert!((fast.coriolis - general.coriolis).amax() < 1e-15);
    }

    #[test]
    fn m_dot_matches_finite_difference_of_m(eta in angles(), eta_dot in rates()) {
        let model = RotationalModel::new(Matrix3::new(0.004, -2e-4, -4e-4, -2e-4, 0.004, -3e-4, -4e-4, -3e-4, 0.0084));
        let d = 1e-6;
        let m = |e: Vector3<f64>| model.mass_matrix(&EulerTrig::new(&e));
        let fd = (m(eta + d * eta_dot) - m(eta - d * eta_dot)) / (2.0 * d);
        prop_assert!((model.mass_matrix_rate(&EulerTrig::new(&eta), &eta_dot) - fd).amax() < 1e-10);
    }

    #[test]
    fn generalised_and_body_torques_balance_power(eta in angles(), eta_dot in rates(), tau in rates()) {
        // (S6): τ_ηᵀ η̇ = τ_bᵀ ω, and the two maps are inverse.
        let trig = EulerTrig::new(&eta);
        let omega = trig.euler_rate_matrix() * eta_dot;
        let tau_b = body_from_generalized_torque(&trig, &tau);
        prop_assert!((tau.dot(&eta_dot) - tau_b.dot(&omega)).abs() < 1e-9 * (1.0 + tau.norm() * eta_dot.norm()) / trig.c_theta.abs());
        prop_assert!((generalized_from_body_torque(&trig, &tau_b) - tau).amax() < 1e-9 / trig.c_theta.abs());
    }
}
