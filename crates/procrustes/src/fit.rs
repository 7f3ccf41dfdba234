//! The common-point fit: one pass to gather the moments, a closed-form solve, one residual pass,
//! then the statistics, the parameter uncertainties and the per-point diagnostics.
//!
//! [`fit`] returns everything at once. For large inputs, [`fit_into`] writes the per-point
//! results into vectors the caller keeps between fits and defers the leave-one-out residuals to
//! [`FitState::leave_one_out`], which computes them for any range of points, so a caller can run
//! them in chunks with progress between. Both share one code path: the results are the same bits.

use core::ops::Range;

use nalgebra::Vector3;

use crate::diagnostics::{duplicates, leave_one_out};
use crate::error::check_finite;
use crate::moments::{accumulate, Moments};
use crate::solve::solve;
use crate::statistics::{distance, Accumulator};
use crate::uncertainty::uncertainty;
use crate::warning::LARGE_SCALE_PPM;
use crate::{geometry, Error, Frame, Model, Similarity, Statistics, Uncertainty, Warning};

/// Options of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions<'w> {
    /// The transform model; 7 parameters by default.
    pub model: Model,
    /// Optional per-point weights `w_i ≥ 0`, one per common point. A weight of 0 leaves the
    /// point out of the fit; it is still transformed and reported.
    pub weights: Option<&'w [f64]>,
    /// Most common points for which leave-one-out residuals and the duplicate check are computed.
    pub diagnostics_limit: usize,
}

/// Default of [`FitOptions::diagnostics_limit`].
pub const DIAGNOSTICS_LIMIT: usize = 10_000;

impl Default for FitOptions<'_> {
    fn default() -> Self {
        FitOptions {
            model: Model::Similarity,
            weights: None,
            diagnostics_limit: DIAGNOSTICS_LIMIT,
        }
    }
}

impl FitOptions<'_> {
    /// Default options with the given model.
    pub fn model(model: Model) -> FitOptions<'static> {
        FitOptions {
            model,
            ..FitOptions::default()
        }
    }
}

/// The result of a fit, `B → A`.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The model fitted.
    pub model: Model,
    /// The transform `a = S·R·b + T`.
    pub transform: Similarity,
    /// Every point of B carried into A, used in the fit or not.
    pub transformed: Vec<[f64; 3]>,
    /// Residuals `e_i = b′_i − a_i` of every point.
    pub residuals: Vec<[f64; 3]>,
    /// Whether each point was in the fit (weight > 0).
    pub in_fit: Vec<bool>,
    /// Leave-one-out `|d|` of every point, `None` where the other points cannot be fitted; the
    /// whole list is `None` above [`FitOptions::diagnostics_limit`].
    pub leave_one_out: Option<Vec<Option<f64>>>,
    /// Statistics over the points in the fit.
    pub used: Statistics,
    /// Statistics over all points, in the fit or not.
    pub all: Statistics,
    /// Redundancy `r = 3n − p` over the `n` points in the fit.
    pub redundancy: usize,
    /// A-posteriori standard deviation of unit weight, `σ0 = √(Σ w_i|e_i|² / r)`.
    pub sigma0: f64,
    /// Standard deviations of the parameters.
    pub uncertainty: Uncertainty,
    /// Everything worth a second look.
    pub warnings: Vec<Warning>,
}

impl Fit {
    /// `|d|` of point `i`.
    pub fn distance(&self, i: usize) -> Option<f64> {
        self.residuals.get(i).map(distance)
    }
}

/// Per-point results of [`fit_into`], in input order. Keep one and pass it to every fit: its
/// vectors are cleared and refilled, so their memory is reused rather than allocated again.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FitOutputs {
    /// Every point of B carried into A, used in the fit or not.
    pub transformed: Vec<[f64; 3]>,
    /// Residuals `e_i = b′_i − a_i` of every point.
    pub residuals: Vec<[f64; 3]>,
    /// `|d| = |e_i|` of every point (the same bits as [`distance`]).
    pub distances: Vec<f64>,
    /// Whether each point was in the fit (weight > 0).
    pub in_fit: Vec<bool>,
}

