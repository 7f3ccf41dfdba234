//! The errors a fit, a transform or a scale-bar check can return.
//!
//! Every message names the point (1-based, in input order) or the bar where there is one, so a
//! user can find the offending row.

use core::fmt;

/// One of the two frames of a station move: `B → A`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// The reference frame, the target of the transform.
    A,
    /// The frame to transform, usually the new station.
    B,
}

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x coordinate.
    X,
    /// The y coordinate.
    Y,
    /// The z coordinate.
    Z,
}

impl Axis {
    pub(crate) const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];
}

/// Why a fit, transform or check could not be computed.
///
/// Point and bar indices are 0-based in the fields and 1-based in the `Display` text.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// Fewer than three common points were given.
    TooFewPoints {
        /// How many pairs there were.
        found: usize,
    },
    /// Fewer than three common points have a non-zero weight.
    TooFewUsedPoints {
        /// How many points have a non-zero weight.
        used: usize,
    },
    /// The two frames hold different numbers of points.
    LengthMismatch {
        /// Points in frame A.
        a: usize,
        /// Points in frame B.
        b: usize,
    },
    /// The weight list and the point lists differ in length.
    WeightCountMismatch {
        /// Number of weights given.
        weights: usize,
        /// Number of common points.
        points: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// The frame the point belongs to.
        frame: Frame,
        /// Index of the point.
        point: usize,
        /// The offending coordinate.
        axis: Axis,
    },
    /// A weight is negative, NaN or infinite.
    InvalidWeight {
        /// Index of the point.
        point: usize,
        /// The weight given.
        weight: f64,
    },
    /// Every weight is zero, so no point is left to fit.
    AllWeightsZero,
    /// A fixed scale is not a positive finite number.
    InvalidScale {
        /// The scale factor given.
        scale: f64,
    },
    /// All points used in the fit lie at one position in a frame.
    Coincident {
        /// The degenerate frame.
        frame: Frame,
        /// Index of the first used point, where all the others are too.
        point: usize,
    },
    /// All points used in the fit lie on one line in a frame, so the rotation about that line is
    /// undetermined.
    Collinear {
        /// The degenerate frame.
        frame: Frame,
        /// Number of points used.
        used: usize,
        /// Spread of the points off the line, against the spread along it.
        ratio: f64,
    },
    /// Each frame has a usable spread, but their cross-covariance does not fix a rotation, so the
    /// two lists cannot hold the same points.
    IndeterminateRotation,
    /// A run-time check of the linear algebra failed; the result would not be trustworthy.
    Numerical {
        /// What failed.
        what: &'static str,
    },
    /// A scale bar's nominal length is not a positive finite number.
    InvalidNominalLength {
        /// The length given.
        length: f64,
    },
    /// A scale-bar end coordinate is NaN or infinite.
    NonFiniteBarEnd {
        /// Index of the bar.
        bar: usize,
    },
    /// No scale bar was given.
    NoBars,
    /// No point was given to score.
    NoPoints,
    /// The coordinates are finite but so large that their squares overflow.
    Overflow,
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Frame::A => "frame A",
            Frame::B => "frame B",
        })
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::TooFewPoints { found } => write!(
                f,
                "a fit needs at least 3 common points, but {found} were given"
            ),
            Error::TooFewUsedPoints { used } => write!(
                f,
                "a fit needs at least 3 points in the fit, but only {used} have a non-zero weight"
            ),
            Error::LengthMismatch { a, b } => write!(
                f,
                "frame A has {a} points and frame B has {b}; each common point needs both"
            ),
            Error::WeightCountMismatch { weights, points } => {
                write!(f, "{weights} weights were given for {points} common points")
            }
            Error::NonFinite { frame, point, axis } => write!(
                f,
                "point {} in {frame}: the {axis} coordinate is not a finite number",
                point + 1
            ),
            Error::InvalidWeight { point, weight } => write!(
                f,
                "point {}: weight {weight} is not allowed; weights must be finite and ≥ 0",
                point + 1
            ),
            Error::AllWeightsZero => {
                f.write_str("every weight is zero, so no point is left in the fit")
            }
            Error::InvalidScale { scale } => write!(
                f,
                "fixed scale {scale} is not allowed; it must be a positive finite factor"
            ),
            Error::Coincident { frame, point } => write!(
                f,
                "all points in the fit coincide with point {} in {frame}; a rotation needs \
                 points spread in space",
                point + 1
            ),
            Error::Collinear { frame, used, ratio } => write!(
                f,
                "the {used} points in the fit lie on one line in {frame} (off-line spread \
                 {ratio:.1e} of the spread along it), so the rotation about that line is \
                 undetermined; add a point off the line"
            ),
            Error::IndeterminateRotation => f.write_str(
                "the two point lists do not determine a rotation; check that row i of each \
                 list is the same physical point",
            ),
            Error::Numerical { what } => write!(
                f,
                "internal numerical check failed ({what}); the result is withheld"
            ),
            Error::InvalidNominalLength { length } => write!(
                f,
                "nominal bar length {length} is not allowed; it must be positive and finite"
            ),
            Error::NonFiniteBarEnd { bar } => write!(
                f,
                "scale bar {}: an end coordinate is not a finite number",
                bar + 1
            ),
            Error::NoBars => f.write_str("no scale bar was given"),
            Error::NoPoints => f.write_str("no point was given"),
            Error::Overflow => f.write_str(
                "the coordinates are too large to square without overflow; rescale them",
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Checks that every coordinate of `points` is finite.
///
/// # Errors
/// [`Error::NonFinite`] naming the first bad point of `frame`.
pub(crate) fn check_finite(points: &[[f64; 3]], frame: Frame) -> Result<(), Error> {
    for (point, p) in points.iter().enumerate() {
        if let Some(axis) = p.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFinite {
                frame,
                point,
                axis: Axis::ALL[axis],
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_point_one_based() {
        let e = Error::NonFinite {
            frame: Frame::B,
            point: 6,
            axis: Axis::Y,
        };
        assert_eq!(
            e.to_string(),
            "point 7 in frame B: the y coordinate is not a finite number"
        );
        let w = Error::InvalidWeight {
            point: 0,
            weight: -1.0,
        };
        assert!(w.to_string().starts_with("point 1: weight -1"));
    }

    #[test]
    fn check_finite_finds_first_bad_coordinate() {
        let pts = [
            [0.0, 1.0, 2.0],
            [1.0, f64::NAN, 0.0],
            [f64::INFINITY, 0.0, 0.0],
        ];
        assert_eq!(
            check_finite(&pts, Frame::A),
            Err(Error::NonFinite {
                frame: Frame::A,
                point: 1,
                axis: Axis::Y
            })
        );
        assert_eq!(check_finite(&pts[..1], Frame::A), Ok(()));
    }
}
