//! The scale-bar check of the paper's §4: a calibrated bar measured at several positions from B,
//! its length recomputed after the transform and compared with the nominal length.
//!
//! A similarity transform scales every length by S, so after a fit each bar's length is `S·L_B`;
//! a rigid transform keeps `L_B`. The check still transforms both ends, so it also scores any
//! transform handed to it.
//!
//! ```
//! use procrustes::{check_scale_bars, ScaleBar, Similarity};
//! let bars = [ScaleBar { end_1: [0.0, 0.0, 0.0], end_2: [1000.01, 0.0, 0.0] },
//!             ScaleBar { end_1: [0.0, 5.0, 0.0], end_2: [0.0, 5.0, 999.98] }];
//! let c = check_scale_bars(&Similarity::identity(), &bars, 1000.0).unwrap();
//! assert!((c.transformed.range - 0.03).abs() < 1e-9);
//! assert!((c.transformed.max_error - 0.01).abs() < 1e-9);
//! assert!((c.transformed.min_error + 0.02).abs() < 1e-9);
//! ```

use crate::{Error, Similarity};

/// The two ends of one bar position, measured in B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaleBar {
    /// First end.
    pub end_1: [f64; 3],
    /// Second end.
    pub end_2: [f64; 3],
}

/// Lengths of every bar position against the nominal length.
#[derive(Clone, Debug, PartialEq)]
pub struct BarLengths {
    /// Length of each bar position.
    pub lengths: Vec<f64>,
    /// Length minus nominal, for each bar position.
    pub errors: Vec<f64>,
    /// Largest error (signed; the largest positive one when any is positive).
    pub max_error: f64,
    /// Smallest error (signed; the largest negative one when any is negative).
    pub min_error: f64,
    /// `max_error − min_error`.
    pub range: f64,
}

impl BarLengths {
    /// Summarises lengths against a nominal length.
    ///
    /// # Errors
    /// [`Error::NoBars`] for an empty list, [`Error::InvalidNominalLength`] for a nominal length
    /// that is not positive and finite.
    pub fn new(lengths: Vec<f64>, nominal: f64) -> Result<BarLengths, Error> {
        if !(nominal.is_finite() && nominal > 0.0) {
            return Err(Error::InvalidNominalLength { length: nominal });
        }
        if lengths.is_empty() {
            return Err(Error::NoBars);
        }
        let errors: Vec<f64> = lengths.iter().map(|l| l - nominal).collect();
        let max_error = errors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min_error = errors.iter().copied().fold(f64::INFINITY, f64::min);
        Ok(BarLengths {
            lengths,
            errors,
            max_error,
            min_error,
            range: max_error - min_error,
        })
    }
}

/// The check: raw lengths in B, and lengths after the transform.
#[derive(Clone, Debug, PartialEq)]
pub struct ScaleBarCheck {
    /// The nominal length.
    pub nominal: f64,
    /// Lengths from B's raw coordinates.
    pub raw: BarLengths,
    /// Lengths after the transform into A.
    pub transformed: BarLengths,
}

fn length(p: [f64; 3], q: [f64; 3]) -> f64 {
    crate::statistics::distance(&[p[0] - q[0], p[1] - q[1], p[2] - q[2]])
}

/// Runs the scale-bar check of `bars` (ends measured in B) under `transform`.
///
/// # Errors
/// [`Error::NoBars`], [`Error::InvalidNominalLength`], or [`Error::NonFiniteBarEnd`] naming the
/// first bad bar.
pub fn check_scale_bars(
    transform: &Similarity,
    bars: &[ScaleBar],
    nominal: f64,
) -> Result<ScaleBarCheck, Error> {
    if let Some(bar) = bars
        .iter()
        .position(|b| b.end_1.iter().chain(&b.end_2).any(|c| !c.is_finite()))
    {
        return Err(Error::NonFiniteBarEnd { bar });
    }
    let raw = bars.iter().map(|b| length(b.end_1, b.end_2)).collect();
    let moved = bars
        .iter()
        .map(|b| length(transform.apply(b.end_1), transform.apply(b.end_2)))
        .collect();
    Ok(ScaleBarCheck {
        nominal,
        raw: BarLengths::new(raw, nominal)?,
        transformed: BarLengths::new(moved, nominal)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::CardanAngles;

    #[test]
    fn similarity_scales_every_bar_by_s() {
        let s = 1.0 + 20e-6;
        let t = Similarity::new(
            s,
            CardanAngles {
                x: 3.0,
                y: 4.0,
                z: 5.0,
            }
            .to_matrix(),
            [1e3, 2e3, 3e3],
        );
        let bars = [
            ScaleBar {
                end_1: [0.0; 3],
                end_2: [1001.573, 0.0, 0.0],
            },
            ScaleBar {
                end_1: [10.0, 10.0, 10.0],
                end_2: [10.0, 1011.563, 10.0],
            },
        ];
        let c = check_scale_bars(&t, &bars, 1001.573).unwrap();
        assert!((c.raw.errors[0]).abs() < 1e-12);
        assert!((c.raw.errors[1] + 0.01).abs() < 1e-9);
        assert!((c.transformed.lengths[0] - 1001.573 * s).abs() < 1e-9);
        assert!((c.transformed.range - c.raw.range * s).abs() < 1e-9);
    }

    #[test]
    fn bad_input_is_named() {
        let ok = ScaleBar {
            end_1: [0.0; 3],
            end_2: [1.0, 0.0, 0.0],
        };
        let bad = ScaleBar {
            end_1: [0.0; 3],
            end_2: [1.0, f64::NAN, 0.0],
        };
        let id = Similarity::identity();
        assert_eq!(
            check_scale_bars(&id, &[ok, bad], 1.0).unwrap_err(),
            Error::NonFiniteBarEnd { bar: 1 }
        );
        assert_eq!(check_scale_bars(&id, &[], 1.0).unwrap_err(), Error::NoBars);
        assert!(matches!(
            check_scale_bars(&id, &[ok], -1.0),
            Err(Error::InvalidNominalLength { .. })
        ));
    }
}
