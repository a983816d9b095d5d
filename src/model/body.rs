//! Rigid bodies (docs/model.md §4): pose, point kinematics, and Newton–Euler dynamics about the
//! body's own CG with extra point masses (rope half-elements, payload) rigidly attached.

use super::Vec3;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

/// Number of state variables of a body: x (3), v (3), q (4: w, i, j, k), ω (3, body frame).
pub const BODY_STATES: usize = 13;

/// Mass properties of a body as built from the rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    /// The body's own mass (kg), CG at the body origin used by the state.
    pub mass_kg: f64,
    /// Inertia about the own CG, body axes (kg·m²).
    pub inertia_kg_m2: Matrix3<f64>,
    /// CG in body-reference coordinates (m): reference point = CG − R·cg.
    pub cg_ref_m: Vec3,
    /// Characteristic radius (m): the farthest attachment point from the CG, ≥ 1 cm.
    pub radius_m: f64,
}

/// Mass properties including attached point masses, about the own CG (body frame).
#[derive(Debug, Clone, Copy)]
pub struct MassProps {
    /// Total mass (kg).
    pub mass_kg: f64,
    /// Σ m_k·p_k of the point masses (kg·m), body frame.
    pub first_moment: Vec3,
    /// Inertia about the own CG including point masses (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl MassProps {
    pub fn of(body: &Body) -> MassProps {
        MassProps {
            mass_kg: body.mass_kg,
            first_moment: Vec3::zeros(),
            inertia: body.inertia_kg_m2,
        }
    }

    /// Attach a point mass `m` at `p` (relative to the own CG, body frame).
    pub fn add_point(&mut self, m: f64, p: &Vec3) {
        self.mass_kg += m;
        self.first_moment += m * p;
        self.inertia += m * (Matrix3::identity() * p.norm_squared() - p * p.transpose());
    }

    /// Composite CG offset from the own CG (m, body frame).
    pub fn cg_offset(&self) -> Vec3 {
        self.first_moment / self.mass_kg
    }
}

/// Kinematic state of a body read from the state vector.
#[derive(Debug, Clone, Copy)]
pub struct BodyKin {
    /// Own CG position in world (m).
    pub x: Vec3,
    /// Own CG velocity in world (m/s).
    pub v: Vec3,
    /// Attitude, body to world (normalised).
    pub q: UnitQuaternion<f64>,
    /// Rotation matrix body → world.
    pub rot: Matrix3<f64>,
    /// Angular velocity, body frame (rad/s).
    pub omega: Vec3,
}

impl BodyKin {
    /// Read from the 13 state numbers of a body.
    pub fn read(s: &[f64]) -> BodyKin {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(s[6], s[7], s[8], s[9]));
        BodyKin {
            x: Vec3::new(s[0], s[1], s[2]),
            v: Vec3::new(s[3], s[4], s[5]),
            q,
            rot: q.to_rotation_matrix().into_inner(),
            omega: Vec3::new(s[10], s[11], s[12]),
        }
    }

    /// World position and velocity of the point `rel` (relative to the own CG, body frame).
    pub fn point(&self, rel: &Vec3) -> (Vec3, Vec3) {
        let (p, v, _) = self.point_and_arm(rel);
        (p, v)
    }

    /// `point`, and the point's arm R·rel from the own CG (world, m), which a force applied
    /// there turns the body by.
    pub fn point_and_arm(&self, rel: &Vec3) -> (Vec3, Vec3, Vec3) {
        let arm = self.rot * rel;
        (self.x + arm, self.v + self.rot * self.omega.cross(rel), arm)
    }
}

/// Write a body's state.
pub fn write_state(s: &mut [f64], x: &Vec3, v: &Vec3, q: &UnitQuaternion<f64>, omega: &Vec3) {
    s[0..3].copy_from_slice(x.as_slice());
    s[3..6].copy_from_slice(v.as_slice());
    s[6] = q.w;
    s[7] = q.i;
    s[8] = q.j;
    s[9] = q.k;
    s[10..13].copy_from_slice(omega.as_slice());
}