/// Everything of a [`Fit`] but its per-point vectors, plus the [`FitState`] that later
/// per-point work (leave-one-out by chunks, the duplicate check) starts from.
#[derive(Clone, Debug)]
pub struct FitSummary {
    /// The model fitted.
    pub model: Model,
    /// The transform `a = S·R·b + T`.
    pub transform: Similarity,
    /// Statistics over the points in the fit.
    pub used: Statistics,
    /// Statistics over all points, in the fit or not.
    pub all: Statistics,
    /// Redundancy `r = 3n − p` over the `n` points in the fit.
    pub redundancy: usize,
    /// A-posteriori standard deviation of unit weight, `σ0 = √(Σ w_i|e_i|² / r)`.
    pub sigma0: f64,
    /// Standard deviations of the parameters.
    pub uncertainty: Uncertainty,
    /// The same warnings as [`fit`] gives with the same options.
    pub warnings: Vec<Warning>,
    /// The fitted moments and solution.
    pub state: FitState,
}

/// What a fit keeps for per-point work after it: the centred moments of the points in the fit. Leave-one-out residuals are rank-one downdates of these moments, so
/// they can be computed for any range of points, in chunks, long after the fit.
#[derive(Clone, Debug)]
pub struct FitState {
    moments: Moments,
    model: Model,
    points: usize,
}

impl FitState {
    /// The number of common points fitted.
    pub fn points(&self) -> usize {
        self.points
    }

    /// Leave-one-out `|d|` of the points in `range`, exactly (bit for bit) as [`fit`] computes
    /// them for [`Fit::leave_one_out`]: `None` where the other points cannot be fitted.
    ///
    /// `a`, `b` and `weights` must be the lists this state was fitted to, and `residuals` the
    /// fit's residuals ([`FitOutputs::residuals`]); only their lengths can be checked. Each point
    /// costs one 3×3 SVD, about a microsecond, so call it by chunks to report progress.
    ///
    /// ```
    /// use procrustes::{fit, fit_into, FitOptions, FitOutputs};
    /// let b = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0], [1.0, 1.0, 1.0]];
    /// let mut a = b;
    /// a[4][2] += 0.01;
    /// let options = FitOptions { diagnostics_limit: 0, ..Default::default() };
    /// let mut out = FitOutputs::default();
    /// let s = fit_into(&a, &b, &options, &mut out)?;
    /// let first = s.state.leave_one_out(&a, &b, None, &out.residuals, 0..2).unwrap();
    /// let rest = s.state.leave_one_out(&a, &b, None, &out.residuals, 2..5).unwrap();
    /// let whole = fit(&a, &b, &FitOptions::default())?.leave_one_out.unwrap();
    /// assert_eq!([first, rest].concat(), whole);
    /// # Ok::<(), procrustes::Error>(())
    /// ```
    ///
    /// Returns `None` (and computes nothing) when `range` is not within `0..points()` or a list
    /// does not have `points()` entries.
    #[inline]
    pub fn leave_one_out(
        &self,
        a: &[[f64; 3]],
        b: &[[f64; 3]],
        weights: Option<&[f64]>,
        residuals: &[[f64; 3]],
        range: Range<usize>,
    ) -> Option<Vec<Option<f64>>> {
        let n = self.points;
        let fits = |len: usize| len == n;
        if !(fits(a.len()) && fits(b.len()) && fits(residuals.len()))
            || weights.is_some_and(|w| !fits(w.len()))
            || range.start > range.end
            || range.end > n
        {
            return None;
        }
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        Some(leave_one_out(
            a,
            b,
            weight,
            &self.moments,
            self.model,
            residuals,
            range,
        ))
    }

    /// The duplicate-point warnings [`fit`] gives when diagnostics run: pairs of points in the
    /// fit with identical coordinates, frame B first, then A, at most 5 per frame. Expected
    /// O(n): a hash pass finds the repeated points and only those are sorted.
    ///
    /// Returns `None` when a list does not have `points()` entries.
    #[inline]
    pub fn duplicates(
        &self,
        a: &[[f64; 3]],
        b: &[[f64; 3]],
        weights: Option<&[f64]>,
    ) -> Option<Vec<Warning>> {
        let n = self.points;
        if a.len() != n || b.len() != n || weights.is_some_and(|w| w.len() != n) {
            return None;
        }
        let in_fit: Vec<bool> = (0..n)
            .map(|i| weights.map_or(1.0, |w| w[i]) > 0.0)
            .collect();
        let mut warnings = duplicates(b, Frame::B, &in_fit);
        warnings.extend(duplicates(a, Frame::A, &in_fit));
        Some(warnings)
    }
}

