//! The dense dual active-set solver (S32) against the interior-point reference (clarabel) on
//! seeded random strictly convex QPs of the two shapes of the constrained E-SSPC (S30–S31):
//! 3 variables with 6–12 rows (height) and 20 variables with 80 polygon rows plus bounds (x–y).
//! The KKT residuals are computed by `qp::kkt`, independently of either solver.

use quadctl::qp::kkt::residuals;
use quadctl::qp::{
    ActiveSetSolver, ClarabelSolver, QpError, QpProblem, QpSolution, QpSolver, QpStatus,
};

/// Agreement of the two solvers in x, relative to max(1, ‖x‖∞) (S32).
const AGREEMENT: f64 = 1e-6;
/// KKT residual bound of the active-set solution (S32).
const KKT: f64 = 1e-9;

/// SplitMix64: a small, portable, seeded generator (the tests need no statistical quality).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// H = MᵀM + αI with M random (n × n), α ∈ [0.05, 1]: strictly convex, moderately conditioned.
fn random_hessian(p: &mut QpProblem, rng: &mut Rng) {
    let n = p.n();
    let m: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let alpha = rng.uniform(0.05, 1.0);
    for i in 0..n {
        for j in 0..=i {
            let mut s: f64 = (0..n).map(|k| m[k * n + i] * m[k * n + j]).sum();
            if i == j {
                s += alpha;
            }
            p.set_hessian(i, j, s);
        }
    }
}

/// Height shape: 3 variables, 6–12 random rows around a random feasible point, f pushing the
/// unconstrained minimiser out.
fn height_shape(rng: &mut Rng) -> QpProblem {
    let rows = 6 + rng.below(7);
    let mut p = QpProblem::new(3, 12).unwrap();
    p.set_size(3, rows).unwrap();
    random_hessian(&mut p, rng);
    for v in p.linear_mut() {
        *v = rng.uniform(-10.0, 10.0);
    }
    let feasible: Vec<f64> = (0..3).map(|_| rng.uniform(-1.0, 1.0)).collect();
    for i in 0..rows {
        let row: Vec<f64> = (0..3).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let at: f64 = row.iter().zip(&feasible).map(|(a, b)| a * b).sum();
        p.set_row(i, &row, at + rng.uniform(0.0, 1.0));
    }
    p
}

/// x–y shape: 20 variables as 10 pairs, each pair inside a regular octagon of radius ρ around a
/// random centre (80 rows), plus |xᵢ| ≤ b on the first `bounds` variables.
fn xy_shape(rng: &mut Rng, bounds: usize) -> QpProblem {
    let n = 20;
    let faces = 8;
    let m = 10 * faces + 2 * bounds;
    let mut p = QpProblem::new(n, 120).unwrap();
    p.set_size(n, m).unwrap();
    random_hessian(&mut p, rng);
    for v in p.linear_mut() {
        *v = rng.uniform(-5.0, 5.0);
    }
    let rho = rng.uniform(0.2, 1.0);
    let centre = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)];
    let mut row = vec![0.0; n];
    for j in 0..10 {
        for f in 0..faces {
            let a = 2.0 * std::f64::consts::PI * f as f64 / faces as f64;
            row.iter_mut().for_each(|v| *v = 0.0);
            row[2 * j] = a.cos();
            row[2 * j + 1] = a.sin();
            let bound = rho * (std::f64::consts::PI / faces as f64).cos()
                + a.cos() * centre[0]
                + a.sin() * centre[1];
            p.set_row(j * faces + f, &row, bound);
        }
    }
    let b = rng.uniform(0.3, 1.5);
    for i in 0..bounds {
        row.iter_mut().for_each(|v| *v = 0.0);
        row[i] = 1.0;
        p.set_row(10 * faces + 2 * i, &row, b + centre[i % 2]);
        row[i] = -1.0;
        p.set_row(10 * faces + 2 * i + 1, &row, b - centre[i % 2]);
    }
    p
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()))
        / scale
}

/// Solves with both solvers and checks agreement and KKT; returns the active-set solution.
fn check_against_reference(p: &QpProblem, label: &str) -> QpSolution {
    let mut active = ActiveSetSolver::new(p.n_max(), p.m_max(), 200).unwrap();
    let mut reference = ClarabelSolver::new(p.n_max(), p.m_max(), 200).unwrap();
    let a = active.solve(p, &[]).unwrap().clone();
    let r = reference.solve(p, &[]).unwrap();
    assert_eq!(a.status(), QpStatus::Optimal, "{label}");
    assert_eq!(r.status(), QpStatus::Optimal, "{label}");
    let k = residuals(p, a.x(), a.multipliers());
    assert!(k.max() <= KKT, "{label}: KKT residuals {k:?}");
    let diff = max_rel_diff(a.x(), r.x());
    let kr = residuals(p, r.x(), r.multipliers());
    assert!(
        diff <= AGREEMENT,
        "{label}: x differs by {diff:e} (clarabel KKT {kr:?}, {} iterations)",
        r.iterations()
    );
    a
}