/// Solve A·x = b for a symmetric 3×3 A, or `None` unless A is positive definite (its leading
/// minors positive, Sylvester's test). By the adjugate: one division and no square root,
/// where a Cholesky factorisation spends three of each in a chain (this runs for every body in
/// every derivative).
pub(crate) fn solve_positive_definite(a: &Matrix3<f64>, b: &Vec3) -> Option<Vec3> {
    let (a00, a01, a02) = (a[(0, 0)], a[(0, 1)], a[(0, 2)]);
    let (a11, a12, a22) = (a[(1, 1)], a[(1, 2)], a[(2, 2)]);
    let c00 = a11 * a22 - a12 * a12;
    let c01 = a02 * a12 - a01 * a22;
    let c02 = a01 * a12 - a02 * a11;
    let c11 = a00 * a22 - a02 * a02;
    let c12 = a01 * a02 - a00 * a12;
    let c22 = a00 * a11 - a01 * a01;
    let det = a00 * c00 + a01 * c01 + a02 * c02;
    // `!(x > 0)` so that a NaN fails the test too.
    if !(a00 > 0.0 && c22 > 0.0 && det > 0.0) {
        return None;
    }
    let adj = Matrix3::new(c00, c01, c02, c01, c11, c12, c02, c12, c22);
    Some(adj * b / det)
}

