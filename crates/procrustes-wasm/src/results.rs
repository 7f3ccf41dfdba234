//! Result objects handed to JavaScript. Vectors come out as `Float64Array`s: x, y, z triples for
//! points, rows for matrices.

use procrustes::{FitOutputs, FitSummary, Similarity, Statistics};
use wasm_bindgen::prelude::*;

use crate::convert::{error, triples, warning_json};

fn flat(points: &[[f64; 3]]) -> Vec<f64> {
    points.as_flattened().to_vec()
}

/// A transform `a = S·R·b + T`.
#[wasm_bindgen]
#[derive(Clone)]
pub struct Transform(Similarity);

impl Transform {
    pub(crate) fn inner(&self) -> &Similarity {
        &self.0
    }
}

impl From<Similarity> for Transform {
    fn from(t: Similarity) -> Self {
        Transform(t)
    }
}

#[wasm_bindgen]
impl Transform {
    /// A transform from S, R (9 numbers, row by row) and T (3 numbers).
    ///
    /// # Errors
    /// Arrays of the wrong length, and whatever [`Similarity::try_new`] refuses: a scale that is
    /// not a finite positive factor, non-finite elements, a rotation that is not orthonormal or
    /// is a reflection.
    #[wasm_bindgen(constructor)]
    pub fn new(scale: f64, rotation: &[f64], translation: &[f64]) -> Result<Transform, JsError> {
        let (Ok(r), Ok(t)) = (
            <&[f64; 9]>::try_from(rotation),
            <[f64; 3]>::try_from(translation),
        ) else {
            return Err(JsError::new("transform\t{}"));
        };
        let r = procrustes::nalgebra::Matrix3::from_row_slice(r);
        Similarity::try_new(scale, r, t)
            .map(Transform)
            .map_err(|e| error(&e))
    }

    /// S.
    #[wasm_bindgen(getter)]
    pub fn scale(&self) -> f64 {
        self.0.scale
    }
    /// (S − 1)·10⁶.
    #[wasm_bindgen(getter, js_name = scalePpm)]
    pub fn scale_ppm(&self) -> f64 {
        self.0.scale_ppm()
    }
    /// R, row by row.
    #[wasm_bindgen(getter)]
    pub fn rotation(&self) -> Vec<f64> {
        self.0.rotation.transpose().as_slice().to_vec()
    }
    /// T.
    #[wasm_bindgen(getter)]
    pub fn translation(&self) -> Vec<f64> {
        self.0.translation.as_slice().to_vec()
    }
    /// Cardan angles εX, εY, εZ in degrees, `R = Rx·Ry·Rz`.
    #[wasm_bindgen(getter, js_name = cardanDegrees)]
    pub fn cardan_degrees(&self) -> Vec<f64> {
        let e = self.0.cardan_angles();
        vec![e.x, e.y, e.z]
    }
    /// Unit quaternion w, x, y, z with w ≥ 0.
    #[wasm_bindgen(getter)]
    pub fn quaternion(&self) -> Vec<f64> {
        let q = self.0.quaternion();
        vec![q.w, q.x, q.y, q.z]
    }
    /// Unit axis x, y, z and the angle in degrees.
    #[wasm_bindgen(getter, js_name = axisAngle)]
    pub fn axis_angle(&self) -> Vec<f64> {
        let a = self.0.axis_angle();
        vec![a.axis[0], a.axis[1], a.axis[2], a.angle]
    }
    /// The 4×4 homogeneous matrix, row by row.
    #[wasm_bindgen(getter)]
    pub fn homogeneous(&self) -> Vec<f64> {
        self.0.homogeneous().transpose().as_slice().to_vec()
    }
    /// The inverse transform, `A → B`.
    pub fn inverse(&self) -> Transform {
        Transform(self.0.inverse())
    }
    /// Carries points (x, y, z triples) through the transform.
    ///
    /// # Errors
    /// A length that is not a multiple of 3, or a non-finite coordinate.
    pub fn apply(&self, points: &[f64]) -> Result<Vec<f64>, JsError> {
        let moved = self
            .0
            .apply_all(triples(points, "points")?)
            .map_err(|e| error(&e))?;
        Ok(flat(&moved))
    }
}

