//! From the centred moments to `S`, `R` and `T`: SVD of the cross-covariance with Umeyama's
//! reflection guard, checked at run time.

use nalgebra::{Matrix3, Vector3, SVD};

use crate::geometry::{descending, principal_spreads, COLLINEAR_RATIO};
use crate::moments::Moments;
use crate::warning::WEAK_GEOMETRY_CONDITIONING;
use crate::{Error, Frame, Model, Similarity};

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

/// `σ1·σ2` of F against what the frames' own geometry allows, below which the two lists do not
/// fix a rotation (see [`rank_test`]). Related lists give about 1, whatever their conditioning.
const RELATED_RATIO: f64 = 1e-3;

/// `λ1λ2 + λ1λ3 + λ2λ3` of a symmetric matrix scaled to unit trace (the sum of its principal 2×2
/// minors): between `λ1λ2` and `3·λ1λ2`, and about `λ2/λ1` for nearly collinear points. Cheap
/// enough for every leave-one-out refit, unlike an eigen-decomposition.
fn minors(cov: &Matrix3<f64>) -> f64 {
    let c = cov / cov.trace();
    let m = |i: usize, j: usize| c[(i, i)] * c[(j, j)] - c[(i, j)] * c[(j, i)];
    (m(0, 1) + m(0, 2) + m(1, 2)).max(0.0)
}

/// Does F, with singular values `largest ≥ second` (of `F / norm`), fix a rotation?
///
/// F's singular values scale like products of the two frames' spreads: for an exact copy of
/// nearly collinear points, `σ2(F) = λ2(cov)`, which is tiny against `σ1(F)` but is all the
/// geometry allows. So `σ1·σ2` is compared with `√(λ1λ2(cov_A)·λ1λ2(cov_B))`, not with `σ1²`;
/// only lists whose cross-covariance falls far below that (or below F's rounding) are refused.
///
/// # Errors
/// [`Error::NearlyCollinear`] when a frame's own geometry is so nearly collinear that it is the
/// cause, else [`Error::IndeterminateRotation`].
fn rank_test(m: &Moments, norm: f64, largest: f64, second: f64) -> Result<(), Error> {
    let (ea, eb) = (minors(&m.cov_a), minors(&m.cov_b));
    let allowed = (ea * eb).sqrt() * (m.cov_a.trace() / norm) * (m.cov_b.trace() / norm);
    let collinear = COLLINEAR_RATIO * COLLINEAR_RATIO;
    if ea > collinear
        && eb > collinear
        && second > 64.0 * f64::EPSILON * largest
        && largest * second > RELATED_RATIO * allowed
    {
        return Ok(());
    }
    let weak = 1.0 / (WEAK_GEOMETRY_CONDITIONING * WEAK_GEOMETRY_CONDITIONING);
    let (frame, cov) = if eb <= ea {
        (Frame::B, &m.cov_b)
    } else {
        (Frame::A, &m.cov_a)
    };
    if ea.min(eb) > weak {
        return Err(Error::IndeterminateRotation);
    }
    let [along, off, _] = principal_spreads(cov, m.weight)?;
    Err(Error::NearlyCollinear {
        frame,
        used: m.used,
        ratio: off / along,
    })
}

fn orthogonality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

/// Newton steps on SO(3) that make R as accurate as F allows, whatever the SVD's own rounding.
///
/// R maximises `tr(Rᵀ·F)`. Writing `M = Rᵀ·F = Sym + [a]×`, the gradient of
/// `tr((R·exp[ω]×)ᵀ·F)` at ω = 0 is `2a` and its Hessian is `−(tr(Sym)·I − Sym)`, so the step
/// is `ω = 2·(tr(Sym)·I − Sym)⁻¹·a`: at the optimum M is symmetric and the step vanishes. The
/// Hessian is positive definite whenever F has rank ≥ 2 (its eigenvalues are the pairwise sums of
/// the guarded singular values). The accuracy then depends on F, not on the SVD: for nearly
/// collinear points the SVD's absolute error `ε·σ1` is a large angle about the line (0.2 rad for
/// 10 µm off a 10 m line), which the steps remove, converging quadratically. A Newton–Schulz
/// step restores orthonormality first, so the steps need only be rotations.
/// Most Newton steps of [`refine`]; two suffice for well-spread points.
const REFINE_STEPS: usize = 8;

