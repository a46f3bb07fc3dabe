//! Control allocation (S27): from the controller's (U1, τ_b) to rotor-speed commands, built from
//! the **nominal** geometry and coefficients (a controller-side part; it never reads the
//! plant's perturbed values).
//!
//! | code | spec (S27) | meaning | unit |
//! | --- | --- | --- | --- |
//! | `matrix` | A | [U1, τ_b] = A f | – |
//! | `thrusts` | f | rotor thrusts | N |
//! | `rotor_speed_commands` | Ω_cmd,i = √(max(f_i, 0) / k_η) | | rad/s |
//!
//! ```text
//! A = [ 1 …            1          ]    τ_x = Σ r_i,y f_i,  τ_y = −Σ r_i,x f_i,
//!     [ r_1,y …        r_4,y       ]    τ_z = Σ s_i (k_m/k_η) f_i
//!     [ −r_1,x …       −r_4,x      ]
//!     [ s_1 k_m/k_η …  s_4 k_m/k_η ]
//! ```
//!
//! Every f is finally in [k_η Ω_min², k_η Ω_max²]. `clip` clips each f_i; `prioritized` gives
//! up yaw torque first, then collective thrust, and scales roll and pitch torque down only when
//! they are infeasible on their own (the order of PX4's mixer):
//! 1. f = A⁻¹ [U1, τ_b]; in range → done;
//! 2. β* = the largest β ∈ [0, 1] such that some collective c makes c a₀ + β f_rp feasible
//!    (a₀ = A⁻¹ e₁, f_rp = A⁻¹ [0, τ_x, τ_y, 0]); β* = 1 when roll/pitch are feasible alone;
//! 3. c* = U1 clamped to the interval of collectives feasible with β* f_rp;
//! 4. α* = the largest α ∈ [0, 1] with c* a₀ + β* f_rp + α f_yaw in range.
//!
//! Pure functions of the request: nothing is allocated.
//!
//! ## Example
//!
//! The paper's vehicle on four rotors (`+` layout, arm l = 0.21 m): a feasible request comes
//! back exactly, each Ω_cmd gives its f, and a yaw torque beyond reach is the first thing given
//! up by `prioritized`.
//!
//! ```
//! use nalgebra::Vector3;
//! use quadctl::model::allocation::{AllocationMode, Allocator};
//! use quadctl::model::presets::VehiclePreset;
//!
//! let rotors = VehiclePreset::Paper.rotors();
//! let allocator = Allocator::from_rotors(&rotors, AllocationMode::Prioritized)?;
//! let torque = Vector3::new(0.02, -0.01, 0.005); // τ_b [N·m]
//! let a = allocator.allocate(7.26, &torque);
//! assert!(!a.saturated);
//! assert!((a.thrust - 7.26).abs() < 1e-12 && (a.torque_body - torque).amax() < 1e-12);
//! // Rotor 2 at +y, rotor 4 at −y: τ_x = l (f₂ − f₄).
//! assert!((a.thrusts[1] - a.thrusts[3] - 0.02 / 0.21).abs() < 1e-12);
//! for i in 0..4 {
//!     let f = rotors.k_eta * a.rotor_speed_commands[i].powi(2);
//!     assert!((f - a.thrusts[i]).abs() < 1e-12);
//! }
//!
//! let b = allocator.allocate(7.26, &Vector3::new(0.0, 0.0, 1.0)); // τ_z of 1 N·m: too much
//! assert!(b.saturated && b.yaw_dropped);
//! assert!((b.thrust - 7.26).abs() < 1e-9 && b.torque_body.z > 0.0 && b.torque_body.z < 1.0);
//! # Ok::<(), quadctl::ConfigError>(())
//! ```

use super::rotor_geometry::{RotorGeometry, ROTORS};
use crate::error::{ConfigError, Rule};
use nalgebra::{Matrix4, Vector3, Vector4};

/// The allocation mode (`vehicle.allocation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AllocationMode {
    /// Each f_i clipped to its range (a naive mixer).
    #[default]
    Clip,
    /// Yaw dropped first, then collective; roll and pitch kept while feasible alone.
    Prioritized,
}

/// What an allocation returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Rotor-speed commands Ω_cmd [rad/s].
    pub rotor_speed_commands: Vector4<f64>,
    /// The rotor thrusts f after clipping \[N\] (nominal coefficients).
    pub thrusts: Vector4<f64>,
    /// Achieved collective thrust (A f)₁ \[N\].
    pub thrust: f64,
    /// Achieved body torque (A f)₂…₄ [N·m].
    pub torque_body: Vector3<f64>,
    /// The request was out of range (some f_i of A⁻¹ [U1, τ_b] outside its limits).
    pub saturated: bool,
    /// `prioritized` gave up part of the yaw torque.
    pub yaw_dropped: bool,
}

