//! The design model (paper §2, docs/model.md §2): what the controllers know.
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `RotationalModel::mass_matrix` | M(η), paper (11) | M = Wᵀ J W (S4) | kg·m² |
//! | `RotationalModel::terms().coriolis` | C(η, η̇), paper (12) | Christoffel factorisation (S5) | kg·m²/s |
//! | `RotationalModel::mass_matrix_rate` | Ṁ | dM/dt along η̇ | kg·m²/s |
//! | `generalized_from_body_torque` | τ_η = Wᵀ τ_b | (S6) | N·m |
//! | `translational_acceleration` | ξ̈, paper (6)–(7) | (S3) | m/s² |
//!
//! # The Christoffel matrix in closed form for any J
//! W depends on φ and θ only, so ∂M/∂ψ = 0 and, with D_k = ∂M/∂η_k = Xₖ + Xₖᵀ,
//! Xₖ = (∂W/∂η_k)ᵀ J W, the Christoffel sum (S5) collapses to
//!
//! ```text
//! Ṁ = D_φ φ̇ + D_θ θ̇,    V = [D_φ η̇ | D_θ η̇ | 0] (columns),    C = ½ (Ṁ + V − Vᵀ)
//! ```
//!
//! (the first Christoffel term is Ṁ, the second has column j equal to D_j η̇, the third is its
//! transpose). Ṁ − 2C = Vᵀ − V is skew-symmetric by construction. This one mechanism serves the
//! diagonal J of the controllers and the full J of the plant comparisons; the printed entries of
//! (S5) for a diagonal J are an independent test reference.

use super::kinematics::EulerTrig;
use nalgebra::{Matrix3, Vector3};

/// The Lagrange–Euler rotational model M(η) η̈ + C(η, η̇) η̇ = τ_η (S4) for an inertia tensor J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationalModel {
    /// Inertia tensor J in the body frame [kg·m²]. Diagonal for the design model.
    inertia: Matrix3<f64>,
    /// [Ixx, Iyy, Izz] when J is diagonal: then the printed entries of (S4)–(S5) are used, a
    /// fifth of the arithmetic of the general formula (this is the controllers' hot path).
    diagonal: Option<Vector3<f64>>,
}

/// M and C evaluated at one (η, η̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationalTerms {
    /// M(η) = Wᵀ J W [kg·m²].
    pub mass: Matrix3<f64>,
    /// C(η, η̇), Christoffel (S5) [kg·m²/s].
    pub coriolis: Matrix3<f64>,
}

impl RotationalModel {
    /// The model of an inertia tensor J [kg·m²] (the caller guarantees symmetry).
    pub fn new(inertia: Matrix3<f64>) -> Self {
        let off_diagonal_zero = (0..3).all(|i| (0..3).all(|j| i == j || inertia[(i, j)] == 0.0));
        Self {
            inertia,
            diagonal: off_diagonal_zero.then(|| inertia.diagonal()),
        }
    }

    /// The model of the diagonal J = diag(Ixx, Iyy, Izz) [kg·m²] of the design model.
    pub fn diagonal(inertia: &Vector3<f64>) -> Self {
        Self::new(Matrix3::from_diagonal(inertia))
    }

    /// The inertia tensor J [kg·m²].
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// M(η) = Wᵀ J W (S4).
    #[inline]
    pub fn mass_matrix(&self, trig: &EulerTrig) -> Matrix3<f64> {
        let w = trig.euler_rate_matrix();
        w.transpose() * (self.inertia * w)
    }

