//! A path made of pieces (docs/scenario-file.md §3, `stretches`).
//!
//! Piece i covers [t_i, t_i + duration_i); the last one also covers its end instant, and after it
//! the path holds its end point with zero derivatives. `line`, `smooth` and `arc` start where the
//! previous piece ended; an `arc` takes its radius and start angle from that point and keeps its
//! z; a `step` jumps to `to_m` at its start and holds; `yaw_rad` on any piece steps ψr at the
//! piece's start and holds until another piece sets one. Within a piece the derivatives are the
//! piece's own (zero for hold and step, constant velocity for line, analytic for arc and smooth).
//!
//! Piece boundaries are integer plant-step counts; they are stored as `n as f64 * h`, so
//! comparing them with t_k = k h decides exactly as comparing k with n (see [`crate::grid`]).

use super::Path;
use crate::error::check;
use crate::error::{ParamError, Rule};
use crate::grid;
use crate::signals::Reference;
use nalgebra::{Vector2, Vector3};

/// `path.piece[i].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieceKind {
    /// Stay where the previous piece ended.
    Hold,
    /// Straight to `to_m` at constant velocity.
    Line,
    /// Circular arc about `center_m` (x, y) through `sweep_rad` (positive: counter-clockwise) at
    /// constant angular rate, at constant z.
    Arc,
    /// Jump to `to_m` at the piece's start, then hold.
    Step,
    /// To `to_m` along the minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.
    Smooth,
}
crate::error::word_enum!(PieceKind {
    Hold = "hold",
    Line = "line",
    Arc = "arc",
    Step = "step",
    Smooth = "smooth",
});

/// What a piece does, with the keys of its kind only.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "lowercase"))]
pub enum PieceShape {
    /// Stay where the previous piece ended.
    Hold,
    /// Straight to `to_m` \[m\] at constant velocity.
    Line {
        /// End point \[m\].
        to_m: [f64; 3],
    },
    /// Circular arc about `center_m` [x, y] \[m\] through `sweep_rad` \[rad\] (positive:
    /// counter-clockwise) at constant angular rate, at constant z.
    Arc {
        /// Centre [x, y] \[m\].
        center_m: [f64; 2],
        /// Sweep \[rad\].
        sweep_rad: f64,
    },
    /// Jump to `to_m` \[m\] at the piece's start, then hold.
    Step {
        /// The point jumped to \[m\].
        to_m: [f64; 3],
    },
    /// To `to_m` \[m\] along the minimum-jerk profile.
    Smooth {
        /// End point \[m\].
        to_m: [f64; 3],
    },
}

impl PieceShape {
    /// Which kind of piece.
    pub fn kind(&self) -> PieceKind {
        match self {
            PieceShape::Hold => PieceKind::Hold,
            PieceShape::Line { .. } => PieceKind::Line,
            PieceShape::Arc { .. } => PieceKind::Arc,
            PieceShape::Step { .. } => PieceKind::Step,
            PieceShape::Smooth { .. } => PieceKind::Smooth,
        }
    }
}

/// One `[[path.piece]]` table: the keys every kind takes, and its shape.
#[derive(Debug, Clone, Copy, PartialEq)]
// Read from a file through the scenario layer (`scenario::raw`, which implements `Deserialize`).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PieceConfig {
    /// What the piece does (`kind` and its keys).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub shape: PieceShape,
    /// Duration \[s\], > 0, a multiple of the plant step.
    pub duration_s: f64,
    /// ψr from this piece's start on \[rad\] (any kind).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub yaw_rad: Option<f64>,
}