fn refine(r: Matrix3<f64>, f: &Matrix3<f64>) -> Matrix3<f64> {
    let mut r = r * (Matrix3::identity() * 3.0 - r.transpose() * r) * 0.5;
    for _ in 0..REFINE_STEPS {
        let m = r.transpose() * f;
        let a = Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        ) * 0.5;
        let sym = (m + m.transpose()) * 0.5;
        let h = Matrix3::identity() * sym.trace() - sym;
        let Some(step) = h.try_inverse().map(|hi| hi * a * 2.0) else {
            break;
        };
        if !step.iter().all(|x| x.is_finite()) || step.amax() > 0.5 {
            break; // too far for Newton's model: keep R as it is
        }
        r *= nalgebra::Rotation3::new(step).into_inner();
        if step.amax() <= 4.0 * f64::EPSILON {
            break;
        }
    }
    r
}

/// Solves the model from the moments.
///
/// # Errors
/// [`Error::IndeterminateRotation`] or [`Error::NearlyCollinear`] when F does not fix a rotation
/// (see [`rank_test`]), [`Error::Numerical`] when the SVD fails its checks.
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
    rank_test(m, norm, largest, second)?;
    let smallest = sv.imin();
    let mirrored = (u.determinant() * v_t.determinant()) < 0.0;
    let mut d = Vector3::repeat(1.0);
    if mirrored {
        d[smallest] = -1.0;
    }
    let rotation = refine(u * Matrix3::from_diagonal(&d) * v_t, &f);
    let trace_guarded = (rotation.transpose() * f).trace() * norm;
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

    /// Eight points on a line of length `2·l` along x, with off-line offsets ±δ in y and z
    /// following two of the Hadamard patterns `pattern` (each orthogonal to x and to the others).
    fn hadamard(l: f64, delta: f64, pattern: [u32; 2]) -> Vec<[f64; 3]> {
        let h = |row: u32, i: u32| {
            if (row & i).count_ones().is_multiple_of(2) {
                1.0
            } else {
                -1.0
            }
        };
        (0..8)
            .map(|i| {
                [
                    l * h(1, i),
                    delta * h(pattern[0], i),
                    delta * h(pattern[1], i),
                ]
            })
            .collect()
    }

    #[test]
    fn an_exact_copy_of_nearly_collinear_points_fits_with_a_warning() {
        // 10 m along x, 10 µm off it: F's second singular value is 10⁻¹² of its first, but it is
        // all that the geometry allows, and it fixes the rotation.
        let b: Vec<[f64; 3]> = (0..12)
            .map(|i| {
                let t = i as f64;
                [
                    t * 10.0 / 11.0,
                    1e-5 * (t * 1.3).sin(),
                    1e-5 * (t * 2.1).cos(),
                ]
            })
            .collect();
        let f = crate::fit(&b, &b, &crate::FitOptions::default()).unwrap();
        let dr = (f.transform.rotation - Matrix3::identity()).amax();
        assert!(dr < 1e-8, "ΔR {dr:e} {:?}", f.transform.rotation);
        assert!(f.used.max_distance < 1e-12, "{}", f.used.max_distance);
        assert!(f
            .warnings
            .iter()
            .any(|w| matches!(w, crate::Warning::WeakGeometry { .. })));
    }

    #[test]
    fn lists_whose_cross_covariance_has_rank_one_are_refused_and_blamed_right() {
        // The same line in both frames, but the off-line offsets of A are uncorrelated with B's:
        // F = diag(8l², 0, 0). With a good spread off the line the lists are to blame…
        let (b, a) = (hadamard(1.0, 0.5, [2, 4]), hadamard(1.0, 0.5, [3, 5]));
        assert_eq!(
            crate::fit(&a, &b, &crate::FitOptions::default()).unwrap_err(),
            Error::IndeterminateRotation
        );
        // …with 10 µm off a 10 m line, the frames' weak geometry is, and the error says so.
        let (b, a) = (hadamard(5.0, 1e-5, [2, 4]), hadamard(5.0, 1e-5, [3, 5]));
        let e = crate::fit(&a, &b, &crate::FitOptions::default()).unwrap_err();
        assert!(
            matches!(e, Error::NearlyCollinear { used: 8, ratio, .. } if (ratio - 2e-6).abs() < 1e-9),
            "{e:?}"
        );
        assert!(e.to_string().contains("nearly collinear in frame"), "{e}");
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
