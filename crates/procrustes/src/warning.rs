//! Conditions that do not stop a fit but that a metrologist must see.

use core::fmt;

use crate::Frame;

/// A warning attached to a fit. Indices are 0-based in the fields and 1-based in the text.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// The unconstrained least-squares solution is a mirror image (`det(U·Vᵀ) = −1`) that fits
    /// much better than any rotation: the frames may have opposite handedness, or a coordinate
    /// may have the wrong sign. The reported R is still the best proper rotation.
    Reflection {
        /// Sum of squared residuals of the rotation over that of the mirror image.
        ratio: f64,
    },
    /// The points are nearly collinear in a frame, so the rotation about that line is weak.
    WeakGeometry {
        /// The frame.
        frame: Frame,
        /// Spread along the line over the spread off it.
        conditioning: f64,
    },
    /// The coordinates are very large against the points' spread, so few significant digits are
    /// left for the spread.
    SmallSpread {
        /// The frame.
        frame: Frame,
        /// Largest absolute coordinate over the spread.
        ratio: f64,
    },
    /// εY is ±90°, so εX and εZ cannot be told apart; εX is reported as 0 and their σ are not
    /// defined.
    GimbalLock,
    /// The fitted scale is far from 1, which usually means the frames are in different units.
    LargeScale {
        /// The scale in ppm.
        ppm: f64,
    },
    /// Two points used in the fit have identical coordinates in a frame, often a pasted row.
    DuplicatePoint {
        /// The frame.
        frame: Frame,
        /// First of the two points.
        first: usize,
        /// Second of the two points.
        second: usize,
    },
    /// Leave-one-out residuals and the duplicate check were skipped because there are too many
    /// points (see [`crate::FitOptions::diagnostics_limit`]).
    DiagnosticsSkipped {
        /// Number of common points.
        points: usize,
        /// The limit in force.
        limit: usize,
    },
}

/// Conditioning above which a frame's geometry is reported as weak.
pub const WEAK_GEOMETRY_CONDITIONING: f64 = 100.0;
/// Coordinate magnitude over spread above which [`Warning::SmallSpread`] is given.
pub const SMALL_SPREAD_RATIO: f64 = 1e8;
/// |scale − 1| above which [`Warning::LargeScale`] is given, in ppm.
pub const LARGE_SCALE_PPM: f64 = 1000.0;

/// A number to 3 significant digits, in exponent form when very large or small.
struct Sig(f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let mag = x.abs();
        if !(1e-3..1e6).contains(&mag) {
            return if x == 0.0 {
                f.write_str("0")
            } else {
                write!(f, "{x:.2e}")
            };
        }
        let decimals = (2 - mag.log10().floor() as i32).max(0) as usize;
        write!(f, "{x:.decimals$}")
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Reflection { ratio } => write!(
                f,
                "the best unconstrained fit is a mirror image ({}× smaller squared \
                 residuals than the best rotation): the frames may have opposite handedness, or a \
                 coordinate may have the wrong sign; the result shown is the best proper rotation",
                Sig(*ratio)
            ),
            Warning::WeakGeometry {
                frame,
                conditioning,
            } => write!(
                f,
                "the points are nearly collinear in {frame} (spread along the line \
                 {}× the spread off it): the rotation about that line is weakly determined",
                Sig(*conditioning)
            ),
            Warning::SmallSpread { frame, ratio } => write!(
                f,
                "in {frame} the coordinates are {}× the points' spread, leaving about {:.0} of \
                 16 significant digits for the spread",
                Sig(*ratio),
                (16.0 - ratio.log10()).max(0.0)
            ),
            Warning::GimbalLock => f.write_str(
                "εY is ±90° (gimbal lock): εX and εZ cannot be separated, so εX is shown as 0 \
                 and their σ are not given",
            ),
            Warning::LargeScale { ppm } => write!(
                f,
                "the scale differs from 1 by {} ppm: check that both frames use the same length \
                 unit",
                Sig(*ppm)
            ),
            Warning::DuplicatePoint {
                frame,
                first,
                second,
            } => write!(
                f,
                "points {} and {} have identical coordinates in {frame}; is a row repeated?",
                first + 1,
                second + 1
            ),
            Warning::DiagnosticsSkipped { points, limit } => write!(
                f,
                "leave-one-out residuals and the duplicate check were skipped: {points} points \
                 is over the limit of {limit}"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texts_are_one_based_and_carry_figures() {
        let d = Warning::DuplicatePoint {
            frame: Frame::A,
            first: 0,
            second: 4,
        };
        assert_eq!(
            d.to_string(),
            "points 1 and 5 have identical coordinates in frame A; is a row repeated?"
        );
        let s = Warning::SmallSpread {
            frame: Frame::B,
            ratio: 1e10,
        };
        assert!(s.to_string().contains("about 6 of 16"), "{s}");
        assert!(Warning::LargeScale { ppm: 999000.0 }
            .to_string()
            .contains("999000 ppm"));
        assert!(Warning::LargeScale { ppm: 2.5e7 }
            .to_string()
            .contains("2.50e7 ppm"));
        assert_eq!(Sig(0.012345).to_string(), "0.0123");
        assert_eq!(Sig(123.456).to_string(), "123");
    }
}
