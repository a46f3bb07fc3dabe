//! The E-SSPC (S13–S19) against docs/control.md, `tests/data/control.json` (`esspc`, `inversion`),
//! brute-force roll-outs of its model and the definition of its cost.

mod common;
use common::*;
use nalgebra::{DMatrix, DVector, Vector2};
use proptest::prelude::*;
use quadctl::control::esspc::dare::{dare_residual, solve_dare};
use quadctl::control::esspc::prediction::prediction_matrices;
use quadctl::control::esspc::{AxisDesign, AxisMpc, Esspc, EsspcTuning, Terminal};
use quadctl::control::inversion::tilt_command;
use quadctl::control::CommandLimits;
use quadctl::control::IntegralAction;
use quadctl::model::VehicleParams;

const DT: f64 = 0.05;

fn esspc(terminal: Terminal, integral: bool) -> Esspc {
    let tuning = EsspcTuning {
        terminal,
        ..EsspcTuning::default()
    };
    Esspc::new(
        &VehicleParams::paper(),
        &tuning,
        &CommandLimits::default(),
        DT,
        IntegralAction::new(integral, false),
    )
    .unwrap()
}

#[test]
fn hover_gains_with_dare_equal_control_md() {
    let c = esspc(Terminal::Dare, true);
    // docs/control.md (S18): height K = [11.82298, 5.57192, 11.18962]; one x–y axis
    // K = [0.95608, 0.72964, 0.42996] (ũ = −K x), printed to 5 decimals.
    let want_z = [11.82298, 5.57192, 11.18962];
    let want_xy = [0.95608, 0.72964, 0.42996];
    let kz = c.height().hover_gain();
    let kx = c.x_axis().hover_gain();
    let ky = c.y_axis().hover_gain();
    for i in 0..3 {
        assert!((kz[i] - want_z[i]).abs() < 1e-4, "Kz[{i}] = {}", kz[i]);
        assert!((kx[i] - want_xy[i]).abs() < 1e-4, "Kx[{i}] = {}", kx[i]);
        assert!((ky[i] - want_xy[i]).abs() < 1e-4, "Ky[{i}] = {}", ky[i]);
    }
    // The hover loop x(k+1) = (A − b K) x(k) is stable for each axis (spectral radius < 1).
    for ax in [c.height(), c.x_axis()] {
        let k = ax.hover_gain();
        let closed = ax.a() - ax.b() * k.transpose();
        let radius = closed
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        assert!(radius < 1.0, "spectral radius {radius}");
    }
}

#[test]
fn terminal_weights_gains_and_moves_match_reference_vectors() {
    let data = vectors("control.json");
    let v = &data["esspc"];
    assert_eq!(f(&v["position_step_s"]), DT);
    let mut c = esspc(Terminal::Dare, true);
    // control.json: 1e-9 relative, 1e-7 accepted for the DARE and the solve.
    let tol = 1e-7;

    let p = c.height().terminal_weight().clone();
    let d = max_rel_diff(
        p.transpose().as_slice(),
        dmat(&v["height"]["P_dare"]).transpose().as_slice(),
        1.0,
    );
    assert!(d < tol, "height P differs by {d:e}");
    let k = c.height().hover_gain();
    let d = max_rel_diff(
        k.as_slice(),
        dmat(&v["height"]["K_hover"]).row(0).transpose().as_slice(),
        1.0,
    );
    assert!(d < tol, "height K differs by {d:e}");

    // The 6-state x–y P is block-diagonal: one 3×3 block per axis.
    let p_xy = dmat(&v["xy"]["P_dare"]);
    let px = c.x_axis().terminal_weight();
    let py = c.y_axis().terminal_weight();
    let mut assembled = DMatrix::zeros(6, 6);
    assembled.view_mut((0, 0), (3, 3)).copy_from(px);
    assembled.view_mut((3, 3), (3, 3)).copy_from(py);
    let d = max_abs_diff(assembled.as_slice(), p_xy.as_slice()) / p_xy.amax();
    assert!(d < tol, "x–y P differs by {d:e}");
    let k_xy = dmat(&v["xy"]["K_hover"]);
    let kx = c.x_axis().hover_gain();
    for i in 0..3 {
        assert!((kx[i] - k_xy[(0, i)]).abs() < tol * k_xy.amax());
        assert!((kx[i] - k_xy[(1, 3 + i)]).abs() < tol * k_xy.amax());
        assert!(k_xy[(0, 3 + i)].abs() < 1e-12 && k_xy[(1, i)].abs() < 1e-12);
    }

    let m = 0.74;
    for mv in v["height"]["moves"].as_array().unwrap() {
        let x = dvec(&mv["x"]);
        let beta = f(&mv["cos_theta_cos_phi"]);
        let [u] = c.height_first_move(beta, x.as_slice());
        let want = f(&mv["u"][0]);
        assert!(
            (u - want).abs() < tol * want.abs().max(1.0),
            "height move {u} vs {want}"
        );
    }
    for mv in v["xy"]["moves"].as_array().unwrap() {
        let x = dvec(&mv["x"]);
        let beta = f(&mv["thrust_n"]) / (m * 9.81);
        let [ux, uy] = c.xy_first_moves(beta, &x.as_slice()[0..3], &x.as_slice()[3..6]);
        for (got, want) in [(ux, f(&mv["u"][0])), (uy, f(&mv["u"][1]))] {
            assert!(
                (got - want).abs() < tol * want.abs().max(1.0),
                "x–y move {got} vs {want}"
            );
        }
    }
}