/// The allocation of one vehicle: A, A⁻¹ and the thrust range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocator {
    matrix: Matrix4<f64>,
    inverse: Matrix4<f64>,
    k_eta: f64,
    thrust_min: f64,
    thrust_max: f64,
    mode: AllocationMode,
}

/// A⁻¹ is accepted when ‖A‖ ‖A⁻¹‖ (max-abs norms) stays below this: a larger condition number
/// means a layout whose torque authority is numerically nil on some axis.
const MAX_CONDITION: f64 = 1e10;

impl Allocator {
    /// The allocation for `geometry` with the nominal thrust coefficient `k_eta` [N/(rad/s)²],
    /// drag-torque coefficient `k_m` [N·m/(rad/s)²] and speed range [`speed_min`, `speed_max`]
    /// [rad/s].
    ///
    /// # Errors
    /// Coefficients not finite or not > 0 (`vehicle.k_eta_n_s2`, `vehicle.k_m_n_m_s2`), a bad speed
    /// range (`vehicle.rotor_speed_min_rad_s`), a singular A, or a layout where pure collective
    /// thrust needs a non-positive thrust on some rotor (`vehicle.rotor_positions_m`).
    pub fn new(
        geometry: &RotorGeometry,
        k_eta: f64,
        k_m: f64,
        speed_min: f64,
        speed_max: f64,
        mode: AllocationMode,
    ) -> Result<Self, ConfigError> {
        use crate::error::check;
        check::positive("vehicle.k_eta_n_s2", k_eta)?;
        check::positive("vehicle.k_m_n_m_s2", k_m)?;
        check_speed_range(speed_min, speed_max)?;
        let matrix = allocation_matrix(geometry, k_m / k_eta);
        let singular = || {
            ConfigError::new(
                "vehicle.rotor_positions_m",
                Rule::Other(format!(
                    "the allocation matrix A of these rotor positions and spins is singular: {:?}",
                    matrix.as_slice()
                )),
            )
        };
        let inverse = matrix.try_inverse().ok_or_else(singular)?;
        if matrix.amax() * inverse.amax() > MAX_CONDITION || !inverse.iter().all(|v| v.is_finite())
        {
            return Err(singular());
        }
        if let Some(i) = (0..ROTORS).find(|&i| inverse[(i, 0)] <= 0.0) {
            return Err(ConfigError::new(
                "vehicle.rotor_positions_m",
                Rule::Other(format!(
                    "pure collective thrust needs a non-positive thrust on rotor {} (the centre \
                     of mass must lie inside the rotors)",
                    i + 1
                )),
            ));
        }
        Ok(Self {
            matrix,
            inverse,
            k_eta,
            thrust_min: k_eta * speed_min * speed_min,
            thrust_max: k_eta * speed_max * speed_max,
            mode,
        })
    }

    /// The allocation of a vehicle's nominal rotors (see [`Allocator::new`]).
    ///
    /// # Errors
    /// As [`Allocator::new`].
    pub fn from_rotors(
        rotors: &super::rotors::RotorParams,
        mode: AllocationMode,
    ) -> Result<Self, ConfigError> {
        Self::new(
            &rotors.geometry,
            rotors.k_eta,
            rotors.k_m,
            rotors.speed_min,
            rotors.speed_max,
            mode,
        )
    }

    /// A.
    pub fn matrix(&self) -> &Matrix4<f64> {
        &self.matrix
    }

    /// A⁻¹.
    pub fn inverse(&self) -> &Matrix4<f64> {
        &self.inverse
    }

    /// The range of each rotor thrust [k_η Ω_min², k_η Ω_max²] \[N\].
    pub fn thrust_range(&self) -> (f64, f64) {
        (self.thrust_min, self.thrust_max)
    }

    /// The wrench [U1 \[N\], τ_b \[N·m\]] that rotor speeds `speeds` \[rad/s\] give with the
    /// nominal coefficients: A (k_η Ω²) (S27 read backwards).
    pub fn wrench_of_speeds(&self, speeds: &Vector4<f64>) -> Vector4<f64> {
        self.matrix * speeds.map(|w| self.k_eta * w * w)
    }

    /// The mode.
    pub fn mode(&self) -> AllocationMode {
        self.mode
    }

