//! The rigorous adjustment of a station move, with errors in both frames (skeleton).

mod normals;
mod options;
mod result;

pub use options::{AdjustOptions, Centre, Cov3, Locks, PARAMETER_COUNT, PARAMETER_NAMES};
pub use result::{transform_point, Adjustment};

use crate::Error;

/// Adjusts `B → A` rigorously (Gauss–Helmert), errors in both frames.
///
/// # Errors
/// Not implemented yet.
pub fn adjust(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    options: &AdjustOptions<'_>,
) -> Result<Adjustment, Error> {
    let _ = (a, b, options);
    Err(Error::Numerical {
        what: "the rigorous adjustment is not implemented yet",
    })
}
