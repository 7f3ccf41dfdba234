//! The rigorous adjustment across the boundary: flat arrays of covariances (9 numbers per point,
//! row by row), locks as 7 numbers with NaN for a free parameter, and a result object whose
//! getters return typed arrays.

use procrustes::{Adjustment, Centre, Cov3, Locks, PARAMETER_COUNT};
use wasm_bindgen::prelude::*;

use crate::convert::{error, json_string, shape_error, triples};
use crate::results::Transform;

/// Views a flat array of 9 numbers per point as covariances; `None` for a length that is not a
/// multiple of 9.
fn as_covariances(flat: &[f64]) -> Option<&[Cov3]> {
    let (rows, rest) = flat.as_chunks::<3>();
    let (covs, rest_rows) = rows.as_chunks::<3>();
    (rest.is_empty() && rest_rows.is_empty()).then_some(covs)
}

pub(crate) fn covariances<'a>(flat: &'a [f64], what: &str) -> Result<&'a [Cov3], JsError> {
    as_covariances(flat).ok_or_else(|| shape_error(what, 9))
}

// The converters below return the error as `code<TAB>details`, so native tests can read it
// (a `JsError` only exists in wasm).

pub(crate) fn locks(values: &[f64]) -> Result<Locks, String> {
    let Ok(values) = <[f64; PARAMETER_COUNT]>::try_from(values) else {
        return Err(format!("lock_count\t{{\"given\":{}}}", values.len()));
    };
    Ok(Locks(values.map(|v| (!v.is_nan()).then_some(v))))
}

pub(crate) fn centre(kind: &str, point: u32) -> Result<Centre, String> {
    match kind {
        "origin" => Ok(Centre::Origin),
        "centroid" => Ok(Centre::Centroid),
        "point" => Ok(Centre::Point(point as usize)),
        other => Err(format!(
            "invalid_centre\t{{\"given\":{}}}",
            json_string(other)
        )),
    }
}

fn flat9(m: &[Cov3]) -> Vec<f64> {
    m.as_flattened().as_flattened().to_vec()
}

/// Adjusts `B → A` rigorously (Gauss–Helmert) with errors in both frames.
///
/// `cov_a`, `cov_b`: 9 numbers per point, row by row, or undefined (exact; both undefined give
/// the unit covariance in A). `in_fit`: 1 per point in the fit, or undefined for all. `locks`: 7
/// values tx, ty, tz, εX, εY, εZ (degrees), S, NaN where free. `centre_kind` is `"origin"`,
/// `"centroid"` or `"point"` (then `centre_point` is the 0-based point).
///
/// # Errors
/// Any [`procrustes::Error`] of [`procrustes::adjust`], arrays whose length is not a multiple of
/// 3 (points) or 9 (covariances), `lock_count` unless there are 7 locks, and `invalid_centre`.
#[allow(clippy::too_many_arguments)] // the flat boundary of one call
#[wasm_bindgen]
pub fn adjust(
    a: &[f64],
    b: &[f64],
    cov_a: Option<Vec<f64>>,
    cov_b: Option<Vec<f64>>,
    in_fit: Option<Vec<u8>>,
    locks: &[f64],
    centre_kind: &str,
    centre_point: u32,
    max_iterations: u32,
) -> Result<AdjustResult, JsError> {
    let args = AdjustArgs {
        cov_a,
        cov_b,
        in_fit,
        locks,
        centre_kind,
        centre_point,
        max_iterations,
    };
    args.with(|options| {
        procrustes::adjust(triples(a, "A")?, triples(b, "B")?, options)
            .map(AdjustResult)
            .map_err(|e| error(&e))
    })
}

/// The adjustment's options as they cross the boundary, shared by `adjust` and `snoop`.
pub(crate) struct AdjustArgs<'a> {
    pub cov_a: Option<Vec<f64>>,
    pub cov_b: Option<Vec<f64>>,
    pub in_fit: Option<Vec<u8>>,
    pub locks: &'a [f64],
    pub centre_kind: &'a str,
    pub centre_point: u32,
    pub max_iterations: u32,
}