    /// (S27) for the request U1 \[N\], τ_b [N·m] (body frame). A non-finite request gives NaN
    /// commands (never a limit value), so the simulator's non-finite check sees it.
    pub fn allocate(&self, thrust: f64, torque_body: &Vector3<f64>) -> Allocation {
        let request = Vector4::new(thrust, torque_body.x, torque_body.y, torque_body.z);
        if !request.iter().all(|v| v.is_finite()) {
            let nan = Vector4::repeat(f64::NAN);
            return Allocation {
                rotor_speed_commands: nan,
                thrusts: nan,
                thrust: f64::NAN,
                torque_body: Vector3::repeat(f64::NAN),
                saturated: true,
                yaw_dropped: false,
            };
        }
        let f = self.inverse * request;
        let saturated = !self.in_range(&f);
        let (f, yaw_dropped) = match (saturated, self.mode) {
            (false, _) => (f, false),
            (true, AllocationMode::Clip) => (f, false),
            (true, AllocationMode::Prioritized) => self.prioritize(&request),
        };
        // Rounding can leave f a few ulps outside its range; the clip makes "always in range"
        // hold exactly (and is the whole of `clip`).
        let f = f.map(|v| v.clamp(self.thrust_min, self.thrust_max));
        let achieved = self.matrix * f;
        Allocation {
            rotor_speed_commands: f.map(|v| (v.max(0.0) / self.k_eta).sqrt()),
            thrusts: f,
            thrust: achieved[0],
            torque_body: Vector3::new(achieved[1], achieved[2], achieved[3]),
            saturated,
            yaw_dropped,
        }
    }

    fn in_range(&self, f: &Vector4<f64>) -> bool {
        f.iter()
            .all(|&v| v >= self.thrust_min && v <= self.thrust_max)
    }

