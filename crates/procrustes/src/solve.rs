//! From the centred moments to `S`, `R` and `T`: SVD of the cross-covariance with Umeyama's
//! reflection guard, checked at run time.

use nalgebra::{Matrix3, Vector3, SVD};

use crate::geometry::descending;
use crate::moments::Moments;
use crate::{Error, Model, Similarity};

/// A solved transform with what the residual pass and the warnings need.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    pub transform: Similarity,
    /// `T` for the shifted coordinates: `a − a₀ = S·R·(b − b₀) + t′`.
    pub shifted_translation: Vector3<f64>,
    /// Squared-residual ratio, rotation over mirror image, when the unguarded SVD solution
    /// would have been a reflection.
    pub reflection_ratio: Option<f64>,
}

/// Relative tolerance of the run-time SVD checks. nalgebra's SVD has had bugs (its issue #1172),
/// so orthogonality and the reconstruction of F are verified on every fit.
const SVD_CHECK: f64 = 1e-10;

/// Second singular value of F over the first below which F fixes no rotation.
const RANK_RATIO: f64 = 1e-7;

fn orthogonality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

/// Solves the model from the moments.
///
/// # Errors
/// [`Error::IndeterminateRotation`] when F has rank below 2, [`Error::Numerical`] when the SVD
/// fails its checks.
pub(crate) fn solve(m: &Moments, model: Model) -> Result<Solution, Error> {
    let norm = m.cross.amax();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::IndeterminateRotation);
    }
    let f = m.cross / norm;
    let svd = SVD::try_new_unordered(f, true, true, f64::EPSILON, 500).ok_or(Error::Numerical {
        what: "SVD did not converge",
    })?;
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(Error::Numerical {
            what: "SVD returned no vectors",
        });
    };
    let sv = svd.singular_values;
    if sv.iter().any(|s| !(s.is_finite() && *s >= 0.0))
        || orthogonality_error(&u) > SVD_CHECK
        || orthogonality_error(&v_t) > SVD_CHECK
        || (u * Matrix3::from_diagonal(&sv) * v_t - f).amax() > SVD_CHECK
    {
        return Err(Error::Numerical {
            what: "SVD failed its orthogonality or reconstruction check",
        });
    }
    let [largest, second, _] = descending([sv[0], sv[1], sv[2]]);
    if second <= RANK_RATIO * largest {
        return Err(Error::IndeterminateRotation);
    }
    let smallest = sv.imin();
    let mirrored = (u.determinant() * v_t.determinant()) < 0.0;
    let mut d = Vector3::repeat(1.0);
    if mirrored {
        d[smallest] = -1.0;
    }
    let rotation = u * Matrix3::from_diagonal(&d) * v_t;
    let trace_guarded = sv.dot(&d) * norm;
    let (tr_a, tr_b) = (m.cov_a.trace(), m.cov_b.trace());
    let scale = match model {
        Model::Similarity => trace_guarded / tr_b,
        Model::Rigid => 1.0,
        Model::FixedScale(s) => s,
    };
    let reflection_ratio = mirrored.then(|| {
        let trace_free = sv.sum() * norm;
        let sse = |t: f64| match model {
            Model::Similarity => tr_a - t * t / tr_b,
            _ => tr_a - 2.0 * scale * t + scale * scale * tr_b,
        };
        sse(trace_guarded) / sse(trace_free).max(tr_a * 1e-15)
    });
    let shifted = m.mean_a - scale * (rotation * m.mean_b);
    let translation = (m.origin_a - scale * (rotation * m.origin_b)) + shifted;
    Ok(Solution {
        transform: Similarity {
            scale,
            rotation,
            translation,
        },
        shifted_translation: shifted,
        reflection_ratio,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moments::accumulate;
    use crate::rotation::CardanAngles;

    fn tetra() -> Vec<[f64; 3]> {
        vec![
            [0.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
        ]
    }

    #[test]
    fn recovers_an_exact_similarity() {
        let t = Similarity::new(
            2.5,
            CardanAngles {
                x: 10.0,
                y: 20.0,
                z: 30.0,
            }
            .to_matrix(),
            [1.0, -2.0, 3.0],
        );
        let b = tetra();
        let a: Vec<_> = b.iter().map(|&p| t.apply(p)).collect();
        let s = solve(&accumulate(&a, &b, None).unwrap(), Model::Similarity).unwrap();
        assert!((s.transform.scale - 2.5).abs() < 1e-14);
        assert!((s.transform.rotation - t.rotation).amax() < 1e-14);
        assert!((s.transform.translation - t.translation).amax() < 1e-13);
        assert!(s.reflection_ratio.is_none());
    }

    #[test]
    fn mirrored_input_gives_a_proper_rotation_and_a_reflection_flag() {
        let b = tetra();
        let a: Vec<_> = b.iter().map(|p| [p[0], p[1], -p[2]]).collect();
        let s = solve(&accumulate(&a, &b, None).unwrap(), Model::Rigid).unwrap();
        assert!((s.transform.rotation.determinant() - 1.0).abs() < 1e-12);
        assert!(s.reflection_ratio.is_some_and(|r| r > 1e6));
    }

    #[test]
    fn planar_points_are_not_called_a_reflection() {
        let b = vec![
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        let a = b.clone();
        let s = solve(&accumulate(&a, &b, None).unwrap(), Model::Similarity).unwrap();
        assert!((s.transform.rotation - Matrix3::identity()).amax() < 1e-14);
        // Either sign of the third singular vector fits equally; no warning-worthy ratio.
        assert!(s.reflection_ratio.is_none_or(|r| r < 10.0));
    }

    #[test]
    fn unrelated_lists_that_fix_no_rotation_are_an_error() {
        // Both frames are spread, but A is exactly uncorrelated with B: F = 0.
        let b = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
        ];
        let a = vec![
            [1.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, -1.0, 0.0],
            [-1.0, -1.0, 0.0],
        ];
        assert_eq!(
            solve(&accumulate(&a, &b, None).unwrap(), Model::Similarity).unwrap_err(),
            Error::IndeterminateRotation
        );
    }
}
