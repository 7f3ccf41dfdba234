//! Conditions that do not stop a fit but that a metrologist must see.

use core::fmt;

use crate::message::{self, Details, Value};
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

impl Warning {
    /// The machine-readable code; the message catalogue's key is `warning.<code>`.
    pub fn code(&self) -> &'static str {
        match self {
            Warning::Reflection { .. } => "reflection",
            Warning::WeakGeometry { .. } => "weak_geometry",
            Warning::SmallSpread { .. } => "small_spread",
            Warning::GimbalLock => "gimbal_lock",
            Warning::LargeScale { .. } => "large_scale",
            Warning::DuplicatePoint { .. } => "duplicate_point",
            Warning::DiagnosticsSkipped { .. } => "diagnostics_skipped",
        }
    }

    /// The figures the message shows, by name. Indices stay 0-based ([`Value::Index`]).
    pub fn details(&self) -> Details {
        use Value::{Count, Float, Index, Text};
        match *self {
            Warning::Reflection { ratio } => vec![("ratio", Float(ratio))],
            Warning::WeakGeometry {
                frame,
                conditioning,
            } => vec![
                ("frame", Text(frame.name())),
                ("conditioning", Float(conditioning)),
            ],
            Warning::SmallSpread { frame, ratio } => vec![
                ("frame", Text(frame.name())),
                ("ratio", Float(ratio)),
                // Of the 16 significant digits of a double, what the spread keeps.
                (
                    "digits",
                    Count((16.0 - ratio.log10()).clamp(0.0, 16.0).round() as usize),
                ),
            ],
            Warning::GimbalLock => vec![],
            Warning::LargeScale { ppm } => vec![("ppm", Float(ppm))],
            Warning::DuplicatePoint {
                frame,
                first,
                second,
            } => vec![
                ("frame", Text(frame.name())),
                ("first", Index(first)),
                ("second", Index(second)),
            ],
            Warning::DiagnosticsSkipped { points, limit } => {
                vec![("points", Count(points)), ("limit", Count(limit))]
            }
        }
    }
}

/// The text of `warning.<code>` in web/src/lib/catalogue/en.json, filled from
/// [`Warning::details`].
impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        message::write(f, "warning", self.code(), &self.details())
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
            "Points 1 and 5 have identical coordinates in frame A; is a row repeated?"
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
    }

    #[test]
    fn every_warning_code_has_a_catalogue_entry_whose_placeholders_are_filled() {
        let all = [
            Warning::Reflection { ratio: 1e3 },
            Warning::WeakGeometry {
                frame: Frame::A,
                conditioning: 500.0,
            },
            Warning::SmallSpread {
                frame: Frame::B,
                ratio: 1e9,
            },
            Warning::GimbalLock,
            Warning::LargeScale { ppm: 1e6 },
            Warning::DuplicatePoint {
                frame: Frame::A,
                first: 0,
                second: 1,
            },
            Warning::DiagnosticsSkipped {
                points: 1,
                limit: 0,
            },
        ];
        for w in &all {
            // No wildcard: a new variant must be added to the list above.
            match w {
                Warning::Reflection { .. }
                | Warning::WeakGeometry { .. }
                | Warning::SmallSpread { .. }
                | Warning::GimbalLock
                | Warning::LargeScale { .. }
                | Warning::DuplicatePoint { .. }
                | Warning::DiagnosticsSkipped { .. } => {}
            }
            let key = format!("warning.{}", w.code());
            assert!(message::template(&key).is_some(), "{key} is not in en.json");
            let text = w.to_string();
            assert!(!text.contains('{') && !text.contains('#'), "{key}: {text}");
        }
        assert!(all[6].to_string().contains("1 point is over"), "{}", all[6]);
    }
}