/// Residual statistics.
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct Stats(pub(crate) Statistics);

#[wasm_bindgen]
impl Stats {
    /// Points counted.
    #[wasm_bindgen(getter)]
    pub fn count(&self) -> u32 {
        self.0.count as u32
    }
    /// `M = √(Σ|e|²/3n)`.
    #[wasm_bindgen(getter, js_name = meanError)]
    pub fn mean_error(&self) -> f64 {
        self.0.mean_error
    }
    /// RMS per axis.
    #[wasm_bindgen(getter)]
    pub fn rms(&self) -> Vec<f64> {
        self.0.rms.to_vec()
    }
    /// Max |error| per axis.
    #[wasm_bindgen(getter, js_name = maxAbs)]
    pub fn max_abs(&self) -> Vec<f64> {
        self.0.max_abs.to_vec()
    }
    /// Max |d|.
    #[wasm_bindgen(getter, js_name = maxDistance)]
    pub fn max_distance(&self) -> f64 {
        self.0.max_distance
    }
    /// 0-based index of the point with the largest |d|, or −1.
    #[wasm_bindgen(getter, js_name = worstPoint)]
    pub fn worst_point(&self) -> i32 {
        self.0.worst_point.map_or(-1, |i| i as i32)
    }
}

/// The result of a fit, `B → A`, from [`crate::fit`] (arrays copied in) or from
/// [`crate::fit_points`] (points in wasm memory). Its per-point results stay in wasm memory:
/// the getters copy them out, the `…Ptr()` methods (in the `points` module) give views.
#[wasm_bindgen]
pub struct FitResult {
    pub(crate) summary: FitSummary,
    pub(crate) out: FitOutputs,
    /// Leave-one-out |d| when the fit ran its diagnostics (NaN where undefined).
    pub(crate) leave_one_out: Option<Vec<f64>>,
    /// The [`crate::CommonPoints`] fitted, 0 for arrays copied in.
    pub(crate) points_id: u32,
}

