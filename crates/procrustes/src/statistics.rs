//! Residual statistics, the figures a metrologist reads first.
//!
//! For residuals `e_i = b′_i − a_i` over the `n` points counted:
//! - mean error (the paper's 中误差) `M = √(Σ|e_i|² / 3n)`;
//! - RMS per axis `√(Σ e_{i,x}² / n)`, and likewise for y and z;
//! - max |error| per axis, and max `|d| = max |e_i|`.
//!
//! They are unweighted: every counted point counts once, whatever its weight.

use crate::error::{check_finite, Frame};
use crate::Error;

/// Statistics of a set of residuals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statistics {
    /// Number of points counted.
    pub count: usize,
    /// `M = √(Σ|e|² / 3n)`; 0 when no point is counted.
    pub mean_error: f64,
    /// RMS of the x, y and z residuals.
    pub rms: [f64; 3],
    /// Largest absolute x, y and z residual.
    pub max_abs: [f64; 3],
    /// Largest residual distance `|d|`.
    pub max_distance: f64,
    /// Index of the point with the largest `|d|`.
    pub worst_point: Option<usize>,
}

impl Statistics {
    /// Statistics over the residuals whose index passes `include`.
    pub fn from_residuals(residuals: &[[f64; 3]], include: impl Fn(usize) -> bool) -> Statistics {
        let mut acc = Accumulator::default();
        for (i, e) in residuals.iter().enumerate().filter(|(i, _)| include(*i)) {
            acc.add(i, e);
        }
        acc.finish()
    }
}

/// Running sums for [`Statistics`], so the fit can gather them in its residual pass.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Accumulator {
    sum: [f64; 3],
    max_abs: [f64; 3],
    max_sq: f64,
    sum_d2: f64,
    worst_point: Option<usize>,
    count: usize,
}

impl Accumulator {
    #[inline]
    pub fn add(&mut self, i: usize, e: &[f64; 3]) {
        for k in 0..3 {
            self.sum[k] += e[k] * e[k];
            let m = e[k].abs();
            if m > self.max_abs[k] {
                self.max_abs[k] = m;
            }
        }
        let d2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        self.sum_d2 += d2;
        if d2 > self.max_sq || self.worst_point.is_none() {
            self.max_sq = d2;
            self.worst_point = Some(i);
        }
        self.count += 1;
    }

    /// `Σ|e|²` summed point by point, as a fit's `Σw|e|²` is when every weight is 1.
    pub fn sum_sq(&self) -> f64 {
        self.sum_d2
    }

    pub fn finish(&self) -> Statistics {
        let n = self.count.max(1) as f64;
        Statistics {
            count: self.count,
            mean_error: ((self.sum[0] + self.sum[1] + self.sum[2]) / (3.0 * n)).sqrt(),
            rms: self.sum.map(|s| (s / n).sqrt()),
            max_abs: self.max_abs,
            max_distance: self.max_sq.sqrt(),
            worst_point: self.worst_point,
        }
    }
}

/// The length of a residual vector.
pub fn distance(e: &[f64; 3]) -> f64 {
    (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
}

/// Scores points carried into A by any method, for example another tool's output, against the
/// reference coordinates: residuals `E = B′ − A` and their statistics over every point.
///
/// ```
/// let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let b_in_a = [[0.003, 0.0, 0.0], [1.0, -0.004, 0.0]];
/// let (e, s) = procrustes::score(&b_in_a, &a).unwrap();
/// assert_eq!(e[1], [0.0, -0.004, 0.0]);
/// assert!((s.max_distance - 0.004).abs() < 1e-15);
/// ```
///
/// # Errors
/// [`Error::LengthMismatch`], [`Error::NoPoints`] or [`Error::NonFinite`].
pub fn score(
    transformed: &[[f64; 3]],
    reference: &[[f64; 3]],
) -> Result<(Vec<[f64; 3]>, Statistics), Error> {
    if transformed.len() != reference.len() {
        return Err(Error::LengthMismatch {
            a: reference.len(),
            b: transformed.len(),
        });
    }
    if reference.is_empty() {
        return Err(Error::NoPoints);
    }
    check_finite(reference, Frame::A)?;
    check_finite(transformed, Frame::B)?;
    let e: Vec<[f64; 3]> = transformed
        .iter()
        .zip(reference)
        .map(|(t, a)| [t[0] - a[0], t[1] - a[1], t[2] - a[2]])
        .collect();
    let s = Statistics::from_residuals(&e, |_| true);
    Ok((e, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_statistics() {
        let e = [
            [3.0, 0.0, 0.0],
            [0.0, -4.0, 0.0],
            [0.0, 0.0, 12.0],
            [100.0, 100.0, 100.0],
        ];
        let s = Statistics::from_residuals(&e, |i| i < 3);
        assert_eq!(s.count, 3);
        assert!((s.mean_error - ((9.0 + 16.0 + 144.0) / 9.0f64).sqrt()).abs() < 1e-15);
        assert!((s.rms[1] - (16.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(s.max_abs, [3.0, 4.0, 12.0]);
        assert_eq!((s.max_distance, s.worst_point), (12.0, Some(2)));
        let all = Statistics::from_residuals(&e, |_| true);
        assert_eq!(all.worst_point, Some(3));
    }

    #[test]
    fn empty_set_is_zero() {
        let s = Statistics::from_residuals(&[[1.0; 3]], |_| false);
        assert_eq!((s.count, s.mean_error, s.worst_point), (0, 0.0, None));
    }

    #[test]
    fn score_checks_its_input() {
        assert!(matches!(
            score(&[[0.0; 3]], &[]),
            Err(Error::LengthMismatch { a: 0, b: 1 })
        ));
        assert_eq!(score(&[], &[]).unwrap_err(), Error::NoPoints);
        assert!(matches!(
            score(&[[0.0, f64::NAN, 0.0]], &[[0.0; 3]]),
            Err(Error::NonFinite {
                frame: Frame::B,
                point: 0,
                ..
            })
        ));
    }
}
