//! The tests of an adjustment, data snooping and the instrument model across the boundary:
//! flat typed arrays out (3 numbers per point for per-coordinate figures, 1 per point
//! otherwise; NaN for points out of the fit), no float formatting.

use procrustes::testing::{largest, test_adjustment, GlobalTest, PointTest, TestOptions};
use procrustes::{Frame, Instrument, SnoopEnd, SnoopStep};
use wasm_bindgen::prelude::*;

use crate::adjust::{AdjustArgs, AdjustResult};
use crate::convert::{error, shape_error, triples};

/// Covariances of points measured by a laser tracker or laser radar: `points` as x, y, z
/// triples in the instrument's frame; distance σ = `distance_a + distance_b·L`, angle σ in
/// radians; `position` the instrument's x, y, z; `frame_b` true for frame B (for the messages).
/// Returns 9 numbers per point, row by row.
///
/// # Errors
/// Shapes, a bad model field, a non-finite point, a point at the instrument or straight above
/// or below it.
#[wasm_bindgen(js_name = instrumentCovariances)]
pub fn instrument_covariances(
    points: &[f64],
    distance_a: f64,
    distance_b: f64,
    angle_h: f64,
    angle_v: f64,
    position: &[f64],
    frame_b: bool,
) -> Result<Vec<f64>, JsError> {
    let frame = if frame_b { Frame::B } else { Frame::A };
    let Ok(position) = <[f64; 3]>::try_from(position) else {
        return Err(shape_error("position", 3));
    };
    let model = Instrument {
        position,
        ..Instrument::new(frame, distance_a, distance_b, angle_h, angle_v)
    };
    let points = triples(points, frame.name())?;
    let covs = procrustes::point_covariances(&model, points).map_err(|e| error(&e))?;
    Ok(covs.as_flattened().as_flattened().to_vec())
}

fn options(alpha: f64, alpha0: f64, beta: f64, sigma0_known: bool) -> TestOptions {
    TestOptions {
        alpha,
        alpha0,
        beta,
        sigma0_known,
    }
}

/// The global test and the point tests of a rigorous adjustment.
///
/// # Errors
/// Bad test options, no redundancy.
#[wasm_bindgen(js_name = testAdjustment)]
pub fn test_adjustment_js(
    result: &AdjustResult,
    alpha: f64,
    alpha0: f64,
    beta: f64,
    sigma0_known: bool,
) -> Result<Tests, JsError> {
    let o = options(alpha, alpha0, beta, sigma0_known);
    let (global, points) = test_adjustment(result.inner(), &o).map_err(|e| error(&e))?;
    Ok(Tests { global, points })
}

/// Data snooping with the inputs of [`crate::adjust()`] and the test options.
///
/// # Errors
/// As [`crate::adjust()`], and bad test options.
#[allow(clippy::too_many_arguments)] // the flat boundary of one call
#[wasm_bindgen]
pub fn snoop(
    a: &[f64],
    b: &[f64],
    cov_a: Option<Vec<f64>>,
    cov_b: Option<Vec<f64>>,
    in_fit: Option<Vec<u8>>,
    locks_given: &[f64],
    centre_kind: &str,
    centre_point: u32,
    max_iterations: u32,
    alpha: f64,
    alpha0: f64,
    beta: f64,
    sigma0_known: bool,
) -> Result<SnoopResult, JsError> {
    let args = AdjustArgs {
        cov_a,
        cov_b,
        in_fit,
        locks: locks_given,
        centre_kind,
        centre_point,
        max_iterations,
    };
    let o = options(alpha, alpha0, beta, sigma0_known);
    let s = args.with(|adjust_options| {
        procrustes::snoop(triples(a, "A")?, triples(b, "B")?, adjust_options, &o)
            .map_err(|e| error(&e))
    })?;
    Ok(SnoopResult {
        result: s.adjustment,
        tests: Tests {
            global: s.global,
            points: s.tests,
        },
        steps: s.steps,
        removed: s.removed,
        end: s.end,
    })
}

/// The tests of an adjustment.
#[wasm_bindgen]
#[derive(Clone)]
pub struct Tests {
    global: GlobalTest,
    points: Vec<Option<PointTest>>,
}

impl Tests {
    fn per_point<const N: usize>(&self, f: impl Fn(&PointTest) -> [f64; N]) -> Vec<f64> {
        self.points
            .iter()
            .flat_map(|t| t.as_ref().map_or([f64::NAN; N], &f))
            .collect()
    }
    fn flags(&self, f: impl Fn(&PointTest) -> bool) -> Vec<u8> {
        self.points
            .iter()
            .map(|t| t.as_ref().is_some_and(&f) as u8)
            .collect()
    }
}