#[wasm_bindgen]
impl FitResult {
    /// The fitted transform.
    #[wasm_bindgen(getter)]
    pub fn transform(&self) -> Transform {
        Transform(self.summary.transform)
    }
    /// Every point of B carried into A.
    #[wasm_bindgen(getter)]
    pub fn transformed(&self) -> Vec<f64> {
        flat(&self.out.transformed)
    }
    /// Residuals `B′ − A` of every point.
    #[wasm_bindgen(getter)]
    pub fn residuals(&self) -> Vec<f64> {
        flat(&self.out.residuals)
    }
    /// |d| of every point.
    #[wasm_bindgen(getter)]
    pub fn distances(&self) -> Vec<f64> {
        self.out.distances.clone()
    }
    /// 1 where the point was in the fit.
    #[wasm_bindgen(getter, js_name = inFit)]
    pub fn in_fit(&self) -> Vec<u8> {
        self.out.in_fit.iter().map(|&b| b as u8).collect()
    }
    /// Leave-one-out |d| of every point (NaN where undefined), or undefined when skipped (then
    /// `leaveOneOutRange` computes them for points in wasm memory).
    #[wasm_bindgen(getter, js_name = leaveOneOut)]
    pub fn leave_one_out(&self) -> Option<Vec<f64>> {
        self.leave_one_out.clone()
    }
    /// Statistics over the points in the fit.
    #[wasm_bindgen(getter)]
    pub fn used(&self) -> Stats {
        Stats(self.summary.used)
    }
    /// Statistics over all points.
    #[wasm_bindgen(getter)]
    pub fn all(&self) -> Stats {
        Stats(self.summary.all)
    }
    /// Redundancy `3n − p`.
    #[wasm_bindgen(getter)]
    pub fn redundancy(&self) -> u32 {
        self.summary.redundancy as u32
    }
    /// σ0.
    #[wasm_bindgen(getter)]
    pub fn sigma0(&self) -> f64 {
        self.summary.sigma0
    }
    /// Number of parameters, 7 or 6.
    #[wasm_bindgen(getter, js_name = parameterCount)]
    pub fn parameter_count(&self) -> u32 {
        self.summary.model.parameter_count() as u32
    }
    /// σ of Tx, Ty, Tz.
    #[wasm_bindgen(getter, js_name = sigmaTranslation)]
    pub fn sigma_translation(&self) -> Vec<f64> {
        self.summary.uncertainty.translation.to_vec()
    }
    /// σ of the Cardan angles in arcseconds, NaN at gimbal lock.
    #[wasm_bindgen(getter, js_name = sigmaCardanArcsec)]
    pub fn sigma_cardan_arcsec(&self) -> Vec<f64> {
        self.summary
            .uncertainty
            .cardan_arcsec
            .unwrap_or([f64::NAN; 3])
            .to_vec()
    }
    /// σ of small rotations about A's axes, arcseconds.
    #[wasm_bindgen(getter, js_name = sigmaRotationArcsec)]
    pub fn sigma_rotation_arcsec(&self) -> Vec<f64> {
        self.summary.uncertainty.rotation_arcsec.to_vec()
    }
    /// σ of the scale in ppm, NaN when the scale is not fitted.
    #[wasm_bindgen(getter, js_name = sigmaScalePpm)]
    pub fn sigma_scale_ppm(&self) -> f64 {
        self.summary.uncertainty.scale_ppm.unwrap_or(f64::NAN)
    }
    /// σ of R's elements, row by row.
    #[wasm_bindgen(getter, js_name = sigmaRotationMatrix)]
    pub fn sigma_rotation_matrix(&self) -> Vec<f64> {
        self.summary
            .uncertainty
            .rotation_matrix
            .as_flattened()
            .to_vec()
    }
    /// σ of the quaternion's w, x, y, z.
    #[wasm_bindgen(getter, js_name = sigmaQuaternion)]
    pub fn sigma_quaternion(&self) -> Vec<f64> {
        self.summary.uncertainty.quaternion.to_vec()
    }
    /// The parameter covariance, row by row, in the order Tx, Ty, Tz, ωx, ωy, ωz[, S].
    #[wasm_bindgen(getter)]
    pub fn covariance(&self) -> Vec<f64> {
        self.summary
            .uncertainty
            .covariance
            .transpose()
            .as_slice()
            .to_vec()
    }
    /// The warnings, as a JSON array of objects with `code` and their figures.
    #[wasm_bindgen(getter, js_name = warningsJson)]
    pub fn warnings_json(&self) -> String {
        let items: Vec<String> = self.summary.warnings.iter().map(warning_json).collect();
        format!("[{}]", items.join(","))
    }
}

/// Residuals and statistics of an external result.
#[wasm_bindgen]
pub struct Score {
    residuals: Vec<[f64; 3]>,
    stats: Statistics,
}

impl From<(Vec<[f64; 3]>, Statistics)> for Score {
    fn from((residuals, stats): (Vec<[f64; 3]>, Statistics)) -> Self {
        Score { residuals, stats }
    }
}

#[wasm_bindgen]
impl Score {
    /// Residuals `B′ − A`.
    #[wasm_bindgen(getter)]
    pub fn residuals(&self) -> Vec<f64> {
        flat(&self.residuals)
    }
    /// Statistics over every point.
    #[wasm_bindgen(getter)]
    pub fn stats(&self) -> Stats {
        Stats(self.stats)
    }
}

/// The scale-bar check.
#[wasm_bindgen]
pub struct ScaleBarResult(procrustes::ScaleBarCheck);

impl From<procrustes::ScaleBarCheck> for ScaleBarResult {
    fn from(c: procrustes::ScaleBarCheck) -> Self {
        ScaleBarResult(c)
    }
}

#[wasm_bindgen]
impl ScaleBarResult {
    /// Lengths from B's raw coordinates.
    #[wasm_bindgen(getter, js_name = rawLengths)]
    pub fn raw_lengths(&self) -> Vec<f64> {
        self.0.raw.lengths.clone()
    }
    /// Lengths after the transform.
    #[wasm_bindgen(getter, js_name = lengths)]
    pub fn lengths(&self) -> Vec<f64> {
        self.0.transformed.lengths.clone()
    }
}