/// Test-side access to the first moves through the public axis API.
trait Moves {
    fn height_first_move(&mut self, beta: f64, x: &[f64]) -> [f64; 1];
    fn xy_first_moves(&mut self, beta: f64, sx: &[f64], sy: &[f64]) -> [f64; 2];
}

impl Moves for Esspc {
    fn height_first_move(&mut self, beta: f64, x: &[f64]) -> [f64; 1] {
        let mut axis = self.height().clone();
        axis.first_moves(beta, [x], "test").unwrap()
    }
    fn xy_first_moves(&mut self, beta: f64, sx: &[f64], sy: &[f64]) -> [f64; 2] {
        let mut x = self.x_axis().clone();
        let mut y = self.y_axis().clone();
        let [ux] = x.first_moves(beta, [sx], "test").unwrap();
        let [uy] = y.first_moves(beta, [sy], "test").unwrap();
        // The shared two-column solve gives the same numbers as two separate ones.
        let [sx2, sy2] = x.first_moves(beta, [sx, sy], "test").unwrap();
        assert!((sx2 - ux).abs() < 1e-14 && (sy2 - uy).abs() < 1e-14);
        [ux, uy]
    }
}

fn axis(integral: bool, horizon: usize, control_horizon: usize, terminal: Terminal) -> AxisMpc {
    AxisMpc::new(&AxisDesign {
        step: DT,
        integral,
        b_hover: DT * 9.81,
        q: [26.0, 35.0, 20.0],
        r: 75.0,
        horizon,
        control_horizon,
        terminal,
    })
    .unwrap()
}

/// x(1…N2) by stepping the model with the moves `u` (held at the last one beyond Nu).
fn roll_out(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    x0: &DVector<f64>,
    u: &[f64],
    horizon: usize,
) -> Vec<DVector<f64>> {
    let mut x = x0.clone();
    (0..horizon)
        .map(|k| {
            let uk = u[k.min(u.len() - 1)];
            x = a * &x + b * uk;
            x.clone()
        })
        .collect()
}

/// The cost (S16) by roll-out: Σ x̂ᵀQx̂ + Σ ũᵀRũ + x̂(N2)ᵀ P x̂(N2), with B scaled by β.
fn cost(ax: &AxisMpc, beta: f64, x0: &DVector<f64>, u: &[f64], horizon: usize) -> f64 {
    let xs = roll_out(ax.a(), &(ax.b() * beta), x0, u, horizon);
    let mut j: f64 = xs.iter().map(|x| (x.transpose() * ax.q() * x)[0]).sum();
    j += u.iter().map(|v| v * ax.r() * v).sum::<f64>();
    let last = xs.last().unwrap();
    j + (last.transpose() * ax.terminal_weight() * last)[0]
}

#[test]
fn prediction_matrices_equal_a_brute_force_roll_out() {
    for (integral, n2, nu) in [(true, 10, 10), (true, 10, 4), (false, 7, 1), (true, 3, 2)] {
        let ax = axis(integral, n2, nu, Terminal::Dare);
        let n = ax.states();
        let (f, g) = prediction_matrices(ax.a(), ax.b(), n2, nu);
        assert_eq!((f.nrows(), f.ncols(), g.ncols()), (n * n2, n, nu));
        let x0 = DVector::from_fn(n, |i, _| 0.3 - 0.2 * i as f64);
        let u: Vec<f64> = (0..nu).map(|i| 0.1 * (i as f64 + 1.0).sin()).collect();
        let predicted = &f * &x0 + &g * DVector::from_column_slice(&u);
        for (j, x) in roll_out(ax.a(), ax.b(), &x0, &u, n2).iter().enumerate() {
            let d = (predicted.rows(j * n, n) - x).amax();
            assert!(
                d < 1e-13,
                "N2 = {n2}, Nu = {nu}: step {} differs by {d:e}",
                j + 1
            );
        }
        // The axis keeps the same F and G₀.
        assert_eq!(&f, ax.f());
        assert_eq!(&g, ax.g0());
    }
}

