//! Valid by construction: no sequence of public library calls panics or holds an invalid value.
//! Every public constructor below gets arbitrary `f64` — NaN, ±∞, ±0, subnormals, huge values
//! and `any::<f64>()` mixed with plausible ones — and must return an `Err` or a value whose
//! invariants hold (checked through its accessors), then survive a use on arbitrary inputs.
//!
//! The constructors driven:
//!
//! - model: [`VehicleParams::new`], [`PlantParams::new`], [`PlantParams::from_inertia`],
//!   [`PlantParams::nominal`], [`ActuatorLimits::new`] (then `apply`), [`EulerTrig::new`],
//!   [`RotorGeometry::from_layout`], [`RotorGeometry::explicit`], [`RotorPlant::new`] (then
//!   `clip_commands`), [`Allocator::new`] (then `allocate`), [`RigidBody::new`] (then `step`);
//! - control: [`CommandLimits::new`] (then `clamp_thrust`), [`AttitudeFilter::new`],
//!   [`AttitudeFilter::discretise`], [`HinfGains::new`], [`HinfAttitude::new`],
//!   [`Integrator::new`], [`AxisGains::new`], [`gain_match`], [`BacksteppingPosition::new`],
//!   [`BacksteppingAttitude::new`], [`AxisMpc::new`], [`Esspc::new`] (then one update each),
//!   [`tilt_command`];
//! - wind: [`DrydenTurbulence::new`], [`WindField::new`] (then `sample`),
//!   [`ContinuousFilter::first_order`], [`ContinuousFilter::second_order`] (then
//!   `discretise`, `stationary_covariance`);
//! - the baselines (in `no_panic_baselines.rs`);
//! - path: [`Circle::new`], [`Pieces::new`] (then `sample`);
//! - sim: [`Timing::new`], [`ValidityLimits::new`], [`ThinnedRows::new`],
//!   [`ColumnWriter::rows_for`].

use nalgebra::{Matrix3, Vector2, Vector3, Vector4};
use proptest::prelude::*;
use quadctl::control::backstepping::{
    gain_match, AxisGains, BacksteppingAttitude, BacksteppingGains, BacksteppingPosition,
};
use quadctl::control::esspc::{AxisDesign, AxisMpc, Terminal};
use quadctl::control::integrator::Integrator;
use quadctl::control::inversion::tilt_command;
use quadctl::control::{
    AttitudeController, AttitudeFilter, AttitudeInput, AttitudeReference, CommandLimits, Esspc,
    EsspcTuning, FilterKind, HinfAttitude, HinfGains, HinfTuning, IntegralAction,
    PositionController,
};
use quadctl::model::allocation::{AllocationMode, Allocator};
use quadctl::model::rotor_geometry::{RotorGeometry, RotorLayout};
use quadctl::model::rotors::{RotorParams, RotorPlant};
use quadctl::model::{
    ActuatorLimits, Disturbances, EulerTrig, PlantParams, PlantState, RigidBody, VehicleParams,
};
use quadctl::path::{Circle, PieceConfig, PieceShape, Pieces};
use quadctl::sim::termination::MAX_TILT;
use quadctl::sim::timing::MAX_STEPS;
use quadctl::sim::{ColumnWriter, ThinnedRows, Timing, ValidityLimits};
use quadctl::wind::dryden::ContinuousFilter;
use quadctl::wind::{DrydenParams, DrydenTurbulence, WindField, WindSpec};
use std::f64::consts::FRAC_PI_2;

mod arbitrary;
use arbitrary::*;

/// A value within `[lo, hi]`, or NaN.
fn within_or_nan(v: f64, lo: f64, hi: f64) -> bool {
    v.is_nan() || (lo <= v && v <= hi)
}

fn check_vehicle(v: &VehicleParams) {
    for x in [v.mass(), v.arm_length(), v.gravity()]
        .into_iter()
        .chain(v.inertia().iter().copied())
    {
        assert!(finite(x) && x > 0.0, "{v:?}");
    }
}

fn check_plant(p: &PlantParams) {
    assert!(finite(p.mass()) && p.mass() > 0.0, "{p:?}");
    assert!(finite(p.gravity()) && p.gravity() > 0.0, "{p:?}");
    let j = p.inertia();
    assert!(
        all_finite(j.iter()) && all_finite(p.inertia_inverse().iter()),
        "{p:?}"
    );
    assert!((0..3).all(|i| j[(i, i)] > 0.0), "{p:?}");
    assert!((j - j.transpose()).amax() <= 1e-15 * j.amax(), "{p:?}");
}