#[wasm_bindgen]
impl Tests {
    /// Ω.
    #[wasm_bindgen(getter)]
    pub fn omega(&self) -> f64 {
        self.global.omega
    }
    /// r.
    #[wasm_bindgen(getter)]
    pub fn redundancy(&self) -> u32 {
        self.global.redundancy as u32
    }
    /// σ̂0 = √(Ω/r).
    #[wasm_bindgen(getter)]
    pub fn sigma0(&self) -> f64 {
        self.global.sigma0
    }
    /// The global test's statistic Ω (χ²(r) under H0).
    #[wasm_bindgen(getter, js_name = globalStatistic)]
    pub fn global_statistic(&self) -> f64 {
        self.global.statistic
    }
    /// `χ²_{1−α}(r)`; NaN when not tested.
    #[wasm_bindgen(getter, js_name = globalCritical)]
    pub fn global_critical(&self) -> f64 {
        self.global.critical
    }
    /// The global test's p-value; NaN when not tested.
    #[wasm_bindgen(getter, js_name = globalPValue)]
    pub fn global_p_value(&self) -> f64 {
        self.global.p_value
    }
    /// Whether the global test passed (true when not tested).
    #[wasm_bindgen(getter, js_name = globalPassed)]
    pub fn global_passed(&self) -> bool {
        self.global.passed
    }
    /// False when σ0 is estimated and there is no global test.
    #[wasm_bindgen(getter, js_name = globalTested)]
    pub fn global_tested(&self) -> bool {
        self.global.tested
    }
    /// 1 for each point with tests (in the fit).
    #[wasm_bindgen(getter)]
    pub fn tested(&self) -> Vec<u8> {
        self.flags(|_| true)
    }
    /// w per coordinate, 3 per point (studentized when σ0 is estimated).
    #[wasm_bindgen(getter)]
    pub fn w(&self) -> Vec<f64> {
        self.per_point(|t| t.w)
    }
    /// The critical |w|, the same for every point; NaN when no point is tested.
    #[wasm_bindgen(getter, js_name = wCritical)]
    pub fn w_critical(&self) -> f64 {
        self.points
            .iter()
            .flatten()
            .map(|t| t.w_critical)
            .next()
            .unwrap_or(f64::NAN)
    }
    /// Standardized residuals, 3 per point.
    #[wasm_bindgen(getter)]
    pub fn standardized(&self) -> Vec<f64> {
        self.per_point(|t| t.standardized)
    }
    /// 1 where a coordinate has a w-test (its redundancy is not ~0), 3 per point.
    #[wasm_bindgen(getter)]
    pub fn controlled(&self) -> Vec<u8> {
        self.points
            .iter()
            .flat_map(|t| t.map_or([0; 3], |t| t.controlled.map(u8::from)))
            .collect()
    }
    /// The 3-D statistic per point.
    #[wasm_bindgen(getter)]
    pub fn t3(&self) -> Vec<f64> {
        self.per_point(|t| [t.t3])
    }
    /// Its critical value per point (it depends on the point's degrees of freedom).
    #[wasm_bindgen(getter, js_name = t3Critical)]
    pub fn t3_critical(&self) -> Vec<f64> {
        self.per_point(|t| [t.t3_critical])
    }
    /// Degrees of freedom of each point's 3-D test (3, fewer where directions are not
    /// controlled, 0 out of the fit).
    #[wasm_bindgen(getter, js_name = t3Dof)]
    pub fn t3_dof(&self) -> Vec<u8> {
        self.points
            .iter()
            .map(|t| t.map_or(0, |t| t.t3_dof as u8))
            .collect()
    }
    /// p-value of each point's 3-D test.
    #[wasm_bindgen(getter, js_name = pValue)]
    pub fn p_value(&self) -> Vec<f64> {
        self.per_point(|t| [t.p_value])
    }
    /// 1 where the 3-D test rejects the point.
    #[wasm_bindgen(getter)]
    pub fn rejected(&self) -> Vec<u8> {
        self.flags(|t| t.rejected)
    }
    /// MDB per coordinate, 3 per point (infinite where not controlled).
    #[wasm_bindgen(getter)]
    pub fn mdb(&self) -> Vec<f64> {
        self.per_point(|t| t.mdb)
    }
    /// 3-D MDB per point, along its weakest direction.
    #[wasm_bindgen(getter)]
    pub fn mdb3(&self) -> Vec<f64> {
        self.per_point(|t| [t.mdb3])
    }
    /// Redundancy numbers, 3 per point.
    #[wasm_bindgen(getter, js_name = redundancyNumbers)]
    pub fn redundancy_numbers(&self) -> Vec<f64> {
        self.per_point(|t| t.redundancy)
    }
    /// The point with the largest test relative to its critical value, or −1.
    #[wasm_bindgen(getter)]
    pub fn largest(&self) -> i32 {
        largest(&self.points).map_or(-1, |i| i as i32)
    }
}

/// The result of data snooping.
#[wasm_bindgen]
pub struct SnoopResult {
    result: procrustes::Adjustment,
    tests: Tests,
    steps: Vec<SnoopStep>,
    removed: Vec<usize>,
    end: SnoopEnd,
}