    /// ∂M/∂φ and ∂M/∂θ, and M itself, sharing J W.
    #[inline]
    fn mass_and_partials(&self, trig: &EulerTrig) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
        let w = trig.euler_rate_matrix();
        let jw = self.inertia * w;
        let x_phi = trig.d_euler_rate_matrix_d_phi().transpose() * jw;
        let x_theta = trig.d_euler_rate_matrix_d_theta().transpose() * jw;
        (
            w.transpose() * jw,
            x_phi + x_phi.transpose(),
            x_theta + x_theta.transpose(),
        )
    }

    /// Ṁ = dM/dt along η̇ [kg·m²/s].
    pub fn mass_matrix_rate(&self, trig: &EulerTrig, eta_dot: &Vector3<f64>) -> Matrix3<f64> {
        let (_, d_phi, d_theta) = self.mass_and_partials(trig);
        d_phi * eta_dot[0] + d_theta * eta_dot[1]
    }

    /// M(η) and the Christoffel C(η, η̇) of (S5), in one pass: by the printed entries of (S4)
    /// and (S5) for a diagonal J, by the general formula otherwise.
    #[inline]
    pub fn terms(&self, trig: &EulerTrig, eta_dot: &Vector3<f64>) -> RotationalTerms {
        match self.diagonal {
            Some(j) => diagonal_terms(&j, trig, eta_dot),
            None => self.general_terms(trig, eta_dot),
        }
    }

    /// M and C by the general formula C = ½(Ṁ + V − Vᵀ), valid for any J (module docs).
    #[inline]
    pub fn general_terms(&self, trig: &EulerTrig, eta_dot: &Vector3<f64>) -> RotationalTerms {
        let (mass, d_phi, d_theta) = self.mass_and_partials(trig);
        let m_dot = d_phi * eta_dot[0] + d_theta * eta_dot[1];
        let v_phi = d_phi * eta_dot;
        let v_theta = d_theta * eta_dot;
        let v = Matrix3::from_columns(&[v_phi, v_theta, Vector3::zeros()]);
        RotationalTerms {
            mass,
            coriolis: 0.5 * (m_dot + v - v.transpose()),
        }
    }

    /// τ_η = M(η) η̈ + C(η, η̇) η̇ [N·m] (S4).
    pub fn generalized_torque(
        &self,
        eta: &Vector3<f64>,
        eta_dot: &Vector3<f64>,
        eta_ddot: &Vector3<f64>,
    ) -> Vector3<f64> {
        let t = self.terms(&EulerTrig::new(eta), eta_dot);
        t.mass * eta_ddot + t.coriolis * eta_dot
    }

    /// η̈ = M⁻¹ (τ_η − C η̇) [rad/s²]; `None` where M is singular (cos θ = 0).
    pub fn euler_acceleration(
        &self,
        eta: &Vector3<f64>,
        eta_dot: &Vector3<f64>,
        tau_eta: &Vector3<f64>,
    ) -> Option<Vector3<f64>> {
        let t = self.terms(&EulerTrig::new(eta), eta_dot);
        t.mass
            .cholesky()
            .map(|c| c.solve(&(tau_eta - t.coriolis * eta_dot)))
    }
}

/// M (S4) and the Christoffel C (S5) of a diagonal J = diag(Ixx, Iyy, Izz), entry by entry as
/// the spec prints them (a = Iyy − Izz).
#[inline]
fn diagonal_terms(j: &Vector3<f64>, t: &EulerTrig, eta_dot: &Vector3<f64>) -> RotationalTerms {
    let (ixx, iyy, izz) = (j.x, j.y, j.z);
    let (sf, cf, st, ct) = (t.s_phi, t.c_phi, t.s_theta, t.c_theta);
    let (fd, td, pd) = (eta_dot.x, eta_dot.y, eta_dot.z);
    let a = iyy - izz;
    let (sf2, cf2, ct2) = (sf * sf, cf * cf, ct * ct);
    let sfcf = sf * cf;
    let c2f = cf2 - sf2;
    let m13 = -ixx * st;
    let m23 = a * sfcf * ct;
    let mass = Matrix3::new(
        ixx,
        0.0,
        m13,
        0.0,
        iyy * cf2 + izz * sf2,
        m23,
        m13,
        m23,
        ixx * st * st + iyy * sf2 * ct2 + izz * cf2 * ct2,
    );
    let h_plus = 0.5 * ct * (ixx + a * c2f);
    let h_minus = 0.5 * ct * (ixx - a * c2f);
    let k = st * ct * (ixx - iyy * sf2 - izz * cf2);
    let coriolis = Matrix3::new(
        0.0,
        a * sfcf * td - h_plus * pd,
        -h_plus * td - a * sfcf * ct2 * pd,
        -a * sfcf * td + h_plus * pd,
        -a * sfcf * fd,
        h_plus * fd - k * pd,
        -h_minus * td + a * sfcf * ct2 * pd,
        -h_minus * fd - a * sfcf * st * td + k * pd,
        a * sfcf * ct2 * fd + k * td,
    );
    RotationalTerms { mass, coriolis }
}

/// τ_η = Wᵀ τ_b (S6): the generalised torque of a body torque [N·m].
#[inline]
pub fn generalized_from_body_torque(trig: &EulerTrig, tau_body: &Vector3<f64>) -> Vector3<f64> {
    trig.euler_rate_matrix().transpose() * tau_body
}

/// τ_b = W⁻ᵀ τ_η (S6, S9): the body torque of a generalised torque [N·m].
#[inline]
pub fn body_from_generalized_torque(trig: &EulerTrig, tau_eta: &Vector3<f64>) -> Vector3<f64> {
    trig.euler_rate_matrix_inverse().transpose() * tau_eta
}

/// ξ̈ of the design model (S3) [m/s²]: (U1 R(η) e3 − m g e3 + A_ξ) / m.
/// `thrust` U1 \[N\], `mass` m \[kg\], `gravity` g [m/s²], `force` A_ξ \[N\] in the inertial frame.
pub fn translational_acceleration(
    trig: &EulerTrig,
    thrust: f64,
    mass: f64,
    gravity: f64,
    force: &Vector3<f64>,
) -> Vector3<f64> {
    let thrust_dir = Vector3::new(
        trig.c_psi * trig.s_theta * trig.c_phi + trig.s_psi * trig.s_phi,
        trig.s_psi * trig.s_theta * trig.c_phi - trig.c_psi * trig.s_phi,
        trig.c_theta * trig.c_phi,
    );
    (thrust * thrust_dir - mass * gravity * Vector3::z() + force) / mass
}
