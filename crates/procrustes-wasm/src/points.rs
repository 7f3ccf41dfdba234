//! Zero-copy fits for large inputs: the coordinates live in wasm memory ([`CommonPoints`]), JS
//! fills them through `Float64Array` views, and the per-point results of [`fit_points`] are read
//! as views too ([`FitResult`]'s `…Ptr()` methods). The leave-one-out residuals are computed afterwards, for any
//! range of points, so that a worker can run them in chunks with progress and cancel.
//!
//! # Views and their lifetime
//! `aPtr()`, `transformedPtr()` and the other `…Ptr()` methods give a byte offset into the
//! module's `memory.buffer`; JS wraps it as `new Float64Array(memory.buffer, ptr, length)`. A view
//! is valid until the object it points into is freed, **and** until the wasm memory next grows
//! (any allocation may grow it: a fit, a chunk, another object): growth detaches the old
//! `ArrayBuffer`, and its views then read as empty. So take views right before use, and copy
//! (`slice()`) whatever must outlive the object.
//!
//! Nothing here panics: a bad call is a `JsError`. Shape and input errors carry the usual
//! `code<TAB>details-json`; a chunk range or a points object that does not belong to the fit is a
//! caller's bug and gets a plain message (the TypeScript facade checks both first).

use std::sync::atomic::{AtomicU32, Ordering};

use procrustes::{FitOptions, FitOutputs};
use wasm_bindgen::prelude::*;

use crate::convert::{error, model, warning_json};
use crate::results::FitResult;

/// Tells [`CommonPoints`] apart, so a fit's leave-one-out is never run on other points.
static NEXT_ID: AtomicU32 = AtomicU32::new(1);

fn zeroed<T: Clone>(n: usize, zero: T) -> Result<Vec<T>, JsError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| JsError::new(&format!("cannot allocate {n} items in wasm memory")))?;
    v.resize(n, zero);
    Ok(v)
}

/// The common points of a fit in wasm memory: A and B (x, y, z per point) and optionally one
/// weight per point, all zero until JS writes them through the views.
#[wasm_bindgen]
pub struct CommonPoints {
    a: Vec<[f64; 3]>,
    b: Vec<[f64; 3]>,
    weights: Option<Vec<f64>>,
    id: u32,
}

#[wasm_bindgen]
impl CommonPoints {
    /// Room for `points` common points, with one weight each when `weighted`.
    ///
    /// # Errors
    /// A plain error when wasm memory cannot grow that far (24 bytes per point and frame).
    #[wasm_bindgen(constructor)]
    pub fn new(points: u32, weighted: bool) -> Result<CommonPoints, JsError> {
        let n = points as usize;
        Ok(CommonPoints {
            a: zeroed(n, [0.0; 3])?,
            b: zeroed(n, [0.0; 3])?,
            weights: if weighted {
                Some(zeroed(n, 0.0)?)
            } else {
                None
            },
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        })
    }
    /// The number of common points.
    #[wasm_bindgen(getter)]
    pub fn points(&self) -> u32 {
        self.a.len() as u32
    }
    /// Whether the points carry weights.
    #[wasm_bindgen(getter)]
    pub fn weighted(&self) -> bool {
        self.weights.is_some()
    }
    /// Byte offset of A's 3·points doubles (x, y, z per point) in `memory.buffer`.
    #[wasm_bindgen(js_name = aPtr)]
    pub fn a_ptr(&mut self) -> *mut f64 {
        self.a.as_mut_ptr().cast()
    }
    /// Byte offset of B's 3·points doubles in `memory.buffer`.
    #[wasm_bindgen(js_name = bPtr)]
    pub fn b_ptr(&mut self) -> *mut f64 {
        self.b.as_mut_ptr().cast()
    }
    /// Byte offset of the `points` weights in `memory.buffer`, 0 when unweighted.
    #[wasm_bindgen(js_name = weightsPtr)]
    pub fn weights_ptr(&mut self) -> *mut f64 {
        self.weights
            .as_mut()
            .map_or(core::ptr::null_mut(), |w| w.as_mut_ptr())
    }
}

impl CommonPoints {
    fn weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }
}

/// Fits `B → A` to the common points in wasm memory, as [`crate::fit`] does to arrays: the same
/// options, and the same results bit for bit, without copying the coordinates in or the
/// per-point results out.
///
/// With `diagnostics_limit` ≥ the number of points the leave-one-out residuals and the duplicate
/// check run in the fit, as in [`crate::fit`]; below it (0 defers them always) the warnings say
/// they were skipped, and [`FitResult::leave_one_out_range`] and
/// [`FitResult::duplicate_warnings_json`] compute them afterwards, at any size.
///
/// # Errors
/// Any [`procrustes::Error`] (a non-finite coordinate or weight names its point), an unknown
/// model, an invalid fixed scale.
#[wasm_bindgen(js_name = fitPoints)]
pub fn fit_points(
    points: &CommonPoints,
    model_kind: &str,
    fixed_scale: f64,
    diagnostics_limit: u32,
) -> Result<FitResult, JsError> {
    let model = model(model_kind, fixed_scale)?;
    fit_lists(
        &points.a,
        &points.b,
        points.weights(),
        model,
        diagnostics_limit,
        points.id,
    )
}

