//! Valid by construction, for the baselines (docs/se3.md, docs/px4.md, docs/indi.md): the
//! constructors of the Butterworth filters, INDI, the SE(3) and PX4 laws get arbitrary `f64`
//! (as in `no_panic.rs`) and must return an `Err` or a value whose invariants hold; then one
//! update each on arbitrary inputs, whose wrench must be finite and, for PX4, within its
//! thrust range.

use nalgebra::Matrix3;
use proptest::prelude::*;

mod arbitrary;
use arbitrary::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn baselines(
        v in valid_vehicle(),
        kp in [num(), num(), num()],
        k in [num(), num()],
        h in num(),
        cutoff in num(),
        limits in [num(), num()],
        p4 in [num(), num(), num(), num()],
        m in measurement(),
        r in path_sample(),
    ) {
        use quadctl::control::butterworth::{ButterworthCoefficients, LowPassDerivative};
        use quadctl::control::indi::Indi;
        use quadctl::control::px4::{Px4Control, Px4Gains, Px4Settings, RateLaw};
        use quadctl::control::se3::{Feedforward, Se3Control, Se3Gains, Se3Vehicle};
        use quadctl::control::Controller;
        if let Ok(c) = ButterworthCoefficients::new(cutoff, h) {
            prop_assert!(all_finite(c.values().iter()));
        }
        let _ = LowPassDerivative::new(cutoff, h).map(|mut d| d.update(&m.position));
        let inertia = Matrix3::from_diagonal(&v.inertia());
        let indi = Indi::new(cutoff, h, inertia, None).ok();
        let vehicle = Se3Vehicle { mass: v.mass(), gravity: v.gravity(), inertia };
        for ff in [Feedforward::None, Feedforward::Flatness] {
            if let Ok(g) = Se3Gains::new(kp, kp, k[0], k[1]) {
                prop_assert!(g.kp().iter().all(|x| finite(*x) && *x > 0.0));
                if let Ok(mut c) = Se3Control::new(g, ff, vehicle, indi.clone(), h) {
                    c.reset(&m);
                    if let Ok(quadctl::signals::Actuation::Wrench { thrust, torque }) = c.update(0.0, &m, &r) {
                        prop_assert!(finite(thrust) && all_finite(torque.iter()));
                    }
                }
            }
        }
        let settings = Px4Settings {
            position_period_s: p4[0],
            pos_p: kp,
            tilt_max_rad: p4[1],
            yaw_weight: p4[2],
            rate_d_cutoff_hz: p4[3],
            rate: if indi.is_some() { RateLaw::Indi } else { RateLaw::Pid },
            ..Px4Settings::default()
        };
        if let Ok(g) = Px4Gains::new(&settings, limits[0], limits[1], [1.0, 1.0, 0.5]) {
            let (lo, hi) = g.thrust_range();
            prop_assert!(finite(lo) && finite(hi) && lo >= 0.0 && lo < hi);
            if let Ok(mut c) = Px4Control::new(g, v.mass(), v.gravity(), h, indi.clone()) {
                c.reset(&m);
                if let Ok(quadctl::signals::Actuation::Wrench { thrust, torque }) = c.update(0.0, &m, &r) {
                    prop_assert!(finite(thrust) && all_finite(torque.iter()));
                    prop_assert!(thrust >= lo && thrust <= hi);
                }
            }
        }
    }

}
