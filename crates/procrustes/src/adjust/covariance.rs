//! Checks of the given covariances and the combined covariance of a point,
//! `Cᵢ = C_Aᵢ + S²·R·C_Bᵢ·Rᵀ`, with its inverse.

use nalgebra::Matrix3;

use super::options::Cov3;
use crate::{Error, Frame};

/// Largest `|C_jk − C_kj|` against the largest variance of a covariance accepted as symmetric (a
/// matrix typed or exported to 10 significant digits passes); the mean of the two is used.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Smallest eigenvalue, against the largest, still read as 0 (an exact direction) rather than
/// as a negative variance: the rounding of an eigen-decomposition.
const EIGEN_TOLERANCE: f64 = 1e-12;

/// Smallest pivot of the Cholesky factor of `Cᵢ`, squared and against its largest variance,
/// below which `Cᵢ` is singular: its weight would be noise.
const SINGULAR_PIVOT: f64 = 1e-12;

/// The covariances of one frame as matrices, after checking them; `None` gives zeros (exact).
///
/// # Errors
/// [`Error::CovarianceCountMismatch`], and naming the point and frame,
/// [`Error::NonFiniteCovariance`], [`Error::AsymmetricCovariance`] or
/// [`Error::NegativeCovariance`].
pub(crate) fn checked(
    given: Option<&[Cov3]>,
    frame: Frame,
    points: usize,
) -> Result<Vec<Matrix3<f64>>, Error> {
    let Some(given) = given else {
        return Ok(vec![Matrix3::zeros(); points]);
    };
    if given.len() != points {
        return Err(Error::CovarianceCountMismatch {
            frame,
            covariances: given.len(),
            points,
        });
    }
    given
        .iter()
        .enumerate()
        .map(|(point, c)| check_one(c, frame, point))
        .collect()
}

fn check_one(c: &Cov3, frame: Frame, point: usize) -> Result<Matrix3<f64>, Error> {
    let m = Matrix3::from_fn(|i, j| c[i][j]);
    if !m.iter().all(|x| x.is_finite()) {
        return Err(Error::NonFiniteCovariance { frame, point });
    }
    let size = m.diagonal().amax();
    if (m - m.transpose()).amax() > SYMMETRY_TOLERANCE * size {
        return Err(Error::AsymmetricCovariance { frame, point });
    }
    let m = (m + m.transpose()) * 0.5;
    if m == Matrix3::zeros() {
        return Ok(m);
    }
    let eigen = m
        .try_symmetric_eigen(f64::EPSILON, 1000)
        .ok_or(Error::Numerical {
            what: "the eigen-decomposition of a covariance did not converge",
        })?;
    let (least, most) = (eigen.eigenvalues.min(), eigen.eigenvalues.max());
    if least < -EIGEN_TOLERANCE * most.max(0.0) || most <= 0.0 {
        return Err(Error::NegativeCovariance {
            frame,
            point,
            eigenvalue: least,
        });
    }
    Ok(m)
}

/// `C⁻¹` of a symmetric positive definite `C`, or `None` when `C` is singular (to within
/// [`SINGULAR_PIVOT`]).
pub(crate) fn inverse(c: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let size = c.diagonal().amax();
    let chol = c.cholesky()?;
    let least = chol.l_dirty().diagonal().min();
    if !(size > 0.0 && least * least > SINGULAR_PIVOT * size) {
        return None;
    }
    let inv = chol.inverse();
    inv.iter().all(|x| x.is_finite()).then_some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_covariances_name_point_and_frame() {
        let ok = [[1.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 0.0]];
        let nan = [[1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0], [0.0, 0.0, 1.0]];
        let asym = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let neg = [[1.0, 0.0, 0.0], [0.0, -1e-4, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(checked(Some(&[ok]), Frame::A, 1).map(|v| v.len()), Ok(1));
        assert_eq!(
            checked(Some(&[ok, nan]), Frame::B, 2),
            Err(Error::NonFiniteCovariance {
                frame: Frame::B,
                point: 1
            })
        );
        assert_eq!(
            checked(Some(&[asym]), Frame::A, 1),
            Err(Error::AsymmetricCovariance {
                frame: Frame::A,
                point: 0
            })
        );
        assert!(matches!(
            checked(Some(&[ok, ok, neg]), Frame::A, 3),
            Err(Error::NegativeCovariance { frame: Frame::A, point: 2, eigenvalue })
                if (eigenvalue + 1e-4).abs() < 1e-12
        ));
        assert_eq!(
            checked(Some(&[ok]), Frame::B, 2),
            Err(Error::CovarianceCountMismatch {
                frame: Frame::B,
                covariances: 1,
                points: 2
            })
        );
        assert_eq!(checked(None, Frame::B, 2), Ok(vec![Matrix3::zeros(); 2]));
    }

    #[test]
    fn singular_combined_covariance_has_no_inverse() {
        assert!(inverse(&Matrix3::zeros()).is_none());
        assert!(inverse(&Matrix3::from_diagonal_element(1e-20).map(|x| x)).is_some());
        let rank_two = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        assert!(inverse(&rank_two).is_none());
        let c = Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 0.5, 0.0, 0.5, 2.0);
        let inv = inverse(&c).unwrap();
        assert!((inv * c - Matrix3::identity()).amax() < 1e-14);
    }
}