fn integral() -> impl Strategy<Value = IntegralAction> {
    prop::sample::select(vec![
        IntegralAction::Off,
        IntegralAction::On,
        IntegralAction::OnWithAntiWindup,
    ])
}

/// Times on a grid (so that `Timing::new` can succeed), or arbitrary ones.
fn timing_inputs() -> impl Strategy<Value = [f64; 4]> {
    prop_oneof![
        (
            prop::sample::select(vec![1e-3, 2e-3, 1e-4, 0.01, 1e-9]),
            1u64..5,
            1u64..60,
            0u64..20_000,
        )
            .prop_map(|(h, a, p, n)| [h, a as f64 * h, (a * p) as f64 * h, n as f64 * h]),
        [num(), num(), num(), num()],
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn vehicle_and_plant_params(
        v in vehicle(),
        scales in (num(), num()),
        cross in [num(), num(), num()],
        j in [num(), num(), num(), num(), num(), num(), num(), num(), num()],
        mg in (num(), num()),
    ) {
        if let Ok(v) = &v {
            check_vehicle(v);
            if let Ok(p) = PlantParams::new(v, scales.0, scales.1, cross) {
                check_plant(&p);
            }
            if let Ok(p) = PlantParams::nominal(v) {
                check_plant(&p);
            }
        }
        if let Ok(p) = PlantParams::from_inertia(mg.0, mg.1, Matrix3::from_row_slice(&j)) {
            check_plant(&p);
        }
    }

    #[test]
    fn actuator_limits_clamp_into_their_box(
        bounds in (num(), num(), vec3()),
        eta in vec3(),
        thrust in num(),
        torque in vec3(),
    ) {
        if let Ok(a) = ActuatorLimits::new(bounds.0, bounds.1, bounds.2) {
            prop_assert!(finite(a.thrust_min()) && finite(a.thrust_max()));
            prop_assert!(a.thrust_min() < a.thrust_max());
            prop_assert!(a.torque_max().iter().all(|&t| finite(t) && t > 0.0));
            let applied = a.apply(&EulerTrig::new(&eta), thrust, &torque);
            prop_assert!(within_or_nan(applied.thrust, a.thrust_min(), a.thrust_max()));
            for i in 0..3 {
                let t = a.torque_max()[i];
                prop_assert!(within_or_nan(applied.torque_body[i], -t, t));
            }
        }
    }

    #[test]
    fn command_limits_clamp_into_their_range(
        bounds in (num(), num(), num()),
        thrust in num(),
        u_bar in [num(), num()],
        psi in num(),
    ) {
        if let Ok(l) = CommandLimits::new(bounds.0, bounds.1, bounds.2) {
            prop_assert!(finite(l.thrust_min()) && finite(l.thrust_max()));
            prop_assert!(l.thrust_min() < l.thrust_max());
            prop_assert!(l.tilt_max() > 0.0 && l.tilt_max() < FRAC_PI_2);
            let (u1, _) = l.clamp_thrust(thrust);
            prop_assert!(within_or_nan(u1, l.thrust_min(), l.thrust_max()));
            let tilt = tilt_command(Vector2::from(u_bar), psi, l.tilt_max());
            prop_assert!(within_or_nan(tilt.roll, -FRAC_PI_2, FRAC_PI_2));
        }
        let _ = tilt_command(Vector2::from(u_bar), psi, bounds.2);
    }

    #[test]
    fn timing_counts_are_usable(t in timing_inputs(), k in any::<u64>()) {
        if let Ok(timing) = Timing::new(t[0], t[1], t[2], t[3]) {
            prop_assert!(finite(timing.plant_step()) && timing.plant_step() > 0.0);
            prop_assert!(timing.attitude_every() >= 1);
            prop_assert!(timing.position_every() >= timing.attitude_every());
            prop_assert_eq!(timing.position_every() % timing.attitude_every(), 0);
            prop_assert!((1..=MAX_STEPS).contains(&timing.steps()));
            prop_assert!(finite(timing.duration()) && timing.duration() > 0.0);
            prop_assert!(finite(timing.attitude_step()) && finite(timing.position_step()));
            // What the simulator computes at every step.
            let _ = (k % timing.attitude_every(), k % timing.position_every(), timing.time(k));
        }
    }

    #[test]
    fn validity_limits(e in num()) {
        if let Ok(l) = ValidityLimits::new(e) {
            prop_assert!(finite(l.max_position_error()) && l.max_position_error() > 0.0);
            prop_assert_eq!(l.max_tilt(), MAX_TILT);
        }
    }

    #[test]
    fn rotors_and_allocation(
        arm in num(),
        positions in [vec3(), vec3(), vec3(), vec3()],
        spins in [num(), num(), num(), num()],
        coefficients in [num(), num(), num(), num()],
        aero in [num(), num(), num(), num(), num(), num()],
        scale in num(),
        commands in [num(), num(), num(), num()],
        request in (num(), vec3()),
    ) {
        let layouts = [RotorLayout::Plus, RotorLayout::X].map(|l| RotorGeometry::from_layout(l, arm));
        let explicit = RotorGeometry::explicit(positions, spins);
        for g in layouts.iter().chain([&explicit]).flatten() {
            prop_assert!(g.positions().iter().all(|p| all_finite(p.iter())));
            prop_assert!(g.spins().iter().all(|&s| s == 1.0 || s == -1.0));
            let [k_eta, k_m, speed_min, speed_max] = coefficients;
            for mode in [AllocationMode::Clip, AllocationMode::Prioritized] {
                if let Ok(a) = Allocator::new(g, k_eta, k_m, speed_min, speed_max, mode) {
                    prop_assert!(all_finite(a.matrix().iter()) && all_finite(a.inverse().iter()));
                    let (lo, hi) = a.thrust_range();
                    prop_assert!(lo <= hi);
                    let out = a.allocate(request.0, &request.1);
                    prop_assert!(out.thrusts.iter().all(|&f| within_or_nan(f, lo, hi)));
                }
            }
            let rotors = RotorParams {
                geometry: *g,
                k_eta,
                k_m,
                speed_min,
                speed_max,
                motor_tau: aero[0],
                rotor_inertia: aero[1],
                k_d: aero[2],
                k_z: aero[3],
                k_h: aero[4],
                k_flap: aero[5],
                drag: Vector3::new(aero[0], aero[1], aero[2]),
            };
            let body = PlantParams::nominal(&VehicleParams::paper()).unwrap();
            if let Ok(plant) = RotorPlant::new(body, &rotors, scale, true) {
                prop_assert!(plant.rotors().validate().is_ok(), "{:?}", plant.rotors());
                let clipped = plant.clip_commands(&Vector4::from(commands));
                let r = plant.rotors();
                prop_assert!(clipped.iter().all(|&c| within_or_nan(c, r.speed_min, r.speed_max)));
            }
        }
    }

    #[test]
    fn ideal_plant_steps_without_panicking(
        v in valid_vehicle(),
        x in (vec3(), vec3(), vec3(), vec3()),
        u in (num(), vec3()),
        h in num(),
    ) {
        let plant = RigidBody::new(PlantParams::nominal(&v).unwrap_or_else(|_| {
            PlantParams::nominal(&VehicleParams::paper()).unwrap()
        }));
        let state = PlantState::from_euler(x.0, x.1, x.2, x.3);
        let input = ActuatorLimits::default().apply(&EulerTrig::new(&x.2), u.0, &u.1);
        let _ = plant.step(&state, &input, &Disturbances::default().wrench(0, 0.0), h);
    }

    #[test]
    fn attitude_controllers(
        v in valid_vehicle(),
        w in [num(), num(), num(), num()],
        h_att in num(),
        omega in num(),
        action in integral(),
        gains in [num(), num(), num()],
        m in measurement(),
        eta_r in vec3(),
    ) {
        let tuning = HinfTuning { w1: w[0], w2: w[1], w3: w[2], wu: w[3] };
        if let Ok(g) = HinfGains::new(&tuning, action) {
            prop_assert!(finite(g.a()) && finite(g.b()) && finite(g.wu_inv2()));
            prop_assert!(g.a() > 0.0 && g.b() >= 0.0 && g.wu_inv2() > 0.0);
        }
        let input = AttitudeInput {
            eta: m.eta,
            eta_dot: m.eta_dot,
            reference: AttitudeReference::constant(eta_r),
            torque_saturated: [false; 3],
        };
        if let Ok(mut c) = HinfAttitude::new(&v, &tuning, h_att, action) {
            let _ = c.update(&input);
        }
        for kind in [FilterKind::ThirdOrder { omega }, FilterKind::None] {
            if let Ok(mut f) = AttitudeFilter::new(kind, h_att) {
                prop_assert!(all_finite(f.transition().iter()) && all_finite(f.input().iter()));
                f.reset(&m.eta);
                let _ = f.current();
            }
        }
        let _ = AttitudeFilter::discretise(omega, h_att);
        if let Ok(i) = Integrator::new(h_att, action) {
            prop_assert!(i.value().iter().all(|&v| v == 0.0));
        }
        if let Ok(a) = AxisGains::new("phi", gains) {
            prop_assert!(finite(a.c1) && a.c1 > 0.0 && finite(a.c2) && a.c2 > 0.0);
            prop_assert!(finite(a.lambda) && a.lambda >= 0.0);
        }
        let b = BacksteppingGains { phi: gains, ..BacksteppingGains::default() };
        if let Ok(mut c) = BacksteppingAttitude::new(&v, &b, h_att, action) {
            let _ = c.update(&input);
        }
    }

    #[test]
    fn gain_matching(k in [num(), num(), num()]) {
        if let Some(g) = gain_match(k[0], k[1], k[2]) {
            prop_assert!(g.c1 > 0.0 && g.c2 > 0.0 && g.lambda >= 0.0);
        }
    }

    #[test]
    fn position_controllers(
        v in valid_vehicle(),
        q in [num(), num(), num()],
        r in num(),
        b_hover in num(),
        step in num(),
        horizons in (0usize..12, 0usize..12),
        terminal in prop::sample::select(vec![Terminal::Dare, Terminal::None]),
        action in integral(),
        limits in (num(), num(), num()),
        m in measurement(),
        s in path_sample(),
    ) {
        let design = AxisDesign {
            step,
            integral: action.enabled(),
            b_hover,
            q,
            r,
            horizon: horizons.0,
            control_horizon: horizons.1,
            terminal,
        };
        if let Ok(axis) = AxisMpc::new(&design) {
            for matrix in [axis.a(), axis.b(), axis.q(), axis.terminal_weight(), axis.f(), axis.g0()] {
                prop_assert!(all_finite(matrix.iter()), "{design:?}");
            }
            prop_assert!(finite(axis.r()) && axis.r() > 0.0);
            let _ = axis.optimal_sequence(1.0, &vec![1.0; axis.states()]);
        }
        let limits = CommandLimits::new(limits.0, limits.1, limits.2).unwrap_or_default();
        let mut tuning = EsspcTuning {
            terminal,
            ..EsspcTuning::default()
        };
        tuning.height.q = q;
        tuning.height.r = r;
        tuning.xy.q = [q[0], q[1], q[2], q[0], q[1], q[2]];
        tuning.xy.horizon = horizons.0;
        tuning.xy.control_horizon = horizons.1;
        if let Ok(mut c) = Esspc::new(&v, &tuning, &limits, step, action) {
            let _ = c.update(&m, &s);
        }
        let b = BacksteppingGains { x: q, y: q, z: q, ..BacksteppingGains::default() };
        if let Ok(mut c) = BacksteppingPosition::new(&v, &b, &limits, step, action) {
            let _ = c.update(&m, &s);
        }
    }

    #[test]
    fn wind(
        mean in vec3(),
        dryden in (num(), num(), num(), any::<u64>()),
        h in num(),
        filter in (num(), num()),
    ) {
        let params = DrydenParams {
            altitude: dryden.0,
            w20: dryden.1,
            min_airspeed: dryden.2,
            seed: dryden.3,
        };
        if let Ok(mut t) = DrydenTurbulence::new(&params, &mean, h) {
            prop_assert!(finite(t.airspeed()) && t.airspeed() > 0.0);
            let _ = t.next_velocity();
        }
        let spec = WindSpec { mean, gusts: Vec::new(), turbulence: Some(params) };
        if let Ok(mut w) = WindField::new(&spec, h) {
            let _ = w.sample(0, 0.0);
            let _ = w.sample(1, h);
        }
        for f in [
            ContinuousFilter::first_order(filter.0, filter.1),
            ContinuousFilter::second_order(filter.0, filter.1),
        ] {
            let _ = f.stationary_covariance();
            let _ = f.discretise(h);
        }
    }

    #[test]
    fn paths(
        circle in ([num(), num()], num(), num(), num(), num(), num()),
        start in vec3(),
        yaw in num(),
        to in [num(), num(), num()],
        duration in num(),
        sweep in num(),
        h in num(),
        t in num(),
    ) {
        use quadctl::path::Path;
        let (center, radius, z_mean, z_amplitude, period, yaw_c) = circle;
        if let Ok(c) = Circle::new(center, radius, z_mean, z_amplitude, period, yaw_c) {
            prop_assert!(all_finite(c.center().iter()) && c.radius() >= 0.0);
            prop_assert!(finite(c.period()) && c.period() > 0.0);
            prop_assert!(finite(c.z_mean()) && finite(c.z_amplitude()) && finite(c.yaw()));
            let _ = c.sample(t);
        }
        let configs = [
            PieceConfig::new(PieceShape::Line { to_m: to }, duration),
            PieceConfig::new(PieceShape::Arc { center_m: [to[0], to[1]], sweep_rad: sweep }, duration),
            PieceConfig::new(PieceShape::Smooth { to_m: to }, duration),
            PieceConfig::new(PieceShape::Hold, duration),
        ];
        if let Ok(p) = Pieces::new(start, yaw, &configs, h) {
            let _ = p.sample(t);
        }
    }

    #[test]
    fn row_counts(every in any::<u64>(), steps in any::<u64>()) {
        let _ = ThinnedRows::new(every, steps);
        let _ = ColumnWriter::rows_for(steps, every);
    }
}

/// A NaN limit is refused, never a silently disabled check (`x > NaN` is always false).
#[test]
fn a_nan_limit_is_refused() {
    let nan = f64::NAN;
    let torque = Vector3::new(2.0, 2.0, 2.0);
    let key = |e: quadctl::ConfigError| e.key;
    assert_eq!(
        key(ActuatorLimits::new(nan, 20.0, torque).unwrap_err()),
        "plant.thrust_min_n"
    );
    assert_eq!(
        key(ActuatorLimits::new(0.0, nan, torque).unwrap_err()),
        "plant.thrust_max_n"
    );
    assert_eq!(
        key(ActuatorLimits::new(0.0, 20.0, Vector3::new(2.0, nan, 2.0)).unwrap_err()),
        "plant.torque_max_n_m[1]"
    );
    assert_eq!(
        key(CommandLimits::new(nan, 20.0, 0.5).unwrap_err()),
        "controller.thrust_min_n"
    );
    assert_eq!(
        key(CommandLimits::new(0.0, nan, 0.5).unwrap_err()),
        "controller.thrust_max_n"
    );
    assert_eq!(
        key(CommandLimits::new(0.0, 20.0, nan).unwrap_err()),
        "controller.tilt_max_rad"
    );
    assert_eq!(
        key(ValidityLimits::new(nan).unwrap_err()),
        "termination.max_position_error_m"
    );
    assert_eq!(
        key(Timing::new(0.001, nan, 0.05, 1.0).unwrap_err()),
        "timing.attitude_step_s"
    );
    let e = ValidityLimits::new(nan).unwrap_err();
    assert_eq!(
        e.to_string(),
        "termination.max_position_error_m: must be a finite number, got NaN"
    );
}

/// The two panics of the old public fields are unreachable: an attitude step below the plant
/// step (which made `attitude_every` 0, a `k % 0`) and a thrust minimum above the maximum (an
/// `f64::clamp` with min > max) are refused by the constructors.
#[test]
fn the_old_panics_are_refused() {
    let e = Timing::new(0.001, 1e-13, 0.05, 1.0).unwrap_err();
    assert_eq!(e.key, "timing.attitude_step_s");
    let e = ActuatorLimits::new(30.0, 20.0, Vector3::new(2.0, 2.0, 2.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "plant.thrust_min_n: must be < plant.thrust_max_n = 20, got 30"
    );
    let e = CommandLimits::new(30.0, 20.0, 0.5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "controller.thrust_min_n: must be < controller.thrust_max_n = 20, got 30"
    );
}