impl SnoopResult {
    fn step<T>(&self, f: impl Fn(&SnoopStep) -> T) -> Vec<T> {
        self.steps.iter().map(f).collect()
    }
}

#[wasm_bindgen]
impl SnoopResult {
    /// The final adjustment.
    #[wasm_bindgen(getter)]
    pub fn result(&self) -> AdjustResult {
        AdjustResult(self.result.clone())
    }
    /// Its tests.
    #[wasm_bindgen(getter)]
    pub fn tests(&self) -> Tests {
        self.tests.clone()
    }
    /// The points taken out, in order (0-based).
    #[wasm_bindgen(getter)]
    pub fn removed(&self) -> Vec<u32> {
        self.removed.iter().map(|&i| i as u32).collect()
    }
    /// `"clean"`, `"redundancy_exhausted"` or `"refit_failed"`.
    #[wasm_bindgen(getter)]
    pub fn end(&self) -> String {
        match self.end {
            SnoopEnd::Clean => "clean",
            SnoopEnd::RedundancyExhausted => "redundancy_exhausted",
            SnoopEnd::RefitFailed(_) => "refit_failed",
        }
        .to_string()
    }
    /// The refit's error as `code<TAB>details-json` (as a thrown error carries it), or undefined.
    #[wasm_bindgen(getter, js_name = endError)]
    pub fn end_error(&self) -> Option<String> {
        match &self.end {
            SnoopEnd::RefitFailed(e) => Some(crate::convert::error_text(e)),
            _ => None,
        }
    }
    /// Per round: the point with the largest test, or −1.
    #[wasm_bindgen(getter, js_name = stepPoint)]
    pub fn step_point(&self) -> Vec<i32> {
        self.step(|s| s.point.map_or(-1, |i| i as i32))
    }
    /// Per round: its 3-D statistic.
    #[wasm_bindgen(getter, js_name = stepStatistic)]
    pub fn step_statistic(&self) -> Vec<f64> {
        self.step(|s| s.statistic)
    }
    /// Per round: its critical value.
    #[wasm_bindgen(getter, js_name = stepCritical)]
    pub fn step_critical(&self) -> Vec<f64> {
        self.step(|s| s.critical)
    }
    /// Per round: its largest |w|.
    #[wasm_bindgen(getter, js_name = stepWMax)]
    pub fn step_w_max(&self) -> Vec<f64> {
        self.step(|s| s.w_max)
    }
    /// Per round: Ω.
    #[wasm_bindgen(getter, js_name = stepOmega)]
    pub fn step_omega(&self) -> Vec<f64> {
        self.step(|s| s.omega)
    }
    /// Per round: σ̂0.
    #[wasm_bindgen(getter, js_name = stepSigma0)]
    pub fn step_sigma0(&self) -> Vec<f64> {
        self.step(|s| s.sigma0)
    }
    /// Per round: the redundancy.
    #[wasm_bindgen(getter, js_name = stepRedundancy)]
    pub fn step_redundancy(&self) -> Vec<u32> {
        self.step(|s| s.redundancy as u32)
    }
    /// Per round: 1 where the point was taken out after it.
    #[wasm_bindgen(getter, js_name = stepRemoved)]
    pub fn step_removed(&self) -> Vec<u8> {
        self.step(|s| s.removed as u8)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_arrays_have_nan_out_of_the_fit() {
        let t = PointTest {
            w: [1.0, 2.0, 3.0],
            w_critical: 3.29,
            standardized: [1.0, 2.0, 3.0],
            t3: 4.0,
            t3_critical: 16.27,
            t3_dof: 3,
            p_value: 0.3,
            rejected: false,
            mdb: [0.1, 0.2, 0.3],
            mdb3: 0.5,
            redundancy: [0.5, 0.6, 0.7],
            controlled: [true, true, false],
        };
        let g = procrustes::global_test(3.0, 5, &TestOptions::default()).unwrap();
        let tests = Tests {
            global: g,
            points: vec![None, Some(t)],
        };
        let w = tests.w();
        assert!(w[..3].iter().all(|x| x.is_nan()) && w[3..] == [1.0, 2.0, 3.0]);
        assert_eq!(tests.tested(), vec![0, 1]);
        assert_eq!(tests.controlled(), vec![0, 0, 0, 1, 1, 0]);
        assert_eq!(tests.t3_dof(), vec![0, 3]);
        assert_eq!(tests.largest(), 1);
        assert_eq!(tests.w_critical(), 3.29);
    }

    #[test]
    fn instrument_covariances_are_nine_per_point() {
        let c = instrument_covariances(
            &[1000.0, 0.0, 0.0, 0.0, 2000.0, 0.0],
            0.01,
            1e-6,
            1e-5,
            2e-5,
            &[0.0; 3],
            true,
        )
        .unwrap();
        assert_eq!(c.len(), 18);
        assert!((c[0] - 0.011f64.powi(2)).abs() < 1e-15);
        assert!((c[4] - 0.01f64.powi(2)).abs() < 1e-15);
    }
}