/// State derivative of a body (docs/model.md eqs. 6-9 written about the own CG with attached point
/// masses): given the total force (world) and the moment about the own CG (body frame),
/// including gravity and artificial loads, fill the 13 derivative numbers.
///
/// With r̄ the composite CG offset, a the own-CG acceleration (body frame) and α:
/// `M a − M [r̄]× α = Rᵀ F − M ω×(ω×r̄)` and `M [r̄]× a + I α = M_O − ω×(I ω)`.
///
/// If the 6×6 mass matrix is not positive definite the acceleration and angular acceleration
/// are NaN (the velocity and quaternion rates stay as they are).
pub fn derivative(
    kin: &BodyKin,
    props: &MassProps,
    force_w: &Vec3,
    moment_b: &Vec3,
    raw_q: &[f64],
    out: &mut [f64],
) {
    let m = props.mass_kg;
    let rbar = props.cg_offset();
    let w = kin.omega;
    let i = &props.inertia;
    let f_b = kin.rot.transpose() * force_w - m * w.cross(&w.cross(&rbar));
    let m_b = moment_b - w.cross(&(i * w));
    // The 6×6 system [[m·I, −S], [S, I]]·(a, α) = (f, M), S = m[r̄]×, solved by its Schur
    // complement onto α: the inertia about the composite CG, I + m[r̄]×², which is positive
    // definite exactly when the 6×6 matrix is (m > 0). Then a = (f + S·α)/m. A 3×3 Cholesky
    // in place of a 6×6 one: this runs for every body in every derivative. When the matrix is
    // not positive definite (a zero or negative mass, a singular inertia), the accelerations
    // are NaN, so the simulator's non-finite check rejects the step instead of integrating a
    // body at rest.
    let skew = rbar.cross_matrix() * m;
    let about_cg = i + skew * rbar.cross_matrix();
    let solved = (m > 0.0)
        .then(|| solve_positive_definite(&about_cg, &(m_b - skew * f_b / m)))
        .flatten()
        .map(|alpha| ((f_b + skew * alpha) / m, alpha));
    let (acc_b, alpha) = solved.unwrap_or_else(|| (Vec3::repeat(f64::NAN), Vec3::repeat(f64::NAN)));
    let acc_w = kin.rot * acc_b;
    out[0..3].copy_from_slice(kin.v.as_slice());
    out[3..6].copy_from_slice(acc_w.as_slice());
    // q̇ = ½ q ⊗ (0, ω), on the raw (unnormalised) quaternion of the stage.
    let (qw, qv) = (raw_q[0], Vec3::new(raw_q[1], raw_q[2], raw_q[3]));
    let dw = -0.5 * qv.dot(&w);
    let dv = 0.5 * (qw * w + qv.cross(&w));
    out[6] = dw;
    out[7] = dv.x;
    out[8] = dv.y;
    out[9] = dv.z;
    out[10..13].copy_from_slice(alpha.as_slice());
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};

    /// The 3×3 Schur-complement solve equals the dense 6×6 solve of the same equations, for a
    /// body with an offset CG, turning, under a force and a moment.
    #[test]
    fn the_schur_solve_equals_the_full_six_by_six_one() {
        let props = MassProps {
            mass_kg: 5.5,
            first_moment: Vec3::new(0.05, -0.01, 0.02),
            inertia: Matrix3::new(
                0.07, 0.004, -0.002, 0.004, 0.086, 0.001, -0.002, 0.001, 0.012,
            ),
        };
        let q = UnitQuaternion::from_euler_angles(0.3, -0.8, 1.1);
        let mut s = [0.0; BODY_STATES];
        write_state(
            &mut s,
            &Vec3::new(1.0, 2.0, 3.0),
            &Vec3::new(0.1, -0.2, 0.3),
            &q,
            &Vec3::new(0.5, -1.5, 0.7),
        );
        let kin = BodyKin::read(&s);
        let (force_w, moment_b) = (Vec3::new(3.0, -1.0, -50.0), Vec3::new(0.2, 0.7, -0.4));
        let mut out = [0.0; BODY_STATES];
        derivative(&kin, &props, &force_w, &moment_b, &s[6..10], &mut out);
        let (m, rbar, w) = (props.mass_kg, props.cg_offset(), kin.omega);
        let f_b = kin.rot.transpose() * force_w - m * w.cross(&w.cross(&rbar));
        let m_b = moment_b - w.cross(&(props.inertia * w));
        let skew = rbar.cross_matrix() * m;
        let mut a = Matrix6::<f64>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&props.inertia);
        let rhs = Vector6::new(f_b.x, f_b.y, f_b.z, m_b.x, m_b.y, m_b.z);
        let sol = a.lu().solve(&rhs).expect("regular");
        let acc_w = kin.rot * Vec3::new(sol[0], sol[1], sol[2]);
        for c in 0..3 {
            assert!(
                (out[3 + c] - acc_w[c]).abs() < 1e-12 * acc_w.norm(),
                "{out:?} {acc_w:?}"
            );
            assert!(
                (out[10 + c] - sol[3 + c]).abs() < 1e-12 * sol.norm(),
                "{out:?} {sol:?}"
            );
        }
    }

    /// The adjugate solve agrees with Cholesky on a positive definite matrix (to 1e-14 of the
    /// solution, condition number about 10), and refuses what Cholesky refuses: an indefinite
    /// matrix whose determinant is positive (two negative eigenvalues), a negative definite
    /// one, a singular one and a NaN.
    #[test]
    fn the_adjugate_solve_agrees_with_cholesky_and_refuses_what_it_refuses() {
        let a = Matrix3::new(
            0.07, 0.004, -0.002, 0.004, 0.086, 0.001, -0.002, 0.001, 0.012,
        );
        let b = Vec3::new(0.2, -0.7, 0.4);
        let x = solve_positive_definite(&a, &b).expect("positive definite");
        let y = a.cholesky().expect("positive definite").solve(&b);
        assert!((x - y).norm() < 1e-14 * y.norm(), "{x} {y}");
        let refused = [
            Matrix3::from_diagonal(&Vec3::new(-1.0, -2.0, 3.0)),
            Matrix3::from_diagonal(&Vec3::new(-1.0, -2.0, -3.0)),
            Matrix3::from_diagonal(&Vec3::new(1.0, 0.0, 3.0)),
            Matrix3::from_diagonal(&Vec3::new(1.0, f64::NAN, 3.0)),
        ];
        for m in refused {
            assert!(m.cholesky().is_none(), "{m}");
            assert!(solve_positive_definite(&m, &b).is_none(), "{m}");
        }
    }

    fn at_rest() -> BodyKin {
        BodyKin::read(&[
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ])
    }

    fn derivative_of(props: &MassProps) -> [f64; BODY_STATES] {
        let mut out = [0.0; BODY_STATES];
        let force_w = Vec3::new(0.0, 0.0, -9.81);
        derivative(
            &at_rest(),
            props,
            &force_w,
            &Vec3::zeros(),
            &[1.0, 0.0, 0.0, 0.0],
            &mut out,
        );
        out
    }

    #[test]
    fn regular_body_has_finite_acceleration() {
        let props = MassProps {
            mass_kg: 1.0,
            first_moment: Vec3::zeros(),
            inertia: Matrix3::identity(),
        };
        let out = derivative_of(&props);
        assert!(out.iter().all(|x| x.is_finite()));
        assert!((out[5] + 9.81).abs() < 1e-12);
    }

    #[test]
    fn singular_mass_matrix_gives_non_finite_derivative() {
        // A singular inertia (zero about z): the mass matrix is only semi-definite.
        let props = MassProps {
            mass_kg: 1.0,
            first_moment: Vec3::zeros(),
            inertia: Matrix3::from_diagonal(&Vec3::new(1.0, 1.0, 0.0)),
        };
        let out = derivative_of(&props);
        assert!(out[3..6].iter().all(|x| x.is_nan()), "{out:?}");
        assert!(out[10..13].iter().all(|x| x.is_nan()), "{out:?}");
        assert!(!out.iter().all(|x| x.is_finite()));
        // Zero mass: singular too.
        let massless = MassProps {
            mass_kg: 0.0,
            first_moment: Vec3::zeros(),
            inertia: Matrix3::identity(),
        };
        assert!(!derivative_of(&massless).iter().all(|x| x.is_finite()));
    }
}