impl AdjustArgs<'_> {
    /// Checks and converts the arguments, and runs `f` with the options they make.
    pub fn with<R>(
        &self,
        f: impl FnOnce(&procrustes::AdjustOptions<'_>) -> Result<R, JsError>,
    ) -> Result<R, JsError> {
        let cov_a = self
            .cov_a
            .as_deref()
            .map(|c| covariances(c, "cov_a"))
            .transpose()?;
        let cov_b = self
            .cov_b
            .as_deref()
            .map(|c| covariances(c, "cov_b"))
            .transpose()?;
        let in_fit: Option<Vec<bool>> = self
            .in_fit
            .as_ref()
            .map(|f| f.iter().map(|&x| x != 0).collect());
        f(&procrustes::AdjustOptions {
            cov_a,
            cov_b,
            in_fit: in_fit.as_deref(),
            locks: locks(self.locks).map_err(|e| JsError::new(&e))?,
            centre: centre(self.centre_kind, self.centre_point).map_err(|e| JsError::new(&e))?,
            max_iterations: self.max_iterations as usize,
        })
    }
}

/// Carries points measured in B (x, y, z triples) into A with their covariances; `cov` holds 9
/// numbers per point or is undefined (exact points), `variance_factor` is s0² (1 when the σ are
/// known a priori, σ̂0² when estimated).
///
/// # Errors
/// Shapes, non-finite coordinates, bad covariances naming the point, a bad variance factor.
#[wasm_bindgen(js_name = transformPoints)]
pub fn transform_points(
    result: &AdjustResult,
    points: &[f64],
    cov: Option<Vec<f64>>,
    variance_factor: f64,
) -> Result<TransformedPoints, JsError> {
    let cov = cov.as_deref().map(|c| covariances(c, "cov")).transpose()?;
    let moved =
        procrustes::transform_points(&result.0, triples(points, "points")?, cov, variance_factor)
            .map_err(|e| error(&e))?;
    let mut xyz = Vec::with_capacity(3 * moved.len());
    let mut cov = Vec::with_capacity(9 * moved.len());
    for (p, c) in &moved {
        xyz.extend_from_slice(p);
        cov.extend_from_slice(c.as_flattened());
    }
    Ok(TransformedPoints { xyz, cov })
}

/// Points carried into A with their covariances.
#[wasm_bindgen]
pub struct TransformedPoints {
    xyz: Vec<f64>,
    cov: Vec<f64>,
}

#[wasm_bindgen]
impl TransformedPoints {
    /// x, y, z of each point in A.
    #[wasm_bindgen(getter)]
    pub fn xyz(&self) -> Vec<f64> {
        self.xyz.clone()
    }
    /// The covariance of each, 9 numbers row by row.
    #[wasm_bindgen(getter)]
    pub fn cov(&self) -> Vec<f64> {
        self.cov.clone()
    }
}

/// The result of a rigorous adjustment, `B → A`.
#[wasm_bindgen]
pub struct AdjustResult(pub(crate) Adjustment);

impl AdjustResult {
    /// The core's result, for other bindings (the tests of the adjustment).
    pub fn inner(&self) -> &Adjustment {
        &self.0
    }
}

