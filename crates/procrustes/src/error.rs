//! The errors a fit, a transform or a scale-bar check can return.
//!
//! Every message names the point (1-based, in input order) or the bar where there is one, so a
//! user can find the offending row. The texts come from the message catalogue (see
//! [`crate::message`]); [`Error::code`] and [`Error::details`] are what a user interface needs
//! to write them in another language.

use core::fmt;

use crate::message::{self, Details, Value};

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
    /// The points are not collinear in a frame, but so nearly that the cross-covariance of the
    /// two lists does not fix the rotation about their line (the off-line spread is lost in the
    /// measurement noise).
    NearlyCollinear {
        /// The frame with the weaker geometry.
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
    /// A given transform's scale is not a finite number in
    /// [`MIN_SCALE`](crate::similarity::MIN_SCALE)`..=`[`MAX_SCALE`](crate::similarity::MAX_SCALE).
    TransformScale {
        /// The scale given.
        scale: f64,
    },
    /// A given transform's rotation or translation has a NaN or infinite element.
    NonFiniteTransform,
    /// A given rotation matrix is not orthonormal to within
    /// [`ORTHONORMAL_TOLERANCE`](crate::similarity::ORTHONORMAL_TOLERANCE).
    NotOrthonormal {
        /// `max |RᵀR − I|`.
        deviation: f64,
    },
    /// A given rotation matrix is orthonormal but a reflection, `det R = −1`.
    ReflectionMatrix {
        /// `det R`.
        determinant: f64,
    },
    /// A significance level or power of the tests is not a probability strictly between 0
    /// and 1.
    InvalidTestOption {
        /// `alpha`, `alpha0` or `beta`.
        option: &'static str,
        /// The value given.
        value: f64,
    },
    /// The power β of the tests is not more than their level α0.
    PowerBelowLevel {
        /// β.
        beta: f64,
        /// α0.
        alpha0: f64,
    },
    /// The tests were asked about a fit without redundancy.
    ZeroRedundancy,
    /// The tests were given an Ω that is negative or not finite.
    InvalidOmega {
        /// Ω.
        omega: f64,
    },
    /// The per-point inputs of the tests differ in length.
    TestInputMismatch {
        /// Length of the list that differs.
        found: usize,
        /// Number of points (residuals).
        points: usize,
    },
    /// A field of an instrument model is not allowed.
    InvalidInstrument {
        /// The instrument's frame.
        frame: Frame,
        /// `distance_a`, `distance_b`, `angle_h`, `angle_v` or `position`.
        field: &'static str,
        /// The value given (the first bad coordinate of the position).
        value: f64,
    },
    /// A point lies at the instrument's position: its direction is undefined.
    PointAtInstrument {
        /// The instrument's frame.
        frame: Frame,
        /// Index of the point.
        point: usize,
    },
    /// A point lies straight above or below the instrument, where the horizontal angle is
    /// undefined.
    PointAtZenith {
        /// The instrument's frame.
        frame: Frame,
        /// Index of the point.
        point: usize,
    },
    /// A covariance list and the point lists differ in length.
    CovarianceCountMismatch {
        /// The frame whose covariances were given.
        frame: Frame,
        /// Number of covariances given.
        covariances: usize,
        /// Number of common points.
        points: usize,
    },
    /// The in-fit flags and the point lists differ in length.
    InFitCountMismatch {
        /// Number of flags given.
        flags: usize,
        /// Number of common points.
        points: usize,
    },
    /// A covariance element is NaN or infinite.
    NonFiniteCovariance {
        /// The frame of the covariance.
        frame: Frame,
        /// Index of the point.
        point: usize,
    },
    /// A covariance is not symmetric.
    AsymmetricCovariance {
        /// The frame of the covariance.
        frame: Frame,
        /// Index of the point.
        point: usize,
    },
    /// A covariance has a negative eigenvalue (a variance below 0 in some direction).
    NegativeCovariance {
        /// The frame of the covariance.
        frame: Frame,
        /// Index of the point.
        point: usize,
        /// The smallest eigenvalue.
        eigenvalue: f64,
    },
    /// A point in the fit has a singular combined covariance `C_A + S²·R·C_B·Rᵀ`, typically
    /// because it is exact in both frames, so it cannot be weighted.
    SingularCovariance {
        /// Index of the point.
        point: usize,
    },
    /// A held parameter's value is not allowed (not finite, or a scale that is not a positive
    /// factor).
    InvalidLock {
        /// The parameter's name: `tx`, `ty`, `tz`, `εX`, `εY`, `εZ` or `S`.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// The centre point of the translation is not one of the common points.
    CentreOutOfRange {
        /// Index given.
        point: usize,
        /// Number of common points.
        points: usize,
    },
    /// The free parameters leave no redundancy: `3·points ≤ free`.
    NoRedundancy {
        /// Points in the fit.
        points: usize,
        /// Free parameters.
        free: usize,
    },
    /// The rigorous adjustment did not converge within the iteration limit.
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The last step, relative to the convergence tolerance's scale (see
        /// [`crate::adjust`](crate::adjust())).
        change: f64,
    },
    /// The variance factor of a propagation is not a finite number ≥ 0.
    InvalidVarianceFactor {
        /// The factor given.
        factor: f64,
    },
}

