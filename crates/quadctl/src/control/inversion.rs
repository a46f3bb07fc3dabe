//! From virtual inputs to an attitude command (S19 steps 2–3), shared by the E-SSPC and the
//! backstepping position part.
//!
//! ū = [ūx, ūy] are the horizontal components of the thrust direction R(η) e3 (paper (43)):
//! ūx = cψ sθ cφ + sψ sφ, ūy = sψ sθ cφ − cψ sφ. With the **measured** yaw ψ they invert to
//!
//! ```text
//! φc = asin(sψ ūx − cψ ūy),   θc = atan2(cψ ūx + sψ ūy, √(1 − ūx² − ūy²))
//! ```
//!
//! Before inverting, ‖ū‖ is limited to sin(tilt_max), which bounds the total tilt
//! acos(cθ cφ) = asin‖ū‖ ≤ tilt_max and keeps the square root and the arcsine in their domains.

use super::PositionCommand;
use crate::error::ControlError;
use nalgebra::{Vector2, Vector3};

/// The result of (S19) steps 2–3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltCommand {
    /// φc \[rad\].
    pub roll: f64,
    /// θc \[rad\].
    pub pitch: f64,
    /// ū was scaled to the tilt limit.
    pub limited: bool,
}

/// Scales ū to length sin(`tilt_max`) if longer, then inverts paper (43) with the measured yaw
/// `psi` \[rad\]. A NaN in ū or ψ gives NaN angles (the guard of `position_command` refuses them).
pub fn tilt_command(u_bar: Vector2<f64>, psi: f64, tilt_max: f64) -> TiltCommand {
    let limit = tilt_max.sin();
    let norm = u_bar.norm();
    let (u, limited) = if norm > limit {
        (u_bar * (limit / norm), true)
    } else {
        (u_bar, false)
    };
    let (s, c) = psi.sin_cos();
    // ‖u‖ ≤ sin(tilt_max) < 1 here, so the arcsine and the square root are in their domains;
    // the clamp and `max(0.0)` only absorb rounding. A NaN in u still reaches both angles: the
    // clamp propagates it into asin, and it is the numerator of atan2.
    let cos_tilt = (1.0 - u.norm_squared()).max(0.0).sqrt();
    TiltCommand {
        roll: (s * u.x - c * u.y).clamp(-1.0, 1.0).asin(),
        pitch: (c * u.x + s * u.y).atan2(cos_tilt),
        limited,
    }
}

/// (S19) steps 2–4, shared by both position controllers: `u_bar` tilt-limited and inverted
/// with the measured yaw `psi` [rad], ψc = `yaw_ref` [rad] from the path, with the thrust U1 [N]
/// already clamped by the controller.
///
/// Guard: a non-finite U1 (`clamp_thrust` maps ±∞ to NaN) or angle — finite inputs can still
/// overflow with huge gains or errors — is an error, never a command; the caller then does not
/// advance its integrals.
pub(crate) fn position_command(
    controller: &'static str,
    thrust: f64,
    thrust_limited: bool,
    u_bar: Vector2<f64>,
    psi: f64,
    yaw_ref: f64,
    tilt_max: f64,
) -> Result<PositionCommand, ControlError> {
    let tilt = tilt_command(u_bar, psi, tilt_max);
    let attitude = Vector3::new(tilt.roll, tilt.pitch, yaw_ref);
    if !(thrust.is_finite() && attitude.iter().all(|v| v.is_finite())) {
        return Err(ControlError::NonFiniteOutput {
            controller,
            what: "U1 or attitude command",
        });
    }
    Ok(PositionCommand {
        thrust,
        attitude,
        thrust_limited,
        tilt_limited: tilt.limited,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_input_stays_nan() {
        let t = tilt_command(Vector2::new(f64::NAN, 0.0), 0.0, 0.5);
        assert!(t.roll.is_nan() && t.pitch.is_nan());
    }
}
