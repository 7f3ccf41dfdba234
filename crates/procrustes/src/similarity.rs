//! The 7-parameter similarity transform `a = S·R·b + T` and its forms.

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::error::{check_finite, Frame};
use crate::rotation::{AxisAngle, CardanAngles, Quaternion};
use crate::Error;

/// A similarity transform `a = S·R·b + T` from frame B to frame A.
///
/// `R` is a proper rotation (`det R = +1`), `S > 0` a scale factor and `T` a translation in the
/// length unit of the input.
///
/// ```
/// use procrustes::{Similarity, rotation::CardanAngles};
/// let t = Similarity::new(1.00001, CardanAngles { x: 1.0, y: 2.0, z: 3.0 }.to_matrix(), [10.0, 20.0, 30.0]);
/// let b = [100.0, -50.0, 7.0];
/// let back = t.inverse().apply(t.apply(b));
/// assert!((back[0] - b[0]).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity {
    /// Scale factor S.
    pub scale: f64,
    /// Rotation matrix R.
    pub rotation: Matrix3<f64>,
    /// Translation T.
    pub translation: Vector3<f64>,
}

/// Smallest scale [`Similarity::try_new`] accepts. With S in `MIN_SCALE..=MAX_SCALE`, S, 1/S, S²
/// and 1/S² are all normal finite doubles, so the transform, its inverse and the squared terms of
/// the statistics neither overflow nor lose digits to subnormals; no instrument needs more.
pub const MIN_SCALE: f64 = 1e-150;
/// Largest scale [`Similarity::try_new`] accepts.
pub const MAX_SCALE: f64 = 1e150;
/// Largest `max |RᵀR − I|` of a rotation [`Similarity::try_new`] accepts: a matrix typed or
/// exported to 10 significant digits passes, one with a wrong element does not.
pub const ORTHONORMAL_TOLERANCE: f64 = 1e-9;

impl Similarity {
    /// Builds a transform from its parts, unchecked; see [`Similarity::try_new`] for input from
    /// a user.
    pub fn new(scale: f64, rotation: Matrix3<f64>, translation: [f64; 3]) -> Similarity {
        Similarity {
            scale,
            rotation,
            translation: Vector3::from(translation),
        }
    }

    /// Builds a transform from parts given by a user, after checking them.
    ///
    /// ```
    /// use procrustes::{nalgebra::Matrix3, Error, Similarity};
    /// assert!(Similarity::try_new(1.0, Matrix3::identity(), [1.0, 2.0, 3.0]).is_ok());
    /// let e = Similarity::try_new(1.0, Matrix3::identity() * 2.0, [0.0; 3]).unwrap_err();
    /// assert!(matches!(e, Error::NotOrthonormal { deviation } if deviation == 3.0));
    /// ```
    ///
    /// # Errors
    /// - [`Error::TransformScale`] unless S is finite and in [`MIN_SCALE`]`..=`[`MAX_SCALE`];
    /// - [`Error::NonFiniteTransform`] for a NaN or infinite element of R or T;
    /// - [`Error::NotOrthonormal`] when `max |RᵀR − I|` exceeds [`ORTHONORMAL_TOLERANCE`];
    /// - [`Error::ReflectionMatrix`] when R is orthonormal but `det R < 0`.
    pub fn try_new(
        scale: f64,
        rotation: Matrix3<f64>,
        translation: [f64; 3],
    ) -> Result<Similarity, Error> {
        if !(MIN_SCALE..=MAX_SCALE).contains(&scale) {
            return Err(Error::TransformScale { scale });
        }
        if !rotation.iter().chain(&translation).all(|x| x.is_finite()) {
            return Err(Error::NonFiniteTransform);
        }
        let deviation = (rotation.transpose() * rotation - Matrix3::identity()).amax();
        if deviation.is_nan() || deviation > ORTHONORMAL_TOLERANCE {
            return Err(Error::NotOrthonormal { deviation });
        }
        let determinant = rotation.determinant();
        if determinant < 0.0 {
            return Err(Error::ReflectionMatrix { determinant });
        }
        Ok(Similarity::new(scale, rotation, translation))
    }

    /// The identity transform.
    pub fn identity() -> Similarity {
        Similarity::new(1.0, Matrix3::identity(), [0.0; 3])
    }

    /// Carries one point of B into A.
    pub fn apply(&self, b: [f64; 3]) -> [f64; 3] {
        (self.scale * (self.rotation * Vector3::from(b)) + self.translation).into()
    }

    /// Carries every point into A.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the first point of B with a NaN or infinite coordinate.
    pub fn apply_all(&self, points: &[[f64; 3]]) -> Result<Vec<[f64; 3]>, Error> {
        check_finite(points, Frame::B)?;
        Ok(points.iter().map(|&p| self.apply(p)).collect())
    }