impl Frame {
    /// `"A"` or `"B"`, as the messages show it.
    pub fn name(self) -> &'static str {
        match self {
            Frame::A => "A",
            Frame::B => "B",
        }
    }
}

impl Axis {
    /// `"x"`, `"y"` or `"z"`.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "frame {}", self.name())
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Error {
    /// The machine-readable code; the message catalogue's key is `error.<code>`.
    pub fn code(&self) -> &'static str {
        match self {
            Error::TooFewPoints { .. } => "too_few_points",
            Error::TooFewUsedPoints { .. } => "too_few_used_points",
            Error::LengthMismatch { .. } => "length_mismatch",
            Error::WeightCountMismatch { .. } => "weight_count_mismatch",
            Error::NonFinite { .. } => "non_finite",
            Error::InvalidWeight { .. } => "invalid_weight",
            Error::AllWeightsZero => "all_weights_zero",
            Error::InvalidScale { .. } => "invalid_scale",
            Error::Coincident { .. } => "coincident",
            Error::Collinear { .. } => "collinear",
            Error::NearlyCollinear { .. } => "nearly_collinear",
            Error::IndeterminateRotation => "indeterminate_rotation",
            Error::Numerical { .. } => "numerical",
            Error::InvalidNominalLength { .. } => "invalid_nominal_length",
            Error::NonFiniteBarEnd { .. } => "non_finite_bar_end",
            Error::NoBars => "no_bars",
            Error::NoPoints => "no_points",
            Error::Overflow => "overflow",
            Error::TransformScale { .. } => "transform_scale",
            Error::NonFiniteTransform => "non_finite_transform",
            Error::NotOrthonormal { .. } => "not_orthonormal",
            Error::ReflectionMatrix { .. } => "reflection_matrix",
            Error::InvalidTestOption { .. } => "invalid_test_option",
            Error::PowerBelowLevel { .. } => "power_below_level",
            Error::ZeroRedundancy => "zero_redundancy",
            Error::InvalidOmega { .. } => "invalid_omega",
            Error::TestInputMismatch { .. } => "test_input_mismatch",
            Error::InvalidInstrument { .. } => "invalid_instrument",
            Error::PointAtInstrument { .. } => "point_at_instrument",
            Error::PointAtZenith { .. } => "point_at_zenith",
            Error::CovarianceCountMismatch { .. } => "covariance_count_mismatch",
            Error::InFitCountMismatch { .. } => "in_fit_count_mismatch",
            Error::NonFiniteCovariance { .. } => "non_finite_covariance",
            Error::AsymmetricCovariance { .. } => "asymmetric_covariance",
            Error::NegativeCovariance { .. } => "negative_covariance",
            Error::SingularCovariance { .. } => "singular_covariance",
            Error::InvalidLock { .. } => "invalid_lock",
            Error::CentreOutOfRange { .. } => "centre_out_of_range",
            Error::NoRedundancy { .. } => "no_redundancy",
            Error::NotConverged { .. } => "not_converged",
            Error::InvalidVarianceFactor { .. } => "invalid_variance_factor",
        }
    }