    /// Steps 2–4 of the module doc for an infeasible request.
    fn prioritize(&self, request: &Vector4<f64>) -> (Vector4<f64>, bool) {
        let (lo, hi) = (self.thrust_min, self.thrust_max);
        let a0: Vector4<f64> = self.inverse.column(0).into();
        let rp: Vector4<f64> =
            self.inverse.column(1) * request[1] + self.inverse.column(2) * request[2];
        let yaw: Vector4<f64> = self.inverse.column(3) * request[3];
        // Step 2: c a0_i + β rp_i ∈ [lo, hi] ∀i for some c ⇔ for all pairs (i, j)
        // (lo − β rp_i)/a0_i ≤ (hi − β rp_j)/a0_j, i.e. β (rp_j/a0_j − rp_i/a0_i) ≤ hi/a0_j − lo/a0_i
        // (a0 > 0 is checked at construction, so the right side is > 0).
        let mut beta: f64 = 1.0;
        for i in 0..ROTORS {
            for j in 0..ROTORS {
                let coefficient = rp[j] / a0[j] - rp[i] / a0[i];
                if coefficient > 0.0 {
                    beta = beta.min((hi / a0[j] - lo / a0[i]) / coefficient);
                }
            }
        }
        let beta = beta.max(0.0);
        let rp = if beta < 1.0 { rp * beta } else { rp };
        // Step 3: the interval of feasible collectives, and U1 clamped into it.
        let (mut c_lo, mut c_hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..ROTORS {
            c_lo = c_lo.max((lo - rp[i]) / a0[i]);
            c_hi = c_hi.min((hi - rp[i]) / a0[i]);
        }
        let c = if request[0] < c_lo {
            c_lo
        } else if request[0] > c_hi {
            c_hi
        } else {
            request[0]
        };
        let base = a0 * c + rp;
        // Step 4: as much yaw as the remaining room allows.
        let mut alpha: f64 = 1.0;
        for i in 0..ROTORS {
            if yaw[i] > 0.0 {
                alpha = alpha.min((hi - base[i]) / yaw[i]);
            } else if yaw[i] < 0.0 {
                alpha = alpha.min((lo - base[i]) / yaw[i]);
            }
        }
        let alpha = alpha.max(0.0);
        (base + yaw * alpha, alpha < 1.0)
    }
}

/// Ω_min ≥ 0 finite, Ω_max finite and > Ω_min.
pub(crate) fn check_speed_range(speed_min: f64, speed_max: f64) -> Result<(), ConfigError> {
    use crate::error::check;
    check::non_negative("vehicle.rotor_speed_min_rad_s", speed_min)?;
    check::positive("vehicle.rotor_speed_max_rad_s", speed_max)?;
    if speed_min >= speed_max {
        return Err(ConfigError::new(
            "vehicle.rotor_speed_min_rad_s",
            Rule::Other(format!(
                "must be < vehicle.rotor_speed_max_rad_s = {speed_max}, got {speed_min}"
            )),
        ));
    }
    Ok(())
}

/// A of (S27) for a geometry and the ratio k_m/k_η \[m\].
pub fn allocation_matrix(geometry: &RotorGeometry, torque_ratio: f64) -> Matrix4<f64> {
    let mut a = Matrix4::zeros();
    for (i, (r, s)) in geometry
        .positions()
        .iter()
        .zip(geometry.spins())
        .enumerate()
    {
        a[(0, i)] = 1.0;
        a[(1, i)] = r.y;
        a[(2, i)] = -r.x;
        a[(3, i)] = s * torque_ratio;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotor_geometry::RotorLayout;

    fn paper(mode: AllocationMode) -> Allocator {
        let g = RotorGeometry::from_layout(RotorLayout::Plus, 0.21).unwrap();
        Allocator::new(&g, 2.2222e-6, 5.42e-8, 0.0, 1500.0, mode).unwrap()
    }

    #[test]
    fn plus_layout_matrix_by_hand() {
        let a = *paper(AllocationMode::Clip).matrix();
        let k = 5.42e-8 / 2.2222e-6;
        // Rotor 2 at (0, l): τ_x = +l f_2; rotor 1 at (l, 0): τ_y = −l f_1.
        let expected = Matrix4::new(
            1.0, 1.0, 1.0, 1.0, 0.0, 0.21, 0.0, -0.21, -0.21, 0.0, 0.21, 0.0, k, -k, k, -k,
        );
        assert!((a - expected).amax() < 1e-15);
    }

    #[test]
    fn hover_request_gives_equal_speeds() {
        let a = paper(AllocationMode::Prioritized).allocate(0.74 * 9.81, &Vector3::zeros());
        let omega = (0.74 * 9.81 / 4.0 / 2.2222e-6f64).sqrt();
        for w in a.rotor_speed_commands.iter() {
            assert!((w - omega).abs() < 1e-9);
        }
        assert!(!a.saturated && !a.yaw_dropped);
    }

    #[test]
    fn yaw_is_dropped_first_then_collective() {
        let p = paper(AllocationMode::Prioritized);
        // Hover plus a yaw torque far beyond the ~0.18 N·m the rotors can give: yaw reduced,
        // thrust and roll/pitch kept.
        let a = p.allocate(7.0, &Vector3::new(0.1, -0.05, 1.0));
        assert!(a.saturated && a.yaw_dropped);
        assert!((a.thrust - 7.0).abs() < 1e-12);
        assert!((a.torque_body.x - 0.1).abs() < 1e-12 && (a.torque_body.y + 0.05).abs() < 1e-12);
        assert!(a.torque_body.z > 0.0 && a.torque_body.z < 1.0);
        // Too much thrust for this roll torque: collective reduced, roll kept exactly.
        let b = p.allocate(19.9, &Vector3::new(0.5, 0.0, 0.0));
        assert!(b.saturated && (b.torque_body.x - 0.5).abs() < 1e-12 && b.thrust < 19.9);
    }

    #[test]
    fn singular_and_off_centre_layouts_are_refused() {
        let r = |x: f64, y: f64| Vector3::new(x, y, 0.0);
        // All rotors on a line: no roll authority.
        let line = RotorGeometry::explicit(
            [r(-0.3, 0.0), r(-0.1, 0.0), r(0.1, 0.0), r(0.3, 0.0)],
            [1.0, -1.0, 1.0, -1.0],
        )
        .unwrap();
        let e = Allocator::new(&line, 1e-6, 1e-8, 0.0, 1000.0, AllocationMode::Clip).unwrap_err();
        assert_eq!(e.key, "vehicle.rotor_positions_m");
        // Equal spins: no yaw authority.
        let same = RotorGeometry::explicit(
            [r(1.0, 0.0), r(0.0, 1.0), r(-1.0, 0.0), r(0.0, -1.0)],
            [1.0, 1.0, 1.0, 1.0],
        )
        .unwrap();
        assert!(Allocator::new(&same, 1e-6, 1e-8, 0.0, 1000.0, AllocationMode::Clip).is_err());
        let g = RotorGeometry::from_layout(RotorLayout::X, 0.2).unwrap();
        assert_eq!(
            Allocator::new(&g, 1e-6, 1e-8, 1000.0, 1000.0, AllocationMode::Clip)
                .unwrap_err()
                .key,
            "vehicle.rotor_speed_min_rad_s"
        );
    }
}