impl PieceConfig {
    /// A piece of `shape` lasting `duration_s` \[s\], without a yaw of its own.
    pub fn new(shape: PieceShape, duration_s: f64) -> Self {
        Self {
            shape,
            duration_s,
            yaw_rad: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    Hold {
        at: Vector3<f64>,
    },
    Line {
        from: Vector3<f64>,
        to: Vector3<f64>,
    },
    Arc {
        center: Vector2<f64>,
        radius: f64,
        angle0: f64,
        sweep: f64,
        z: f64,
    },
    Smooth {
        from: Vector3<f64>,
        to: Vector3<f64>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    /// Start time t_i = n_i h [s].
    start: f64,
    /// End time [s] (start of the next piece).
    end: f64,
    shape: Shape,
    yaw: f64,
}

/// A validated path of pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct Pieces {
    pieces: Vec<Piece>,
}

impl Shape {
    /// Position, velocity, acceleration at normalised time τ ∈ [0, 1] of a piece of duration `d`.
    /// Position and its first four derivatives at τ = (t − t_i)/d ∈ [0, 1] of a piece lasting
    /// `d` \[s\]: [p, ṗ, p̈, p⁽³⁾, p⁽⁴⁾].
    fn eval(&self, tau: f64, d: f64) -> [Vector3<f64>; 5] {
        let zero = Vector3::zeros();
        match *self {
            Shape::Hold { at } => [at, zero, zero, zero, zero],
            Shape::Line { from, to } => {
                [from + (to - from) * tau, (to - from) / d, zero, zero, zero]
            }
            Shape::Arc {
                center,
                radius,
                angle0,
                sweep,
                z,
            } => {
                let rate = sweep / d;
                let (s, c) = (angle0 + sweep * tau).sin_cos();
                let (r3, r4) = (rate * rate * rate, rate * rate * rate * rate);
                [
                    Vector3::new(center.x + radius * c, center.y + radius * s, z),
                    Vector3::new(-radius * rate * s, radius * rate * c, 0.0),
                    Vector3::new(-radius * rate * rate * c, -radius * rate * rate * s, 0.0),
                    Vector3::new(radius * r3 * s, -radius * r3 * c, 0.0),
                    Vector3::new(radius * r4 * c, radius * r4 * s, 0.0),
                ]
            }
            Shape::Smooth { from, to } => {
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let s = 10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2;
                let s_dot = (30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2) / d;
                let s_ddot = (60.0 * tau - 180.0 * t2 + 120.0 * t3) / (d * d);
                let s_jerk = (60.0 - 360.0 * tau + 360.0 * t2) / (d * d * d);
                let s_snap = (-360.0 + 720.0 * tau) / (d * d * d * d);
                let delta = to - from;
                [
                    from + delta * s,
                    delta * s_dot,
                    delta * s_ddot,
                    delta * s_jerk,
                    delta * s_snap,
                ]
            }
        }
    }

    fn end_point(&self) -> Vector3<f64> {
        self.eval(1.0, 1.0)[0]
    }
}

impl Pieces {
    /// Builds the path from `start` \[m\] and `start_yaw` \[rad\]; durations are checked against the
    /// plant step `h` \[s\].
    ///
    /// # Errors
    /// The first bad value, named relative to the `[path]` table (`piece[2].duration_s`,
    /// `start_m[0]`; the scenario prefixes `path.`).
    pub fn new(
        start: Vector3<f64>,
        start_yaw: f64,
        configs: &[PieceConfig],
        h: f64,
    ) -> Result<Self, ParamError> {
        check::finite_all("start_m", start.as_slice())?;
        check::finite("start_yaw_rad", start_yaw)?;
        if configs.is_empty() {
            return Err(ParamError::new(
                "piece",
                Rule::Other("a path of kind \"pieces\" needs at least one [[path.piece]]".into()),
            ));
        }
        let mut pieces = Vec::with_capacity(configs.len());
        let mut point = start;
        let mut yaw = start_yaw;
        let mut steps_so_far: u64 = 0;
        for (i, c) in configs.iter().enumerate() {
            let key = |k: &str| format!("piece[{i}].{k}");
            check::positive(&key("duration_s"), c.duration_s)?;
            let n = grid::steps(&key("duration_s"), c.duration_s, h, "timing.plant_step_s")?;
            if n == 0 {
                return Err(ParamError::new(
                    key("duration_s"),
                    Rule::Other(format!(
                        "must be at least one plant step ({h} s), got {}",
                        c.duration_s
                    )),
                ));
            }
            if let Some(y) = c.yaw_rad {
                yaw = check::finite(&key("yaw_rad"), y)?;
            }
            let to = |to_m: &[f64; 3]| -> Result<Vector3<f64>, ParamError> {
                check::finite_all(&key("to_m"), to_m)?;
                Ok(Vector3::from(*to_m))
            };
            let shape = match &c.shape {
                PieceShape::Hold => Shape::Hold { at: point },
                PieceShape::Step { to_m } => Shape::Hold { at: to(to_m)? },
                PieceShape::Line { to_m } => Shape::Line {
                    from: point,
                    to: to(to_m)?,
                },
                PieceShape::Smooth { to_m } => Shape::Smooth {
                    from: point,
                    to: to(to_m)?,
                },
                PieceShape::Arc {
                    center_m,
                    sweep_rad,
                } => {
                    check::finite_all(&key("center_m"), center_m)?;
                    let center = Vector2::from(*center_m);
                    let sweep = check::finite(&key("sweep_rad"), *sweep_rad)?;
                    let offset = point.xy() - center;
                    let radius = offset.norm();
                    if radius <= 1e-9 {
                        return Err(ParamError::new(
                            key("center_m"),
                            Rule::Other(format!(
                                "the arc starts where the previous piece ends, ({}, {}), which is \
                                 its centre: the radius would be 0",
                                point.x, point.y
                            )),
                        ));
                    }
                    Shape::Arc {
                        center,
                        radius,
                        angle0: offset.y.atan2(offset.x),
                        sweep,
                        z: point.z,
                    }
                }
            };
            let start_steps = steps_so_far;
            steps_so_far += n;
            pieces.push(Piece {
                start: start_steps as f64 * h,
                end: steps_so_far as f64 * h,
                shape,
                yaw,
            });
            point = shape.end_point();
        }
        Ok(Self { pieces })
    }

    /// Total duration of the pieces \[s\].
    pub fn duration(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.end)
    }
}

impl Path for Pieces {
    fn sample(&self, t: f64) -> Reference {
        // The last piece whose start is ≤ t (the first one before its start).
        let i = self.pieces.iter().rposition(|p| t >= p.start).unwrap_or(0);
        let p = &self.pieces[i];
        let d = p.end - p.start;
        let last = i + 1 == self.pieces.len();
        if last && t > p.end {
            return Reference::hold(p.shape.end_point(), p.yaw);
        }
        let [position, velocity, acceleration, jerk, snap] =
            p.shape.eval(((t - p.start) / d).clamp(0.0, 1.0), d);
        Reference {
            position,
            velocity,
            acceleration,
            jerk,
            snap,
            yaw: p.yaw,
            yaw_rate: 0.0,
            yaw_acceleration: 0.0,
        }
    }
}
