//! wasm-bindgen adapter over [`procrustes`]: flat `Float64Array`s of x, y, z triples in, result
//! objects with typed-array getters out. It converts types and errors and does nothing else.
//!
//! For large inputs, [`CommonPoints`] and [`fit_points`] keep the coordinates and the per-point
//! results in wasm memory, read and written through views (see the `points` module for the
//! views' lifetime rule), and compute the leave-one-out residuals by chunks.
//!
//! Errors are `JsError`s whose message is `code<TAB>details-json`, so that the TypeScript facade
//! can rebuild a typed error and write its text in the user's language.

use wasm_bindgen::prelude::*;

mod adjust;
mod convert;
mod points;
mod results;
mod testing;

pub use adjust::{adjust, transform_points, AdjustResult, TransformedPoints};
pub use points::{fit_points, CommonPoints};
pub use results::{FitResult, ScaleBarResult, Score, Stats, Transform};
pub use testing::{instrument_covariances, snoop, test_adjustment_js, SnoopResult, Tests};

use convert::{error, model, triples};

/// Fits `B → A` to the common points: `a` and `b` hold x, y, z of each point in turn.
///
/// `model` is `"similarity"`, `"rigid"` or `"fixed_scale"` (then `fixed_scale` is the factor).
/// `weights` is one weight ≥ 0 per point, or undefined. Diagnostics (leave-one-out residuals,
/// duplicate check) run up to `diagnostics_limit` points.
///
/// # Errors
/// Any [`procrustes::Error`], and arrays whose length is not a multiple of 3.
#[wasm_bindgen]
pub fn fit(
    a: &[f64],
    b: &[f64],
    weights: Option<Vec<f64>>,
    model_kind: &str,
    fixed_scale: f64,
    diagnostics_limit: u32,
) -> Result<FitResult, JsError> {
    let model = model(model_kind, fixed_scale)?;
    let (a, b) = (triples(a, "A")?, triples(b, "B")?);
    points::fit_lists(a, b, weights.as_deref(), model, diagnostics_limit, 0)
}

/// Scores points already carried into A (by any method) against A: residuals `B′ − A`.
///
/// # Errors
/// Lists of different lengths, no points, or non-finite coordinates.
#[wasm_bindgen]
pub fn score(transformed: &[f64], reference: &[f64]) -> Result<Score, JsError> {
    procrustes::score(triples(transformed, "B")?, triples(reference, "A")?)
        .map(Score::from)
        .map_err(|e| error(&e))
}

/// The scale-bar check: `ends` holds 6 numbers per bar (both ends, measured in B).
///
/// # Errors
/// No bars, a bad nominal length, or a non-finite end.
#[wasm_bindgen(js_name = checkScaleBars)]
pub fn check_scale_bars(
    transform: &Transform,
    ends: &[f64],
    nominal: f64,
) -> Result<ScaleBarResult, JsError> {
    let (bars, rest) = ends.as_chunks::<6>();
    if !rest.is_empty() {
        return Err(convert::shape_error("bars", 6));
    }
    let bars: Vec<procrustes::ScaleBar> = bars
        .iter()
        .map(|c| procrustes::ScaleBar {
            end_1: [c[0], c[1], c[2]],
            end_2: [c[3], c[4], c[5]],
        })
        .collect();
    procrustes::check_scale_bars(transform.inner(), &bars, nominal)
        .map(ScaleBarResult::from)
        .map_err(|e| error(&e))
}