    /// The inverse transform `A → B`: `b = S⁻¹·Rᵀ·a − S⁻¹·Rᵀ·T`.
    pub fn inverse(&self) -> Similarity {
        let s = 1.0 / self.scale;
        let rt = self.rotation.transpose();
        Similarity {
            scale: s,
            rotation: rt,
            translation: -s * (rt * self.translation),
        }
    }

    /// The scale as parts per million away from 1: `(S − 1)·10⁶`.
    pub fn scale_ppm(&self) -> f64 {
        (self.scale - 1.0) * 1e6
    }

    /// The 4×4 homogeneous matrix `[[S·R, T], [0, 0, 0, 1]]`.
    pub fn homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(self.rotation * self.scale));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// The paper's Cardan angles of R, in degrees.
    pub fn cardan_angles(&self) -> CardanAngles {
        CardanAngles::from_matrix(&self.rotation)
    }

    /// R as a unit quaternion with `w ≥ 0`.
    pub fn quaternion(&self) -> Quaternion {
        Quaternion::from_matrix(&self.rotation)
    }

    /// R as a unit axis and an angle.
    pub fn axis_angle(&self) -> AxisAngle {
        AxisAngle::from_quaternion(&self.quaternion())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Similarity {
        let r = CardanAngles {
            x: 31.0,
            y: -12.0,
            z: 170.0,
        }
        .to_matrix();
        Similarity::new(0.99995, r, [1.2e6, -3.4e5, 812.25])
    }

    #[test]
    fn inverse_round_trip() {
        let t = sample();
        for b in [[0.0; 3], [1.0, 2.0, 3.0], [-4.5e3, 9.9e2, 1.0e4]] {
            let a = t.apply(b);
            let back = t.inverse().apply(a);
            for k in 0..3 {
                assert!(
                    (back[k] - b[k]).abs() <= 1e-9 * (1.0 + b[k].abs()),
                    "{b:?} {back:?}"
                );
            }
        }
        let ii = t.inverse().inverse();
        assert!((ii.rotation - t.rotation).amax() < 1e-15);
        assert!((ii.translation - t.translation).amax() < 1e-9);
    }

    #[test]
    fn homogeneous_matches_apply() {
        let t = sample();
        let m = t.homogeneous();
        let b = [12.0, -7.0, 3.5];
        let h = m * nalgebra::Vector4::new(b[0], b[1], b[2], 1.0);
        let a = t.apply(b);
        for k in 0..3 {
            assert!((h[k] - a[k]).abs() < 1e-9);
        }
        assert_eq!(
            m.row(3).iter().copied().collect::<Vec<_>>(),
            vec![0.0, 0.0, 0.0, 1.0]
        );
    }

    #[test]
    fn apply_all_names_bad_point() {
        let t = sample();
        let err = t.apply_all(&[[0.0; 3], [0.0, 0.0, f64::NAN]]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "point 2 in frame B: the z coordinate is not a finite number"
        );
        assert_eq!(
            t.apply_all(&[[1.0, 2.0, 3.0]]).unwrap(),
            vec![t.apply([1.0, 2.0, 3.0])]
        );
    }

    #[test]
    fn try_new_refuses_what_is_not_a_similarity() {
        let r = sample().rotation;
        assert_eq!(
            Similarity::try_new(0.99995, r, [1.0; 3]).map(|t| t.rotation),
            Ok(r)
        );
        for s in [0.0, -1.0, 1e-320, 1e-151, 1e151, f64::NAN, f64::INFINITY] {
            assert!(
                matches!(
                    Similarity::try_new(s, r, [0.0; 3]),
                    Err(Error::TransformScale { .. })
                ),
                "{s}"
            );
        }
        let ones = Matrix3::repeat(1.0);
        assert_eq!(
            Similarity::try_new(1.0, ones, [0.0; 3]),
            Err(Error::NotOrthonormal { deviation: 3.0 })
        );
        let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * r;
        assert!(matches!(
            Similarity::try_new(1.0, mirror, [0.0; 3]),
            Err(Error::ReflectionMatrix { determinant }) if (determinant + 1.0).abs() < 1e-12
        ));
        assert_eq!(
            Similarity::try_new(1.0, r, [0.0, f64::NAN, 0.0]),
            Err(Error::NonFiniteTransform)
        );
        // Ten significant digits, as a user might paste them, pass.
        let typed = r.map(|x| (x * 1e10).round() / 1e10);
        assert!(Similarity::try_new(1.0, typed, [0.0; 3]).is_ok());
        let mut off = r;
        off[(0, 1)] += 1e-6;
        assert!(matches!(
            Similarity::try_new(1.0, off, [0.0; 3]),
            Err(Error::NotOrthonormal { deviation }) if deviation > 1e-7
        ));
    }

    #[test]
    fn scale_ppm() {
        let t = Similarity::new(1.0000129175508565, Matrix3::identity(), [0.0; 3]);
        assert!((t.scale_ppm() - 12.9175508565).abs() < 1e-6);
    }
}
