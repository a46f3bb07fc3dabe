//! Properties of the allocation (S27), on random requests: a feasible request round-trips; every
//! result is in range; `prioritized` keeps roll and pitch exactly whenever they are feasible on
//! their own.

use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;
use quadctl::model::allocation::{AllocationMode, Allocator};
use quadctl::model::rotor_geometry::{RotorGeometry, RotorLayout};

/// Round-trip tolerance [N or N·m]: A A⁻¹ u differs from u by rounding only (a few ulps of
/// 20 N).
const ROUND_TRIP: f64 = 1e-12;

const K_ETA: f64 = 2.2222e-6;
const K_M: f64 = 5.42e-8;
const SPEED_MIN: f64 = 100.0;
const SPEED_MAX: f64 = 1500.0;

fn allocators(mode: AllocationMode) -> Vec<Allocator> {
    let r = |x: f64, y: f64| Vector3::new(x, y, 0.0);
    let asymmetric = RotorGeometry::explicit(
        [r(0.25, 0.05), r(0.02, 0.2), r(-0.18, -0.03), r(0.01, -0.22)],
        [1.0, -1.0, 1.0, -1.0],
    )
    .unwrap();
    [
        RotorGeometry::from_layout(RotorLayout::Plus, 0.21).unwrap(),
        RotorGeometry::from_layout(RotorLayout::X, 0.17).unwrap(),
        asymmetric,
    ]
    .iter()
    .map(|g| Allocator::new(g, K_ETA, K_M, SPEED_MIN, SPEED_MAX, mode).unwrap())
    .collect()
}

fn fractions() -> impl Strategy<Value = [f64; 4]> {
    [0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64]
}

fn thrusts_in_range(a: &Allocator, fr: &[f64; 4]) -> Vector4<f64> {
    let (lo, hi) = a.thrust_range();
    Vector4::from_fn(|i, _| lo + fr[i] * (hi - lo))
}

/// Whether some collective c makes (c, τx, τy, 0) feasible: f = A⁻¹ [c, τx, τy, 0] is affine in c,
/// so each rotor's range gives an interval of c; feasible iff the intervals meet.
fn feasible_without_yaw(a: &Allocator, tx: f64, ty: f64) -> bool {
    let inverse = a
        .matrix()
        .try_inverse()
        .expect("an invertible allocation matrix");
    let f0 = inverse * Vector4::new(0.0, tx, ty, 0.0);
    let g = inverse * Vector4::new(1.0, 0.0, 0.0, 0.0);
    let (lo, hi) = a.thrust_range();
    let (mut c_min, mut c_max) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..4 {
        if g[i].abs() < 1e-15 {
            if f0[i] < lo || f0[i] > hi {
                return false;
            }
            continue;
        }
        let (c1, c2) = ((lo - f0[i]) / g[i], (hi - f0[i]) / g[i]);
        c_min = c_min.max(c1.min(c2));
        c_max = c_max.min(c1.max(c2));
    }
    c_min <= c_max
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn feasible_requests_round_trip(fr in fractions(), prioritized in any::<bool>()) {
        let mode = if prioritized { AllocationMode::Prioritized } else { AllocationMode::Clip };
        for a in allocators(mode) {
            let f = thrusts_in_range(&a, &fr);
            let u = a.matrix() * f;
            let out = a.allocate(u[0], &Vector3::new(u[1], u[2], u[3]));
            prop_assert!(!out.saturated && !out.yaw_dropped);
            prop_assert!((out.thrust - u[0]).abs() < ROUND_TRIP);
            prop_assert!((out.torque_body - Vector3::new(u[1], u[2], u[3])).amax() < ROUND_TRIP);
            // The commanded speeds give back those thrusts.
            let back = out.rotor_speed_commands.map(|w| K_ETA * w * w);
            prop_assert!((back - f).amax() < 1e-10);
        }
    }

    #[test]
    fn any_request_stays_in_range(
        u1 in -10.0..40.0f64, tx in -3.0..3.0f64, ty in -3.0..3.0f64, tz in -1.0..1.0f64,
        prioritized in any::<bool>(),
    ) {
        let mode = if prioritized { AllocationMode::Prioritized } else { AllocationMode::Clip };
        for a in allocators(mode) {
            let out = a.allocate(u1, &Vector3::new(tx, ty, tz));
            let (lo, hi) = a.thrust_range();
            prop_assert!(out.thrusts.iter().all(|&f| f >= lo && f <= hi), "{:?}", out.thrusts);
            prop_assert!(out.rotor_speed_commands.iter()
                .all(|&w| (SPEED_MIN - 1e-9..=SPEED_MAX + 1e-9).contains(&w)));
            // The achieved wrench is A f of the clipped f.
            let achieved = a.matrix() * out.thrusts;
            prop_assert!((achieved[0] - out.thrust).abs() < 1e-12);
        }
    }

    #[test]
    fn prioritized_keeps_roll_and_pitch_when_feasible_alone(
        fr in fractions(), u1 in -10.0..40.0f64, tz in -2.0..2.0f64,
    ) {
        for a in allocators(AllocationMode::Prioritized) {
            // Roll and pitch of an in-range f; ask for them with any thrust and any yaw.
            let f = thrusts_in_range(&a, &fr);
            let u = a.matrix() * f;
            // "Feasible on their own" means with the yaw given up (τz = 0) and some collective.
            // On the plus and x layouts that always holds for the roll and pitch of an in-range
            // f; on the asymmetric one roll/pitch and yaw are coupled, and f's roll and pitch
            // may need f's own yaw: skip those requests.
            if !feasible_without_yaw(&a, u[1], u[2]) {
                continue;
            }
            let out = a.allocate(u1, &Vector3::new(u[1], u[2], tz));
            prop_assert!((out.torque_body.x - u[1]).abs() < ROUND_TRIP, "{} vs {}", out.torque_body.x, u[1]);
            prop_assert!((out.torque_body.y - u[2]).abs() < ROUND_TRIP);
            // Yaw is never reversed nor amplified.
            prop_assert!(out.torque_body.z * tz >= -1e-12 && out.torque_body.z.abs() <= tz.abs() + 1e-12);
        }
    }
}

#[test]
fn clip_and_prioritized_differ_on_a_yaw_saturated_request() {
    let clip = &allocators(AllocationMode::Clip)[0];
    let prio = &allocators(AllocationMode::Prioritized)[0];
    let request = Vector3::new(0.2, 0.0, 0.5);
    let c = clip.allocate(7.26, &request);
    let p = prio.allocate(7.26, &request);
    assert!(c.saturated && p.saturated && p.yaw_dropped && !c.yaw_dropped);
    // Clipping loses roll torque; prioritizing keeps it.
    assert!((c.torque_body.x - 0.2).abs() > 1e-3, "{}", c.torque_body.x);
    assert!((p.torque_body.x - 0.2).abs() < ROUND_TRIP);
}