#[wasm_bindgen]
impl AdjustResult {
    /// The transform `a = S·R·b + T`.
    #[wasm_bindgen(getter)]
    pub fn transform(&self) -> Transform {
        Transform::from(self.0.transform)
    }
    /// tx, ty, tz, εX, εY, εZ (degrees), S.
    #[wasm_bindgen(getter)]
    pub fn parameters(&self) -> Vec<f64> {
        self.0.parameters.to_vec()
    }
    /// 1 where the parameter was estimated, 0 where held. (Not `free`: that is wasm-bindgen's
    /// destructor, and a getter of that name breaks the module's loading.)
    #[wasm_bindgen(getter, js_name = freeParameters)]
    pub fn free_parameters(&self) -> Vec<u8> {
        self.0.free.iter().map(|&f| f as u8).collect()
    }
    /// `Q_xx`, 7×7 row by row, in the units of the parameters.
    #[wasm_bindgen(getter)]
    pub fn cofactor(&self) -> Vec<f64> {
        self.0.cofactor.as_flattened().to_vec()
    }
    /// `Q_zz`, the cofactor of the parameters about the centroid of the points in the fit.
    #[wasm_bindgen(getter, js_name = centroidCofactor)]
    pub fn centroid_cofactor(&self) -> Vec<f64> {
        self.0.centroid_cofactor.as_flattened().to_vec()
    }
    /// The correlation matrix, 7×7 row by row.
    #[wasm_bindgen(getter)]
    pub fn correlation(&self) -> Vec<f64> {
        self.0.correlation().as_flattened().to_vec()
    }
    /// The centre of the translation in A, `c_A`.
    #[wasm_bindgen(getter, js_name = centreA)]
    pub fn centre_a(&self) -> Vec<f64> {
        self.0.centre_a.to_vec()
    }
    /// The centre of the translation in B, `c_B`.
    #[wasm_bindgen(getter, js_name = centreB)]
    pub fn centre_b(&self) -> Vec<f64> {
        self.0.centre_b.to_vec()
    }
    /// Gauss–Helmert steps taken.
    #[wasm_bindgen(getter)]
    pub fn iterations(&self) -> u32 {
        self.0.iterations as u32
    }
    /// `r = 3·n_fit − free`.
    #[wasm_bindgen(getter)]
    pub fn redundancy(&self) -> u32 {
        self.0.redundancy as u32
    }
    /// `Ω = Σ eᵀ·C⁻¹·e` over the points in the fit.
    #[wasm_bindgen(getter)]
    pub fn omega(&self) -> f64 {
        self.0.omega
    }
    /// `σ̂0 = √(Ω/r)`.
    #[wasm_bindgen(getter)]
    pub fn sigma0(&self) -> f64 {
        self.0.sigma0()
    }
    /// Residuals `S·R·b + T − a` of every point, x, y, z.
    #[wasm_bindgen(getter)]
    pub fn residuals(&self) -> Vec<f64> {
        self.0.residuals.as_flattened().to_vec()
    }
    /// `P = C⁻¹` of every point, 9 numbers each.
    #[wasm_bindgen(getter)]
    pub fn weights(&self) -> Vec<f64> {
        flat9(&self.0.weights)
    }
    /// Residual cofactors (in the fit) or prediction cofactors (out of it), 9 numbers each.
    #[wasm_bindgen(getter, js_name = residualCofactors)]
    pub fn residual_cofactors(&self) -> Vec<f64> {
        flat9(&self.0.residual_cofactors)
    }
    /// Redundancy numbers per coordinate, 3 per point (0 out of the fit).
    #[wasm_bindgen(getter, js_name = redundancyNumbers)]
    pub fn redundancy_numbers(&self) -> Vec<f64> {
        self.0.redundancy_numbers.as_flattened().to_vec()
    }
    /// 1 where the point was in the fit.
    #[wasm_bindgen(getter, js_name = inFit)]
    pub fn in_fit(&self) -> Vec<u8> {
        self.0.in_fit.iter().map(|&f| f as u8).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locks_and_centres_cross_the_boundary() {
        let l = locks(&[f64::NAN, 1.0, f64::NAN, 0.0, 0.0, f64::NAN, 1.0]).unwrap();
        assert_eq!(
            l,
            Locks([None, Some(1.0), None, Some(0.0), Some(0.0), None, Some(1.0)])
        );
        assert_eq!(locks(&[0.0; 6]).unwrap_err(), "lock_count\t{\"given\":6}");
        assert_eq!(centre("point", 3), Ok(Centre::Point(3)));
        assert_eq!(centre("centroid", 0), Ok(Centre::Centroid));
        assert_eq!(
            centre("mid\"dle", 0).unwrap_err(),
            "invalid_centre\t{\"given\":\"mid\\\"dle\"}"
        );
        let flat: Vec<f64> = (0..18).map(f64::from).collect();
        let c = as_covariances(&flat).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c[1][2], [15.0, 16.0, 17.0]);
        assert!(as_covariances(&flat[..10]).is_none());
        assert_eq!(as_covariances(&[]).map(<[Cov3]>::len), Some(0));
    }
}