    /// The figures the message shows, by name. Indices stay 0-based ([`Value::Index`]).
    pub fn details(&self) -> Details {
        use Value::{Count, Float, Index, Text};
        match *self {
            Error::TooFewPoints { found } => vec![("found", Count(found))],
            Error::TooFewUsedPoints { used } => vec![("used", Count(used))],
            Error::LengthMismatch { a, b } => vec![("a", Count(a)), ("b", Count(b))],
            Error::WeightCountMismatch { weights, points } => {
                vec![("weights", Count(weights)), ("points", Count(points))]
            }
            Error::NonFinite { frame, point, axis } => vec![
                ("frame", Text(frame.name())),
                ("point", Index(point)),
                ("axis", Text(axis.name())),
            ],
            Error::InvalidWeight { point, weight } => {
                vec![("point", Index(point)), ("weight", Float(weight))]
            }
            Error::InvalidScale { scale } | Error::TransformScale { scale } => {
                vec![("scale", Float(scale))]
            }
            Error::Coincident { frame, point } => {
                vec![("frame", Text(frame.name())), ("point", Index(point))]
            }
            Error::Collinear { frame, used, ratio }
            | Error::NearlyCollinear { frame, used, ratio } => {
                vec![
                    ("frame", Text(frame.name())),
                    ("used", Count(used)),
                    ("ratio", Float(ratio)),
                ]
            }
            Error::Numerical { what } => vec![("what", Text(what))],
            Error::InvalidNominalLength { length } => vec![("length", Float(length))],
            Error::NonFiniteBarEnd { bar } => vec![("bar", Index(bar))],
            Error::NotOrthonormal { deviation } => vec![("deviation", Float(deviation))],
            Error::ReflectionMatrix { determinant } => vec![("determinant", Float(determinant))],
            Error::InvalidTestOption { option, value } => {
                vec![("option", Text(option)), ("value", Float(value))]
            }
            Error::PowerBelowLevel { beta, alpha0 } => {
                vec![("beta", Float(beta)), ("alpha0", Float(alpha0))]
            }
            Error::InvalidOmega { omega } => vec![("omega", Float(omega))],
            Error::TestInputMismatch { found, points } => {
                vec![("found", Count(found)), ("points", Count(points))]
            }
            Error::InvalidInstrument {
                frame,
                field,
                value,
            } => vec![
                ("frame", Text(frame.name())),
                ("field", Text(field)),
                ("value", Float(value)),
            ],
            Error::PointAtInstrument { frame, point } | Error::PointAtZenith { frame, point } => {
                vec![("frame", Text(frame.name())), ("point", Index(point))]
            }
            Error::CovarianceCountMismatch {
                frame,
                covariances,
                points,
            } => vec![
                ("frame", Text(frame.name())),
                ("covariances", Count(covariances)),
                ("points", Count(points)),
            ],
            Error::InFitCountMismatch { flags, points } => {
                vec![("flags", Count(flags)), ("points", Count(points))]
            }
            Error::NonFiniteCovariance { frame, point }
            | Error::AsymmetricCovariance { frame, point } => {
                vec![("frame", Text(frame.name())), ("point", Index(point))]
            }
            Error::NegativeCovariance {
                frame,
                point,
                eigenvalue,
            } => vec![
                ("frame", Text(frame.name())),
                ("point", Index(point)),
                ("eigenvalue", Float(eigenvalue)),
            ],
            Error::SingularCovariance { point } => vec![("point", Index(point))],
            Error::InvalidLock { parameter, value } => {
                vec![("parameter", Text(parameter)), ("value", Float(value))]
            }
            Error::CentreOutOfRange { point, points } => {
                vec![("point", Index(point)), ("points", Count(points))]
            }
            Error::NoRedundancy { points, free } => {
                vec![("points", Count(points)), ("free", Count(free))]
            }
            Error::NotConverged { iterations, change } => {
                vec![("iterations", Count(iterations)), ("change", Float(change))]
            }
            Error::InvalidVarianceFactor { factor } => vec![("value", Float(factor))],
            Error::AllWeightsZero
            | Error::IndeterminateRotation
            | Error::NoBars
            | Error::NoPoints
            | Error::Overflow
            | Error::NonFiniteTransform
            | Error::ZeroRedundancy => vec![],
        }
    }
}