/// The one fit behind [`crate::fit`] and [`fit_points`].
pub(crate) fn fit_lists(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    weights: Option<&[f64]>,
    model: procrustes::Model,
    diagnostics_limit: u32,
    points_id: u32,
) -> Result<FitResult, JsError> {
    let options = FitOptions {
        model,
        weights,
        diagnostics_limit: diagnostics_limit as usize,
    };
    let mut out = FitOutputs::default();
    let summary = procrustes::fit_into(a, b, &options, &mut out).map_err(|e| error(&e))?;
    let n = a.len();
    let leave_one_out = (n <= options.diagnostics_limit)
        .then(|| {
            summary
                .state
                .leave_one_out(a, b, weights, &out.residuals, 0..n)
        })
        .flatten()
        .map(nan_where_undefined);
    Ok(FitResult {
        summary,
        out,
        leave_one_out,
        points_id,
    })
}

fn nan_where_undefined(d: Vec<Option<f64>>) -> Vec<f64> {
    d.into_iter().map(|d| d.unwrap_or(f64::NAN)).collect()
}

/// Views and the deferred diagnostics.
#[wasm_bindgen]
impl FitResult {
    /// The number of common points fitted.
    #[wasm_bindgen(getter)]
    pub fn points(&self) -> u32 {
        self.out.residuals.len() as u32
    }
    /// Byte offset of every point of B carried into A: 3·points doubles.
    #[wasm_bindgen(js_name = transformedPtr)]
    pub fn transformed_ptr(&self) -> *const f64 {
        self.out.transformed.as_ptr().cast()
    }
    /// Byte offset of the residuals `B′ − A` of every point: 3·points doubles.
    #[wasm_bindgen(js_name = residualsPtr)]
    pub fn residuals_ptr(&self) -> *const f64 {
        self.out.residuals.as_ptr().cast()
    }
    /// Byte offset of |d| of every point: `points` doubles.
    #[wasm_bindgen(js_name = distancesPtr)]
    pub fn distances_ptr(&self) -> *const f64 {
        self.out.distances.as_ptr()
    }
    /// Byte offset of `points` bytes, 1 where the point was in the fit and 0 where not.
    #[wasm_bindgen(js_name = inFitPtr)]
    pub fn in_fit_ptr(&self) -> *const u8 {
        // A bool is one byte holding 0 or 1.
        self.out.in_fit.as_ptr().cast()
    }
    /// Leave-one-out |d| of the points `start..end` (0-based, end excluded), NaN where the other
    /// points cannot be fitted: bit for bit what the fit gives when it runs its diagnostics.
    /// About a microsecond a point natively: call it by chunks (say 50 000 points) to report
    /// progress and allow a cancel between them.
    ///
    /// # Errors
    /// `start > end`, `end` beyond the points, or `points` not the object this was fitted to
    /// (a fit of copied arrays has none).
    #[wasm_bindgen(js_name = leaveOneOutRange)]
    pub fn leave_one_out_range(
        &self,
        points: &CommonPoints,
        start: u32,
        end: u32,
    ) -> Result<Vec<f64>, JsError> {
        self.check(points)?;
        self.summary
            .state
            .leave_one_out(
                &points.a,
                &points.b,
                points.weights(),
                &self.out.residuals,
                start as usize..end as usize,
            )
            .map(nan_where_undefined)
            .ok_or_else(|| {
                JsError::new(&format!(
                    "leave-one-out range {start}..{end} is not within the {} points",
                    self.out.residuals.len()
                ))
            })
    }
    /// The duplicate-point warnings the fit gives when it runs its diagnostics (a JSON array as
    /// `warningsJson`), at any size: expected O(n), about as long as the fit.
    ///
    /// # Errors
    /// `points` not the object this was fitted to.
    #[wasm_bindgen(js_name = duplicateWarningsJson)]
    pub fn duplicate_warnings_json(&self, points: &CommonPoints) -> Result<String, JsError> {
        self.check(points)?;
        let found = self
            .summary
            .state
            .duplicates(&points.a, &points.b, points.weights())
            .unwrap_or_default();
        let items: Vec<String> = found.iter().map(warning_json).collect();
        Ok(format!("[{}]", items.join(",")))
    }
}

impl FitResult {
    fn check(&self, points: &CommonPoints) -> Result<(), JsError> {
        if points.id == self.points_id && points.a.len() == self.out.residuals.len() {
            Ok(())
        } else {
            Err(JsError::new(
                "these common points are not the ones this fit was made from",
            ))
        }
    }
}
