//! Forms of a rotation: the paper's Cardan angles, the unit quaternion and the axis-angle.
//!
//! The paper composes `R = Rx(εX)·Ry(εY)·Rz(εZ)` with active rotations about the fixed axes:
//!
//! ```text
//!        ⎡ cY·cZ              −cY·sZ              sY     ⎤
//!    R = ⎢ cX·sZ + sX·sY·cZ    cX·cZ − sX·sY·sZ   −sX·cY ⎥
//!        ⎣ sX·sZ − cX·sY·cZ    sX·cZ + cX·sY·sZ    cX·cY ⎦
//! ```
//!
//! (The paper's printed `c1` has a sign typo; the matrix above is the one that reproduces its R.)
//!
//! ```
//! use procrustes::rotation::CardanAngles;
//! let e = CardanAngles { x: -0.26922283, y: 0.54034784, z: 89.37022846 };
//! let r = e.to_matrix();
//! assert!((r[(0, 1)] - -0.99989513).abs() < 5e-9);
//! let back = CardanAngles::from_matrix(&r);
//! assert!((back.z - e.z).abs() < 1e-12);
//! ```

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Below this |cos εY| the Cardan decomposition is at gimbal lock: εX and εZ are no longer
/// separable, and εX is set to 0.
pub const GIMBAL_LOCK_COS: f64 = 1e-9;

/// Cardan angles in degrees, `R = Rx(x)·Ry(y)·Rz(z)`; `y` lies in [−90°, 90°].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CardanAngles {
    /// εX, degrees.
    pub x: f64,
    /// εY, degrees.
    pub y: f64,
    /// εZ, degrees.
    pub z: f64,
}

impl CardanAngles {
    /// Decomposes a proper rotation matrix. At gimbal lock (|cos εY| < [`GIMBAL_LOCK_COS`]) εX is
    /// set to 0 and the whole turn about the common axis is put in εZ.
    pub fn from_matrix(r: &Matrix3<f64>) -> CardanAngles {
        let y = r[(0, 2)].clamp(-1.0, 1.0).asin();
        let (x, z) = if y.cos() < GIMBAL_LOCK_COS {
            (0.0, r[(1, 0)].atan2(r[(1, 1)]))
        } else {
            ((-r[(1, 2)]).atan2(r[(2, 2)]), (-r[(0, 1)]).atan2(r[(0, 0)]))
        };
        CardanAngles {
            x: x.to_degrees(),
            y: y.to_degrees(),
            z: z.to_degrees(),
        }
    }

    /// The rotation matrix `Rx(x)·Ry(y)·Rz(z)`.
    pub fn to_matrix(&self) -> Matrix3<f64> {
        let axis = |v: Vector3<f64>, deg: f64| {
            *Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(v), deg.to_radians())
                .matrix()
        };
        axis(Vector3::x(), self.x) * axis(Vector3::y(), self.y) * axis(Vector3::z(), self.z)
    }

    /// Whether εX and εZ are inseparable (εY = ±90°).
    pub fn is_gimbal_locked(&self) -> bool {
        self.y.to_radians().cos() < GIMBAL_LOCK_COS
    }

    /// The matrix `E` with `ω = E·ε̇`: how small changes of the angles (radians) turn the frame
    /// about A's axes. Its determinant is cos εY.
    pub(crate) fn rate_matrix(&self) -> Matrix3<f64> {
        let (sx, cx) = self.x.to_radians().sin_cos();
        let (sy, cy) = self.y.to_radians().sin_cos();
        Matrix3::new(1.0, 0.0, sy, 0.0, cx, -sx * cy, 0.0, sx, cx * cy)
    }
}

/// A unit quaternion `w + x·i + y·j + z·k` with `w ≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// Scalar part.
    pub w: f64,
    /// i component.
    pub x: f64,
    /// j component.
    pub y: f64,
    /// k component.
    pub z: f64,
}

impl Quaternion {
    /// The quaternion of a proper rotation matrix, sign chosen so that `w ≥ 0`.
    pub fn from_matrix(r: &Matrix3<f64>) -> Quaternion {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        Quaternion {
            w: s * q.w,
            x: s * q.i,
            y: s * q.j,
            z: s * q.k,
        }
    }
}

/// A rotation as a unit axis and an angle in degrees, in [0°, 180°].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisAngle {
    /// Unit axis; `[0, 0, 1]` by convention when the angle is 0.
    pub axis: [f64; 3],
    /// Angle about the axis, degrees.
    pub angle: f64,
}

