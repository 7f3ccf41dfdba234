//! Is the point geometry good enough to fix a rotation? Errors for coincident and collinear
//! points, warnings for nearly collinear points and for a spread that is tiny against the
//! coordinates.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::moments::Moments;
use crate::warning::{SMALL_SPREAD_RATIO, WEAK_GEOMETRY_CONDITIONING};
use crate::{Error, Frame, Warning};

/// Off-line spread over along-line spread below which points count as collinear. The centred
/// covariance carries rounding of about ε·λ₁, so the computed off-line spread of exactly
/// collinear points is about √ε ≈ 1.5·10⁻⁸ of the spread along the line.
pub(crate) const COLLINEAR_RATIO: f64 = 1e-7;

/// Three values, largest first (a network of compares; no sort machinery in the wasm).
pub(crate) fn descending([a, b, c]: [f64; 3]) -> [f64; 3] {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    let (b, c) = if b >= c { (b, c) } else { (c, b) };
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    [a, b, c]
}

/// Standard deviations of the used points along their three principal axes, largest first.
pub(crate) fn principal_spreads(cov: &Matrix3<f64>, weight: f64) -> Result<[f64; 3], Error> {
    let eig = SymmetricEigen::try_new(cov / weight, f64::EPSILON, 200).ok_or(Error::Numerical {
        what: "eigen-decomposition of the point spread did not converge",
    })?;
    let e = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
    Ok(descending([e[0], e[1], e[2]]))
}

fn check_frame(
    frame: Frame,
    cov: &Matrix3<f64>,
    magnitude: f64,
    m: &Moments,
    warnings: &mut Vec<Warning>,
) -> Result<(), Error> {
    let [along, off, _] = principal_spreads(cov, m.weight)?;
    let floor = 64.0 * f64::EPSILON * magnitude;
    if along <= floor || along == 0.0 {
        return Err(Error::Coincident {
            frame,
            point: m.first,
        });
    }
    if off <= floor.max(COLLINEAR_RATIO * along) {
        return Err(Error::Collinear {
            frame,
            used: m.used,
            ratio: off / along,
        });
    }
    if along / off > WEAK_GEOMETRY_CONDITIONING {
        warnings.push(Warning::WeakGeometry {
            frame,
            conditioning: along / off,
        });
    }
    if magnitude / along > SMALL_SPREAD_RATIO {
        warnings.push(Warning::SmallSpread {
            frame,
            ratio: magnitude / along,
        });
    }
    Ok(())
}

/// Checks both frames, B first since it is the one being transformed.
///
/// # Errors
/// [`Error::Coincident`] or [`Error::Collinear`] for the first degenerate frame.
pub(crate) fn check(m: &Moments, warnings: &mut Vec<Warning>) -> Result<(), Error> {
    check_frame(Frame::B, &m.cov_b, m.magnitude_b, m, warnings)?;
    check_frame(Frame::A, &m.cov_a, m.magnitude_a, m, warnings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moments::accumulate;

    fn run(pts: &[[f64; 3]]) -> (Result<(), Error>, Vec<Warning>) {
        let m = accumulate(pts, pts, None).unwrap();
        let mut w = Vec::new();
        (check(&m, &mut w), w)
    }

    #[test]
    fn descending_orders_any_permutation() {
        for p in [
            [1.0, 2.0, 3.0],
            [3.0, 1.0, 2.0],
            [2.0, 3.0, 1.0],
            [1.0, 3.0, 2.0],
            [2.0, 1.0, 3.0],
            [3.0, 2.0, 1.0],
        ] {
            assert_eq!(descending(p), [3.0, 2.0, 1.0]);
        }
    }

    #[test]
    fn coincident_points_are_an_error() {
        let p = [[5.0, 5.0, 5.0]; 4];
        assert_eq!(
            run(&p).0,
            Err(Error::Coincident {
                frame: Frame::B,
                point: 0
            })
        );
    }

    #[test]
    fn collinear_points_are_an_error_even_far_from_the_origin() {
        let p: Vec<[f64; 3]> = (0..5)
            .map(|i| {
                let t = i as f64 * 0.37;
                [1e6 + t, 2e6 + 2.0 * t, -3e5 - t]
            })
            .collect();
        assert!(matches!(
            run(&p).0,
            Err(Error::Collinear {
                frame: Frame::B,
                used: 5,
                ..
            })
        ));
    }

    #[test]
    fn nearly_collinear_points_warn_with_a_conditioning_figure() {
        let p = [
            [0.0, 0.0, 0.0],
            [1000.0, 0.0, 0.0],
            [2000.0, 1.0, 0.0],
            [3000.0, 0.0, 1.0],
        ];
        let (r, w) = run(&p);
        assert_eq!(r, Ok(()));
        let c = w.iter().find_map(|w| match w {
            Warning::WeakGeometry {
                frame: Frame::B,
                conditioning,
            } => Some(*conditioning),
            _ => None,
        });
        assert!(c.is_some_and(|c| c > 1000.0 && c < 5000.0), "{w:?}");
    }

    #[test]
    fn good_geometry_is_silent() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        assert_eq!(run(&p), (Ok(()), vec![]));
    }

    #[test]
    fn tiny_spread_against_the_magnitude_warns() {
        let p = [
            [1e9, 0.0, 0.0],
            [1e9 + 1e-2, 0.0, 0.0],
            [1e9, 1e-2, 0.0],
            [1e9, 0.0, 1e-2],
        ];
        let (r, w) = run(&p);
        assert_eq!(r, Ok(()));
        assert!(w.iter().any(|w| matches!(
            w,
            Warning::SmallSpread {
                frame: Frame::B,
                ..
            }
        )));
    }
}