/// The text of `error.<code>` in web/src/lib/catalogue/en.json, filled from [`Error::details`].
impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        message::write(f, "error", self.code(), &self.details())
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
        assert_eq!(
            Error::NotOrthonormal { deviation: 0.25 }.to_string(),
            "the rotation matrix is not orthonormal: max |RᵀR − I| is 0.250, more than the \
             tolerance of 1e-9"
        );
    }

    /// One of every variant; the match without a wildcard fails to compile when one is added.
    fn every_error() -> Vec<Error> {
        let all = vec![
            Error::TooFewPoints { found: 1 },
            Error::TooFewUsedPoints { used: 2 },
            Error::LengthMismatch { a: 1, b: 3 },
            Error::WeightCountMismatch {
                weights: 1,
                points: 4,
            },
            Error::NonFinite {
                frame: Frame::A,
                point: 0,
                axis: Axis::X,
            },
            Error::InvalidWeight {
                point: 1,
                weight: f64::NAN,
            },
            Error::AllWeightsZero,
            Error::InvalidScale { scale: -1.0 },
            Error::Coincident {
                frame: Frame::B,
                point: 2,
            },
            Error::Collinear {
                frame: Frame::A,
                used: 4,
                ratio: 1e-9,
            },
            Error::NearlyCollinear {
                frame: Frame::B,
                used: 5,
                ratio: 1e-6,
            },
            Error::IndeterminateRotation,
            Error::Numerical { what: "SVD" },
            Error::InvalidNominalLength { length: 0.0 },
            Error::NonFiniteBarEnd { bar: 0 },
            Error::NoBars,
            Error::NoPoints,
            Error::Overflow,
            Error::TransformScale { scale: 0.0 },
            Error::NonFiniteTransform,
            Error::NotOrthonormal { deviation: 1.0 },
            Error::ReflectionMatrix { determinant: -1.0 },
            Error::InvalidTestOption {
                option: "beta",
                value: 1.5,
            },
            Error::PowerBelowLevel {
                beta: 0.01,
                alpha0: 0.05,
            },
            Error::ZeroRedundancy,
            Error::InvalidOmega { omega: -1.0 },
            Error::TestInputMismatch {
                found: 2,
                points: 3,
            },
            Error::InvalidInstrument {
                frame: Frame::B,
                field: "angle_h",
                value: 0.0,
            },
            Error::PointAtInstrument {
                frame: Frame::A,
                point: 4,
            },
            Error::PointAtZenith {
                frame: Frame::B,
                point: 0,
            },
            Error::CovarianceCountMismatch {
                frame: Frame::B,
                covariances: 2,
                points: 5,
            },
            Error::InFitCountMismatch {
                flags: 1,
                points: 4,
            },
            Error::NonFiniteCovariance {
                frame: Frame::A,
                point: 0,
            },
            Error::AsymmetricCovariance {
                frame: Frame::B,
                point: 1,
            },
            Error::NegativeCovariance {
                frame: Frame::A,
                point: 2,
                eigenvalue: -1e-6,
            },
            Error::SingularCovariance { point: 3 },
            Error::InvalidLock {
                parameter: "S",
                value: 0.0,
            },
            Error::CentreOutOfRange {
                point: 9,
                points: 4,
            },
            Error::NoRedundancy { points: 2, free: 7 },
            Error::NotConverged {
                iterations: 50,
                change: 3.5,
            },
            Error::InvalidVarianceFactor { factor: -1.0 },
        ];
        for e in &all {
            match e {
                Error::TooFewPoints { .. }
                | Error::TooFewUsedPoints { .. }
                | Error::LengthMismatch { .. }
                | Error::WeightCountMismatch { .. }
                | Error::NonFinite { .. }
                | Error::InvalidWeight { .. }
                | Error::AllWeightsZero
                | Error::InvalidScale { .. }
                | Error::Coincident { .. }
                | Error::Collinear { .. }
                | Error::NearlyCollinear { .. }
                | Error::IndeterminateRotation
                | Error::Numerical { .. }
                | Error::InvalidNominalLength { .. }
                | Error::NonFiniteBarEnd { .. }
                | Error::NoBars
                | Error::NoPoints
                | Error::Overflow
                | Error::TransformScale { .. }
                | Error::NonFiniteTransform
                | Error::NotOrthonormal { .. }
                | Error::ReflectionMatrix { .. }
                | Error::InvalidTestOption { .. }
                | Error::PowerBelowLevel { .. }
                | Error::ZeroRedundancy
                | Error::InvalidOmega { .. }
                | Error::TestInputMismatch { .. }
                | Error::InvalidInstrument { .. }
                | Error::PointAtInstrument { .. }
                | Error::PointAtZenith { .. }
                | Error::CovarianceCountMismatch { .. }
                | Error::InFitCountMismatch { .. }
                | Error::NonFiniteCovariance { .. }
                | Error::AsymmetricCovariance { .. }
                | Error::NegativeCovariance { .. }
                | Error::SingularCovariance { .. }
                | Error::InvalidLock { .. }
                | Error::CentreOutOfRange { .. }
                | Error::NoRedundancy { .. }
                | Error::NotConverged { .. }
                | Error::InvalidVarianceFactor { .. } => {}
            }
        }
        all
    }

    #[test]
    fn every_error_code_has_a_catalogue_entry_whose_placeholders_are_filled() {
        let mut codes: Vec<&str> = every_error().iter().map(Error::code).collect();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), every_error().len(), "codes must be distinct");
        for e in every_error() {
            let key = format!("error.{}", e.code());
            assert!(message::template(&key).is_some(), "{key} is not in en.json");
            let text = e.to_string();
            assert!(!text.contains('{') && !text.contains('#'), "{key}: {text}");
        }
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