#[test]
fn closed_form_move_minimises_the_cost() {
    for (terminal, n2, nu) in [
        (Terminal::Dare, 10, 10),
        (Terminal::None, 10, 3),
        (Terminal::Dare, 5, 2),
    ] {
        let ax = axis(true, n2, nu, terminal);
        let x0 = DVector::from_column_slice(&[0.4, -0.3, 0.2]);
        let beta = 1.2;
        let u_star: Vec<f64> = ax
            .optimal_sequence(beta, x0.as_slice())
            .iter()
            .copied()
            .collect();
        let j_star = cost(&ax, beta, &x0, &u_star, n2);
        // Gradient by central differences vanishes (relative to the cost's scale).
        for i in 0..nu {
            let d = 1e-6;
            let mut up = u_star.clone();
            let mut dn = u_star.clone();
            up[i] += d;
            dn[i] -= d;
            let grad = (cost(&ax, beta, &x0, &up, n2) - cost(&ax, beta, &x0, &dn, n2)) / (2.0 * d);
            assert!(grad.abs() < 1e-6 * (1.0 + j_star), "∂J/∂u{i} = {grad:e}");
        }
        // Random perturbations raise the cost.
        let mut seed = 12345u64;
        for _ in 0..50 {
            let perturbed: Vec<f64> = u_star
                .iter()
                .map(|u| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    u + ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.02
                })
                .collect();
            assert!(cost(&ax, beta, &x0, &perturbed, n2) > j_star);
        }
        // The first move of the workspace solve is the first entry of the sequence.
        let mut ax2 = ax.clone();
        let [first] = ax2.first_moves(beta, [x0.as_slice()], "test").unwrap();
        assert!((first - u_star[0]).abs() < 1e-12);
    }
}

#[test]
fn dare_solutions_satisfy_the_equation() {
    for integral in [true, false] {
        for b2 in [DT / 0.74, DT * 9.81] {
            let ax = AxisMpc::new(&AxisDesign {
                step: DT,
                integral,
                b_hover: b2,
                q: [1.0, 0.8, 10.0],
                r: 0.05,
                horizon: 3,
                control_horizon: 3,
                terminal: Terminal::Dare,
            })
            .unwrap();
            let r = DMatrix::from_element(1, 1, ax.r());
            let res = dare_residual(ax.a(), ax.b(), ax.q(), &r, ax.terminal_weight());
            assert!(res <= 1e-9, "residual {res:e}");
        }
    }
    // The coupled 6-state x–y problem solved directly gives the block-diagonal of the axes.
    let c = esspc(Terminal::Dare, true);
    let mut a = DMatrix::zeros(6, 6);
    let mut b = DMatrix::zeros(6, 2);
    a.view_mut((0, 0), (3, 3)).copy_from(c.x_axis().a());
    a.view_mut((3, 3), (3, 3)).copy_from(c.x_axis().a());
    b[(1, 0)] = DT * 9.81;
    b[(4, 1)] = DT * 9.81;
    let q = DMatrix::from_diagonal(&DVector::from_column_slice(&[
        26.0, 35.0, 20.0, 26.0, 35.0, 20.0,
    ]));
    let r = DMatrix::from_diagonal(&DVector::from_column_slice(&[75.0, 75.0]));
    let p = solve_dare(&a, &b, &q, &r).unwrap();
    assert!(dare_residual(&a, &b, &q, &r, &p) <= 1e-9);
    assert!((p.view((0, 0), (3, 3)) - c.x_axis().terminal_weight()).amax() < 1e-9);
    assert!(p.view((0, 3), (3, 3)).amax() < 1e-9);
}

#[test]
fn slow_sampling_dare_converges() {
    // Δt = 1 ms puts the open-loop poles at 1; the doubling algorithm still converges.
    let ax = AxisMpc::new(&AxisDesign {
        step: 0.001,
        integral: true,
        b_hover: 0.001 * 9.81,
        q: [26.0, 35.0, 20.0],
        r: 75.0,
        horizon: 10,
        control_horizon: 10,
        terminal: Terminal::Dare,
    })
    .unwrap();
    let r = DMatrix::from_element(1, 1, ax.r());
    let res = dare_residual(ax.a(), ax.b(), ax.q(), &r, ax.terminal_weight());
    assert!(
        res <= 1e-9 * ax.terminal_weight().amax(),
        "residual {res:e}"
    );
}