/// Fits the transform that carries the points of B onto the common points of A, `B → A`.
///
/// Row `i` of `a` and of `b` is the same physical point.
///
/// # Errors
/// - [`Error::LengthMismatch`], [`Error::WeightCountMismatch`] for lists of different sizes;
/// - [`Error::TooFewPoints`], [`Error::TooFewUsedPoints`], [`Error::AllWeightsZero`];
/// - [`Error::NonFinite`], [`Error::InvalidWeight`], [`Error::InvalidScale`] naming the input;
/// - [`Error::Coincident`], [`Error::Collinear`], [`Error::IndeterminateRotation`] for geometry
///   that does not fix a rotation;
/// - [`Error::Numerical`] when a run-time check of the linear algebra fails.
pub fn fit(a: &[[f64; 3]], b: &[[f64; 3]], options: &FitOptions<'_>) -> Result<Fit, Error> {
    let mut out = FitOutputs::default();
    let s = fit_core(a, b, options, &mut out, false)?;
    let leave_one_out = (a.len() <= options.diagnostics_limit)
        .then(|| {
            s.state
                .leave_one_out(a, b, options.weights, &out.residuals, 0..a.len())
        })
        .flatten();
    let FitOutputs {
        transformed,
        residuals,
        in_fit,
        ..
    } = out;
    Ok(Fit {
        model: s.model,
        transform: s.transform,
        transformed,
        residuals,
        in_fit,
        leave_one_out,
        used: s.used,
        all: s.all,
        redundancy: s.redundancy,
        sigma0: s.sigma0,
        uncertainty: s.uncertainty,
        warnings: s.warnings,
    })
}

/// [`fit`] without the leave-one-out residuals, writing the per-point results into `out` (and
/// `|d|` too): for large inputs whose memory is kept between fits. The transform, the residuals,
/// the statistics and the warnings are bit for bit those of [`fit`] with the same options; the
/// leave-one-out residuals come from [`FitState::leave_one_out`], for any range of points.
///
/// With `diagnostics_limit` below the number of points the warnings say that the diagnostics
/// were skipped, as [`fit`]'s do; [`FitState::duplicates`] and [`FitState::leave_one_out`] then
/// give them later, at any size.
///
/// # Errors
/// As [`fit`].
#[inline]
pub fn fit_into(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    options: &FitOptions<'_>,
    out: &mut FitOutputs,
) -> Result<FitSummary, Error> {
    fit_core(a, b, options, out, true)
}

