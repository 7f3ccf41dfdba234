//! Closed-form common-point fits for moving a laser tracker (or laser radar, or theodolite pair)
//! between stations.
//!
//! The same common points are measured in a reference frame **A** and in a frame **B** (the new
//! station). [`fit`] finds the transform that carries B into A, always in that direction:
//!
//! ```text
//! a_i = S·R·b_i + T          (B → A)
//! ```
//!
//! with `R` a proper rotation (`det R = +1`), `S` a scale factor and `T` a translation, by the
//! Procrustes method of Wang et al. (2014), which is Umeyama's (1991) least-squares solution:
//!
//! 1. weighted centroids `ā`, `b̄` and the cross-covariance `F = Σ w_i (a_i − ā)(b_i − b̄)ᵀ`;
//! 2. the SVD `F = U·Σ·Vᵀ` and `R = U·D·Vᵀ`, where `D = diag(1, 1, ±1)` flips the least singular
//!    direction when `det(U·Vᵀ) = −1`, so R is never a reflection (the paper omits this guard; a
//!    [`Warning::Reflection`] says when it mattered);
//! 3. `S = tr(D·Σ) / Σ w_i |b_i − b̄|²` for the 7-parameter [`Model::Similarity`], 1 for
//!    [`Model::Rigid`] (the paper's "centre method"), or a given [`Model::FixedScale`];
//! 4. `T = ā − S·R·b̄`.
//!
//! Rotations are written as the paper's Cardan angles, `R = Rx(εX)·Ry(εY)·Rz(εZ)` (see
//! [`rotation`]), and also as a quaternion and an axis-angle.
//!
//! The statistics (see [`Statistics`]) use the residuals `e_i = b′_i − a_i` of the transformed
//! points `b′_i = S·R·b_i + T`: the paper's mean error `M = √(Σ|e_i|²/3n)`, RMS and max |error|
//! per axis, max `|d|`, the redundancy `r = 3n − p` and `σ0 = √(Σ w_i|e_i|²/r)`. The standard
//! deviations of the parameters are derived in [`Uncertainty`]'s module. Each point also gets a
//! leave-one-out residual, its `|d|` when it is left out of the fit.
//!
//! # Example: the paper's station move (Tables 1 and 2, mm)
//!
//! ```
//! use procrustes::{fit, FitOptions};
//!
//! let a = [[-952.0458, 3260.8706, -342.4913], [43.8981, 3366.9117, -339.2300],
//!          [-2528.5654, 4354.1942, -365.6666], [-1492.6758, 4593.3381, -370.4873],
//!          [246.9745, 4598.4245, -373.3131], [1692.9577, 4933.6629, -381.7215],
//!          [-345.5198, 2671.9391, -1264.6643], [3704.2927, 1321.2942, -1263.9087],
//!          [-755.5843, -3604.5443, -1229.3019]];
//! let b = [[2062.2185, -433.7100, -324.0913], [2179.1750, -1428.3200, -310.9581],
//!          [3138.2385, 1154.5054, -357.0563], [3388.7699, 121.3086, -350.9763],
//!          [3412.9933, -1618.1071, -337.3508], [3764.1522, -3060.3158, -330.5490],
//!          [1484.4124, -1055.2785, -1243.2682], [178.4586, -5119.5168, -1210.6869],
//!          [-4796.1897, -714.1886, -1241.2844]];
//! let f = fit(&a, &b, &FitOptions::default())?;
//! assert!((f.transform.scale - 1.00001291755086).abs() < 1e-12);
//! assert!((f.used.mean_error * 1000.0 - 17.1).abs() < 0.05); // µm
//! let e = f.transform.cardan_angles();
//! assert!((e.z - 89.37022846).abs() < 1e-8);
//! # Ok::<(), procrustes::Error>(())
//! ```
//!
//! Nothing here panics on bad input: every failure is an [`Error`] whose text names the point.

#![forbid(unsafe_code)]
// Index loops over x, y, z read like the formulas they implement.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod adjust;
mod diagnostics;
pub mod distributions;
mod error;
mod fit;
mod geometry;
pub mod instrument;
pub mod message;
mod model;
mod moments;
pub mod rotation;
mod scale_bar;
pub mod similarity;
pub mod snooping;
mod solve;
mod statistics;
pub mod testing;
pub mod uncertainty;
mod warning;

pub use adjust::{
    adjust, transform_point, transform_points, AdjustOptions, Adjustment, Centre, Cov3, Locks,
    PARAMETER_COUNT,
};
pub use error::{Axis, Error, Frame};
pub use fit::{
    fit, fit_into, Fit, FitOptions, FitOutputs, FitState, FitSummary, DIAGNOSTICS_LIMIT,
};
pub use instrument::{point_covariance, point_covariances, Instrument};
pub use message::{Details, Value};
pub use model::Model;
pub use nalgebra;
pub use scale_bar::{check_scale_bars, BarLengths, ScaleBar, ScaleBarCheck};
pub use similarity::Similarity;
pub use snooping::{snoop, SnoopEnd, SnoopStep, Snooping};
pub use statistics::{distance, score, Statistics};
pub use testing::{
    global_test, largest, point_tests, test_adjustment, GlobalTest, PointTest, TestOptions,
};
pub use uncertainty::Uncertainty;
pub use warning::Warning;