#[test]
fn bad_tunings_are_rejected_with_their_keys() {
    let v = VehicleParams::paper();
    let limits = CommandLimits::default();
    let mut t = EsspcTuning::default();
    t.xy.control_horizon = 11;
    let e = Esspc::new(&v, &t, &limits, DT, IntegralAction::On).unwrap_err();
    assert_eq!(e.name, "xy.control_horizon");
    assert_eq!(
        e.to_string(),
        "xy.control_horizon: must be <= xy.horizon = 10, got 11"
    );
    let mut t = EsspcTuning::default();
    t.height.horizon = 0;
    t.height.control_horizon = 0;
    assert_eq!(
        Esspc::new(&v, &t, &limits, DT, IntegralAction::On)
            .unwrap_err()
            .name,
        "height.horizon"
    );
    let mut t = EsspcTuning::default();
    t.height.r = 0.0;
    assert_eq!(
        Esspc::new(&v, &t, &limits, DT, IntegralAction::On)
            .unwrap_err()
            .name,
        "height.r"
    );
    let mut t = EsspcTuning::default();
    t.xy.q[1] = -1.0;
    assert_eq!(
        Esspc::new(&v, &t, &limits, DT, IntegralAction::On)
            .unwrap_err()
            .name,
        "xy.q[1]"
    );
    // No weight on position or velocity: the DARE has no stabilising solution.
    let mut t = EsspcTuning::default();
    t.height.q = [0.0, 0.0, 0.0];
    assert_eq!(
        Esspc::new(&v, &t, &limits, DT, IntegralAction::On)
            .unwrap_err()
            .name,
        "terminal"
    );
}

#[test]
fn inversion_matches_reference_vectors() {
    let data = vectors("control.json");
    for c in data["inversion"].as_array().unwrap() {
        let u = Vector2::new(f(&c["u_bar"][0]), f(&c["u_bar"][1]));
        let t = tilt_command(u, f(&c["psi"]), f(&c["tilt_max"]));
        assert!((t.roll - f(&c["phi_c"])).abs() < 1e-12);
        assert!((t.pitch - f(&c["theta_c"])).abs() < 1e-12);
        assert_eq!(t.limited, c["limited"].as_bool().unwrap());
    }
}

proptest! {
    #[test]
    fn inversion_round_trips_and_honours_the_tilt_limit(
        phi in -0.45..0.45f64, theta in -0.45..0.45f64, psi in -3.1..3.1f64,
        ux in -1.0..1.0f64, uy in -1.0..1.0f64, tilt_max in 0.05..1.5f64,
    ) {
        // φ, θ, ψ → ū (paper (43)) → φc, θc recovers φ, θ when within the limit.
        let (sf, cf, st, sp, cp) = (phi.sin(), phi.cos(), theta.sin(), psi.sin(), psi.cos());
        let u = Vector2::new(cp * st * cf + sp * sf, sp * st * cf - cp * sf);
        let t = tilt_command(u, psi, 1.2);
        prop_assert!(!t.limited);
        prop_assert!((t.roll - phi).abs() < 1e-12 && (t.pitch - theta).abs() < 1e-12);
        // Any ū: the commanded total tilt acos(cθc cφc) stays within tilt_max.
        let t = tilt_command(Vector2::new(ux, uy), psi, tilt_max);
        let tilt = (t.pitch.cos() * t.roll.cos()).clamp(-1.0, 1.0).acos();
        prop_assert!(tilt <= tilt_max + 1e-12, "tilt {} > {}", tilt, tilt_max);
        prop_assert_eq!(t.limited, Vector2::new(ux, uy).norm() > tilt_max.sin());
    }
}

#[test]
fn error_model_matrices_are_those_of_s14() {
    // (S14): A1 = [[1, Δt, 0], [0, 1, 0], [Δt, 0, 1]]; B at hover: Δt/m (height), Δt g (x–y) on
    // row 2; without integral action A1 = [[1, Δt], [0, 1]].
    let c = esspc(Terminal::Dare, true);
    let a = DMatrix::from_row_slice(3, 3, &[1.0, DT, 0.0, 0.0, 1.0, 0.0, DT, 0.0, 1.0]);
    assert_eq!(c.height().a(), &a);
    assert_eq!(c.x_axis().a(), &a);
    assert_eq!(
        c.height().b(),
        &DMatrix::from_column_slice(3, 1, &[0.0, DT / 0.74, 0.0])
    );
    assert_eq!(
        c.x_axis().b(),
        &DMatrix::from_column_slice(3, 1, &[0.0, DT * 9.81, 0.0])
    );
    assert_eq!(
        c.x_axis().q(),
        &DMatrix::from_diagonal(&DVector::from_column_slice(&[26.0, 35.0, 20.0]))
    );
    let no_int = esspc(Terminal::Dare, false);
    assert_eq!(
        no_int.height().a(),
        &DMatrix::from_row_slice(2, 2, &[1.0, DT, 0.0, 1.0])
    );
    assert_eq!(
        no_int.x_axis().q(),
        &DMatrix::from_diagonal(&DVector::from_column_slice(&[26.0, 35.0]))
    );
    assert_eq!(no_int.height().states(), 2);
}