// `fit_into`, `fit_core`, the moment passes and the leave-one-out loop are `#[inline]`, so that a
// caller in another crate compiles its own copy at its own opt-level: the wasm adapter builds at
// opt-level 3 and the core at "z" (Cargo.toml), so the hot loops run fast in the browser (6×
// measured at 10⁶ points) while the rest of the core stays small. Floating point is the same at
// every level: the copies give the same bits.
#[inline]
fn fit_core(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    options: &FitOptions<'_>,
    out: &mut FitOutputs,
    with_distances: bool,
) -> Result<FitSummary, Error> {
    let n = a.len();
    if n != b.len() {
        return Err(Error::LengthMismatch { a: n, b: b.len() });
    }
    if let Some(w) = options.weights.filter(|w| w.len() != n) {
        return Err(Error::WeightCountMismatch {
            weights: w.len(),
            points: n,
        });
    }
    if n < 3 {
        return Err(Error::TooFewPoints { found: n });
    }
    let model = options.model;
    model.validate()?;
    let weight = |i: usize| options.weights.map_or(1.0, |w| w[i]);

    let m = accumulate(a, b, options.weights)?;
    let mut warnings = Vec::new();
    geometry::check(&m, &mut warnings)?;
    let solution = solve(&m, model)?;
    let t = solution.transform;

    let (oa, ob) = (m.origin_a, m.origin_b);
    let sr = t.rotation * t.scale;
    let FitOutputs {
        transformed,
        residuals,
        distances,
        in_fit,
    } = out;
    for v in [&mut *transformed, &mut *residuals] {
        v.clear();
        v.reserve_exact(n);
    }
    in_fit.clear();
    in_fit.reserve_exact(n);
    distances.clear();
    if with_distances {
        distances.reserve_exact(n);
    }
    let (mut used_stats, mut all_stats) = (Accumulator::default(), Accumulator::default());
    let mut weighted_sq = 0.0;
    for (i, (pa, pb)) in a.iter().zip(b).enumerate() {
        let pred = sr * (Vector3::from(*pb) - ob) + solution.shifted_translation;
        let e: [f64; 3] = (pred - (Vector3::from(*pa) - oa)).into();
        let w = weight(i);
        all_stats.add(i, &e);
        if w > 0.0 && options.weights.is_some() {
            used_stats.add(i, &e);
            weighted_sq += w * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        }
        in_fit.push(w > 0.0);
        transformed.push((pred + oa).into());
        if with_distances {
            distances.push(distance(&e));
        }
        residuals.push(e);
    }
    if options.weights.is_none() {
        // Every point is in the fit with weight 1: the same sums over the same points, in the
        // same order (1·x = x), so they are taken once.
        used_stats = all_stats;
        weighted_sq = all_stats.sum_sq();
    }
    let all = all_stats.finish();
    if !(all.mean_error.is_finite()) {
        // A point left out of the fit with a bad coordinate, or finite input that overflowed.
        check_finite(a, Frame::A)?;
        check_finite(b, Frame::B)?;
        return Err(Error::Overflow);
    }
    let redundancy = 3 * m.used - model.parameter_count();
    let sigma0 = (weighted_sq / redundancy as f64).sqrt();
    let uncertainty = uncertainty(&m, &t, model, sigma0)?;

    if let Some(ratio) = solution.reflection_ratio.filter(|r| *r > 10.0) {
        warnings.push(Warning::Reflection { ratio });
    }
    if t.cardan_angles().is_gimbal_locked() {
        warnings.push(Warning::GimbalLock);
    }
    if t.scale_ppm().abs() > LARGE_SCALE_PPM {
        warnings.push(Warning::LargeScale { ppm: t.scale_ppm() });
    }
    if n <= options.diagnostics_limit {
        warnings.extend(duplicates(b, Frame::B, in_fit));
        warnings.extend(duplicates(a, Frame::A, in_fit));
    } else {
        warnings.push(Warning::DiagnosticsSkipped {
            points: n,
            limit: options.diagnostics_limit,
        });
    }

    Ok(FitSummary {
        model,
        transform: t,
        used: used_stats.finish(),
        all,
        redundancy,
        sigma0,
        uncertainty,
        warnings,
        state: FitState {
            moments: m,
            model,
            points: n,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::CardanAngles;

    fn cloud(n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let t = i as f64;
                [
                    1000.0 * (t * 0.9).sin(),
                    800.0 * (t * 1.7).cos(),
                    300.0 * (t * 0.4).sin() + t,
                ]
            })
            .collect()
    }

    fn truth() -> Similarity {
        Similarity::new(
            1.00002,
            CardanAngles {
                x: 2.0,
                y: -1.0,
                z: 75.0,
            }
            .to_matrix(),
            [500.0, -20.0, 3.0],
        )
    }

    #[test]
    fn zero_weight_points_are_reported_but_not_fitted() {
        let b = cloud(8);
        let mut a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        a[5][0] += 1.0; // a bumped nest
        let w = [1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0];
        let f = fit(
            &a,
            &b,
            &FitOptions {
                weights: Some(&w),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(f.used.max_distance < 1e-9, "{:?}", f.used);
        assert!((f.residuals[5][0] + 1.0).abs() < 1e-9);
        assert!((f.all.max_distance - 1.0).abs() < 1e-9);
        assert_eq!((f.used.count, f.all.count, f.redundancy), (7, 8, 14));
        assert!(!f.in_fit[5]);
        assert_eq!(f.leave_one_out.as_ref().unwrap()[5], f.distance(5));
    }

    #[test]
    fn leave_one_out_finds_the_bumped_nest() {
        let b = cloud(9);
        let mut a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        a[3][2] += 0.5;
        let f = fit(&a, &b, &FitOptions::default()).unwrap();
        let loo = f.leave_one_out.clone().unwrap();
        // Left out, point 4 no longer pulls the fit: its residual is the whole bump.
        assert!((loo[3].unwrap() - 0.5).abs() < 1e-9);
        assert!(loo[3].unwrap() > f.distance(3).unwrap());
        for (i, d) in loo.iter().enumerate().filter(|(i, _)| *i != 3) {
            assert!(d.unwrap() < 0.5, "point {i}");
        }
    }

    #[test]
    fn leave_one_out_is_none_where_the_rest_cannot_be_fitted() {
        let b = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        let f = fit(&a, &b, &FitOptions::model(Model::Rigid)).unwrap();
        let loo = f.leave_one_out.unwrap();
        assert_eq!(loo[3], None); // the rest is collinear
        assert!(loo[0].is_some());
    }

    #[test]
    fn input_errors() {
        let b = cloud(4);
        assert_eq!(
            fit(&b[..3], &b, &FitOptions::default()).unwrap_err(),
            Error::LengthMismatch { a: 3, b: 4 }
        );
        assert_eq!(
            fit(&b[..2], &b[..2], &FitOptions::default()).unwrap_err(),
            Error::TooFewPoints { found: 2 }
        );
        let w = [1.0; 3];
        assert_eq!(
            fit(
                &b,
                &b,
                &FitOptions {
                    weights: Some(&w),
                    ..Default::default()
                }
            )
            .unwrap_err(),
            Error::WeightCountMismatch {
                weights: 3,
                points: 4
            }
        );
        assert!(matches!(
            fit(&b, &b, &FitOptions::model(Model::FixedScale(0.0))),
            Err(Error::InvalidScale { .. })
        ));
        assert_eq!(
            fit(&[], &[], &FitOptions::default()).unwrap_err(),
            Error::TooFewPoints { found: 0 }
        );
    }

    #[test]
    fn fixed_scale_is_kept() {
        let b = cloud(6);
        let a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        let f = fit(&a, &b, &FitOptions::model(Model::fixed_scale_ppm(20.0))).unwrap();
        assert_eq!(f.transform.scale, 1.0 + 20e-6);
        assert!(f.used.max_distance < 1e-9);
        assert_eq!(f.redundancy, 12);
        assert!(f.uncertainty.scale_ppm.is_none());
    }

    #[test]
    fn diagnostics_are_skipped_above_the_limit() {
        let b = cloud(20);
        let a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        let f = fit(
            &a,
            &b,
            &FitOptions {
                diagnostics_limit: 10,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(f.leave_one_out.is_none());
        assert!(f.warnings.contains(&Warning::DiagnosticsSkipped {
            points: 20,
            limit: 10
        }));
    }

    #[test]
    fn duplicated_row_warns() {
        let mut b = cloud(6);
        b[4] = b[1];
        let mut a: Vec<_> = b.iter().map(|&p| truth().apply(p)).collect();
        a[4][0] += 0.1;
        let f = fit(&a, &b, &FitOptions::default()).unwrap();
        assert!(f.warnings.contains(&Warning::DuplicatePoint {
            frame: Frame::B,
            first: 1,
            second: 4
        }));
    }

    #[test]
    fn mirrored_frame_warns() {
        let b = cloud(7);
        let a: Vec<_> = b.iter().map(|&p| [p[0], -p[1], p[2]]).collect();
        let f = fit(&a, &b, &FitOptions::default()).unwrap();
        assert!(
            f.warnings
                .iter()
                .any(|w| matches!(w, Warning::Reflection { .. })),
            "{:?}",
            f.warnings
        );
        assert!((f.transform.rotation.determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn unit_mix_up_warns() {
        let b = cloud(5);
        let a: Vec<_> = b.iter().map(|p| p.map(|c| c * 1000.0)).collect();
        let f = fit(&a, &b, &FitOptions::default()).unwrap();
        assert!(f
            .warnings
            .iter()
            .any(|w| matches!(w, Warning::LargeScale { .. })));
    }
}
