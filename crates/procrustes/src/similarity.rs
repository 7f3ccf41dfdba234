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

impl Similarity {
    /// Builds a transform from its parts.
    pub fn new(scale: f64, rotation: Matrix3<f64>, translation: [f64; 3]) -> Similarity {
        Similarity {
            scale,
            rotation,
            translation: Vector3::from(translation),
        }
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
    fn scale_ppm() {
        let t = Similarity::new(1.0000129175508565, Matrix3::identity(), [0.0; 3]);
        assert!((t.scale_ppm() - 12.9175508565).abs() < 1e-6);
    }
}