#[test]
fn active_set_matches_clarabel_and_kkt_on_random_height_qps() {
    let mut rng = Rng(0x5EED_0001);
    let mut with_active = 0;
    for case in 0..150 {
        let p = height_shape(&mut rng);
        let a = check_against_reference(&p, &format!("height case {case}"));
        with_active += usize::from(!a.active().is_empty());
    }
    // The test means something only if constraints bind in most cases.
    assert!(
        with_active > 100,
        "only {with_active} cases had an active row"
    );
}

#[test]
fn active_set_matches_clarabel_and_kkt_on_random_xy_qps() {
    let mut rng = Rng(0x5EED_0002);
    let mut active_rows = 0;
    for case in 0..150 {
        let bounds = if case % 2 == 0 { 20 } else { 0 };
        let p = xy_shape(&mut rng, bounds);
        let a = check_against_reference(&p, &format!("xy case {case}"));
        active_rows += a.active().len();
    }
    assert!(
        active_rows > 150 * 3,
        "only {active_rows} active rows in all"
    );
}

#[test]
fn warm_start_from_the_solution_gives_the_same_x_in_no_more_iterations() {
    let mut rng = Rng(0x5EED_0003);
    let mut solver = ActiveSetSolver::new(20, 120, 200).unwrap();
    for case in 0..100 {
        let p = if case % 2 == 0 {
            height_shape(&mut rng)
        } else {
            xy_shape(&mut rng, 20)
        };
        let cold = solver.solve(&p, &[]).unwrap().clone();
        let warm = solver.solve(&p, cold.active()).unwrap();
        assert_eq!(warm.status(), QpStatus::Optimal);
        assert!(max_rel_diff(warm.x(), cold.x()) <= 1e-12, "case {case}");
        assert!(
            warm.iterations() <= cold.iterations(),
            "case {case}: warm {} > cold {}",
            warm.iterations(),
            cold.iterations()
        );
        if !cold.active().is_empty() {
            assert_eq!(
                warm.iterations(),
                0,
                "case {case}: the exact set needs none"
            );
        }
    }
}

#[test]
fn warm_start_on_a_perturbed_problem_is_correct_and_pays_on_the_whole() {
    // A sequence of nearby QPs, like successive samples: f drifts a little each time.
    let mut rng = Rng(0x5EED_0004);
    let mut solver = ActiveSetSolver::new(20, 120, 200).unwrap();
    let (mut cold_total, mut warm_total) = (0, 0);
    for case in 0..30 {
        let mut p = xy_shape(&mut rng, 20);
        let mut previous = solver.solve(&p, &[]).unwrap().active().to_vec();
        for _ in 0..10 {
            for v in p.linear_mut() {
                *v += rng.uniform(-0.2, 0.2);
            }
            let cold = solver.solve(&p, &[]).unwrap().clone();
            let warm = solver.solve(&p, &previous).unwrap();
            assert_eq!(warm.status(), QpStatus::Optimal);
            assert!(max_rel_diff(warm.x(), cold.x()) <= 1e-9, "case {case}");
            let k = residuals(&p, warm.x(), warm.multipliers());
            assert!(k.max() <= KKT, "case {case}: {k:?}");
            cold_total += cold.iterations();
            warm_total += warm.iterations();
            previous = warm.active().to_vec();
        }
    }
    assert!(
        warm_total < cold_total,
        "warm {warm_total} iterations vs cold {cold_total}"
    );
}

#[test]
fn a_bad_guess_is_not_forced_in() {
    // Guesses that break dual feasibility (rows inactive at the solution, whose multiplier on
    // the guessed set is negative), duplicates, out-of-range indices and dependent rows.
    let mut rng = Rng(0x5EED_0005);
    let mut solver = ActiveSetSolver::new(20, 120, 200).unwrap();
    for case in 0..60 {
        let mut p = xy_shape(&mut rng, 10);
        // Two more rows, copies (a dependent pair) of rows 0 and 1 scaled.
        let m = p.m();
        p.set_size(20, m + 2).unwrap();
        let (r0, d0) = (p.row(0).to_vec(), p.bound()[0]);
        let (r1, d1) = (p.row(1).to_vec(), p.bound()[1]);
        p.set_row(m, &r0.iter().map(|v| 2.0 * v).collect::<Vec<_>>(), 2.0 * d0);
        p.set_row(m + 1, &r1, d1);
        let cold = solver.solve(&p, &[]).unwrap().clone();
        let mut guess: Vec<usize> = (0..25).map(|_| rng.below(m + 2)).collect();
        guess.extend([0, m, 1, m + 1, 1, 7, 500]);
        let warm = solver.solve(&p, &guess).unwrap();
        assert_eq!(warm.status(), QpStatus::Optimal, "case {case}");
        assert!(max_rel_diff(warm.x(), cold.x()) <= 1e-9, "case {case}");
        let k = residuals(&p, warm.x(), warm.multipliers());
        assert!(k.max() <= KKT, "case {case}: {k:?}");
    }
}