impl AxisAngle {
    /// The axis-angle of a quaternion with `w ≥ 0`.
    pub fn from_quaternion(q: &Quaternion) -> AxisAngle {
        let v = Vector3::new(q.x, q.y, q.z);
        let s = v.norm();
        if s == 0.0 {
            return AxisAngle {
                axis: [0.0, 0.0, 1.0],
                angle: 0.0,
            };
        }
        AxisAngle {
            axis: [v.x / s, v.y / s, v.z / s],
            angle: (2.0 * s.atan2(q.w)).to_degrees(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).amax() <= tol
    }

    #[test]
    fn matrix_matches_the_closed_form_with_corrected_c1() {
        let e = CardanAngles {
            x: 10.0,
            y: -20.0,
            z: 30.0,
        };
        let r = e.to_matrix();
        let (sx, cx) = 10f64.to_radians().sin_cos();
        let (sy, cy) = (-20f64).to_radians().sin_cos();
        let (sz, cz) = 30f64.to_radians().sin_cos();
        let want = Matrix3::new(
            cy * cz,
            -cy * sz,
            sy,
            cx * sz + sx * sy * cz,
            cx * cz - sx * sy * sz,
            -sx * cy,
            sx * sz - cx * sy * cz,
            sx * cz + cx * sy * sz,
            cx * cy,
        );
        assert!(close(&r, &want, 1e-15));
    }

    #[test]
    fn cardan_round_trip_over_a_grid() {
        for x in [-179.0, -90.0, -1e-6, 0.0, 45.0, 179.9] {
            for y in [-89.9, -30.0, 0.0, 60.0, 89.0] {
                for z in [-180.0 + 1e-9, -10.0, 0.0, 120.0, 180.0 - 1e-9] {
                    let e = CardanAngles { x, y, z };
                    let back = CardanAngles::from_matrix(&e.to_matrix());
                    assert!(
                        close(&back.to_matrix(), &e.to_matrix(), 1e-13),
                        "{e:?} {back:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn gimbal_lock_keeps_the_matrix() {
        let e = CardanAngles {
            x: 25.0,
            y: 90.0,
            z: 40.0,
        };
        let back = CardanAngles::from_matrix(&e.to_matrix());
        assert!(back.is_gimbal_locked());
        assert_eq!(back.x, 0.0);
        assert!(close(&back.to_matrix(), &e.to_matrix(), 1e-12));
    }

    #[test]
    fn rate_matrix_matches_finite_differences() {
        let e = CardanAngles {
            x: 12.0,
            y: -33.0,
            z: 71.0,
        };
        let r = e.to_matrix();
        let h = 1e-6_f64;
        let big_e = e.rate_matrix();
        for k in 0..3 {
            let mut p = e;
            let mut m = e;
            let d = h.to_degrees();
            match k {
                0 => (p.x += d, m.x -= d),
                1 => (p.y += d, m.y -= d),
                _ => (p.z += d, m.z -= d),
            };
            // dR·Rᵀ = [ω]× for a change of one angle.
            let w = (p.to_matrix() - m.to_matrix()) / (2.0 * h) * r.transpose();
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert!((omega - big_e.column(k)).amax() < 1e-8, "angle {k}");
        }
    }

    #[test]
    fn quaternion_and_axis_angle_of_known_rotation() {
        let r = CardanAngles {
            x: 0.0,
            y: 0.0,
            z: 90.0,
        }
        .to_matrix();
        let q = Quaternion::from_matrix(&r);
        let h = 0.5f64.sqrt();
        assert!((q.w - h).abs() < 1e-15 && (q.z - h).abs() < 1e-15);
        assert!(q.x.abs() < 1e-15 && q.y.abs() < 1e-15);
        let aa = AxisAngle::from_quaternion(&q);
        assert!((aa.angle - 90.0).abs() < 1e-12);
        assert!((aa.axis[2] - 1.0).abs() < 1e-15);
        let id = AxisAngle::from_quaternion(&Quaternion::from_matrix(&Matrix3::identity()));
        assert_eq!(id.angle, 0.0);
    }

    #[test]
    fn quaternion_near_180_degrees_keeps_w_non_negative() {
        let r = CardanAngles {
            x: 179.9999,
            y: 0.0,
            z: 0.0,
        }
        .to_matrix();
        let q = Quaternion::from_matrix(&r);
        assert!(q.w >= 0.0);
        assert!((q.x.abs() - 1.0).abs() < 1e-9);
        let rebuilt =
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
                .to_rotation_matrix();
        assert!(close(rebuilt.matrix(), &r, 1e-13));
    }
}