#[test]
fn an_infeasible_set_is_reported_not_looped_on() {
    let mut rng = Rng(0x5EED_0006);
    let cap = 1000;
    for case in 0..40 {
        let mut p = xy_shape(&mut rng, 0);
        // Variable 0 ≥ 2 while its octagon keeps it within ρ + |centre| < 1.5.
        let m = p.m();
        p.set_size(20, m + 1).unwrap();
        let mut row = vec![0.0; 20];
        row[0] = -1.0;
        p.set_row(m, &row, -2.0);
        let mut solver = ActiveSetSolver::new(20, 120, cap).unwrap();
        let s = solver.solve(&p, &[]).unwrap();
        assert_eq!(s.status(), QpStatus::Infeasible, "case {case}");
        assert!(
            s.iterations() < 100,
            "case {case}: {} iterations",
            s.iterations()
        );
        assert!(s.x().iter().all(|v| v.is_finite()));
        let r = ClarabelSolver::new(20, 120, 200)
            .unwrap()
            .solve(&p, &[])
            .unwrap()
            .status();
        assert_eq!(r, QpStatus::Infeasible, "case {case}: clarabel");
    }
    // The smallest one: x ≤ −1 and x ≥ 1.
    let mut p = QpProblem::new(1, 2).unwrap();
    p.set_hessian(0, 0, 1.0);
    p.set_row(0, &[1.0], -1.0);
    p.set_row(1, &[-1.0], -1.0);
    let s = ActiveSetSolver::new(1, 2, 50)
        .unwrap()
        .solve(&p, &[])
        .unwrap()
        .clone();
    assert_eq!(s.status(), QpStatus::Infeasible);
}

#[test]
fn the_iteration_cap_stops_with_its_status_and_a_finite_iterate() {
    let mut rng = Rng(0x5EED_0007);
    let p = xy_shape(&mut rng, 20);
    let full = ActiveSetSolver::new(20, 120, 200)
        .unwrap()
        .solve(&p, &[])
        .unwrap()
        .clone();
    assert!(full.iterations() >= 3, "{} iterations", full.iterations());
    let mut capped = ActiveSetSolver::new(20, 120, 2).unwrap();
    let s = capped.solve(&p, &[]).unwrap();
    assert_eq!(s.status(), QpStatus::IterationLimit);
    assert_eq!(s.iterations(), 2);
    assert!(s.x().iter().all(|v| v.is_finite()));
    // The iterate satisfies the rows of its active set as equalities.
    for &i in s.active() {
        let cx: f64 = p.row(i).iter().zip(s.x()).map(|(a, b)| a * b).sum();
        assert!((cx - p.bound()[i]).abs() <= 1e-9);
    }
}

#[test]
fn bad_data_is_an_error() {
    let mut p = QpProblem::new(2, 1).unwrap();
    p.set_hessian(0, 0, 1.0);
    p.set_hessian(1, 1, -1.0);
    let mut s = ActiveSetSolver::new(2, 1, 10).unwrap();
    assert_eq!(s.solve(&p, &[]).unwrap_err(), QpError::NotPositiveDefinite);
    p.set_hessian(1, 1, 1.0);
    p.linear_mut()[0] = f64::NAN;
    assert!(matches!(s.solve(&p, &[]), Err(QpError::NonFinite(_))));
    let big = QpProblem::new(3, 1).unwrap();
    assert!(matches!(s.solve(&big, &[]), Err(QpError::TooLarge { .. })));
    assert!(ActiveSetSolver::new(2, 1, 0).is_err());
    assert!(QpProblem::new(0, 1).is_err());
}

#[test]
fn an_unconstrained_minimiser_is_the_newton_point() {
    // H = [[4, 1], [1, 3]], f = [1, 2]: x = −H⁻¹ f = −[1/11, 7/11] (by hand), no row active.
    let mut p = QpProblem::new(2, 1).unwrap();
    p.set_hessian(0, 0, 4.0);
    p.set_hessian(0, 1, 1.0);
    p.set_hessian(1, 1, 3.0);
    p.linear_mut().copy_from_slice(&[1.0, 2.0]);
    p.set_row(0, &[1.0, 1.0], 10.0);
    let s = ActiveSetSolver::new(2, 1, 10)
        .unwrap()
        .solve(&p, &[0])
        .unwrap()
        .clone();
    assert!((s.x()[0] + 1.0 / 11.0).abs() < 1e-15 && (s.x()[1] + 7.0 / 11.0).abs() < 1e-15);
    assert!(
        s.active().is_empty(),
        "the guessed inactive row was dropped"
    );
    // With x0 + x1 ≤ −1 binding: x = [0, −1] + λ… solved by hand: x = [−1/5, −4/5]... check KKT.
    p.set_row(0, &[1.0, 1.0], -1.0);
    let s = ActiveSetSolver::new(2, 1, 10)
        .unwrap()
        .solve(&p, &[])
        .unwrap()
        .clone();
    assert_eq!(s.active(), &[0]);
    let k = residuals(&p, s.x(), s.multipliers());
    assert!(k.max() < 1e-14, "{k:?}");
}
