//! The starting point of the iterations.
//!
//! - εX and εY both held (a levelled tracker): A is turned back by the held `Rx·Ry` and εZ,
//!   unless it is held too, is the weighted 2-D Procrustes angle in XY; this needs only 2
//!   points (1 with every angle held).
//! - Otherwise the closed-form [`fit`](crate::fit()) (at least 3 points), with the held scale as
//!   its fixed scale and the held angles then put in place.
//!
//! A free scale is then the pooled least-squares scale for that R, and t the weighted mean
//! offset; held values replace the estimates. The weights are `3 / tr(C_Aᵢ + C_Bᵢ)`, so equal
//! isotropic covariances give the closed form exactly.

use nalgebra::{Matrix3, Vector3};

use super::options::{Locks, PARAMETER_COUNT};
use super::problem::{Problem, State};
use super::result::Vec7;
use crate::rotation::CardanAngles;
use crate::{fit, Error, FitOptions, Model};

/// The starting parameters.
///
/// # Errors
/// Whatever the closed-form fit returns when it is needed.
pub(crate) fn start(p: &Problem<'_>, locks: &Locks) -> Result<State, Error> {
    let n = p.a.len();
    let weights: Vec<f64> = (0..n)
        .map(|i| {
            let tr = (p.cov_a[i] + p.cov_b[i]).trace();
            match (p.in_fit[i], tr > 0.0 && tr.is_finite()) {
                (false, _) => 0.0,
                (true, true) if (3.0 / tr).is_finite() => 3.0 / tr,
                (true, _) => 1.0,
            }
        })
        .collect();
    let held = |k: usize| locks.0[k];
    let mut x = Vec7::zeros();
    let (angles, r) = match (held(3), held(4), held(5)) {
        (Some(ex), Some(ey), ez) => {
            let tilt = CardanAngles {
                x: ex,
                y: ey,
                z: 0.0,
            }
            .to_matrix();
            let z = ez.unwrap_or_else(|| levelled_angle(p, &weights, &tilt));
            let angles = CardanAngles { x: ex, y: ey, z };
            (angles, angles.to_matrix())
        }
        _ => {
            let model = held(6).map_or(Model::Similarity, Model::FixedScale);
            let options = FitOptions {
                model,
                weights: Some(&weights),
                diagnostics_limit: 0,
            };
            let r = fit(p.a, p.b, &options)?.transform.rotation;
            let e = CardanAngles::from_matrix(&r);
            if p.spin {
                (e, r) // R as fitted, not rebuilt from angles that lose digits near gimbal lock
            } else {
                let angles = CardanAngles {
                    x: held(3).unwrap_or(e.x),
                    y: held(4).unwrap_or(e.y),
                    z: held(5).unwrap_or(e.z),
                };
                (angles, angles.to_matrix())
            }
        }
    };
    let (wa, wb) = weighted_means(p, &weights);
    let s = held(6).unwrap_or_else(|| pooled_scale(p, &weights, &r, &wa, &wb));
    let t = wa - p.centre_a - (r * (wb - p.centre_b)) * s;
    x.fixed_rows_mut::<3>(0).copy_from(&t);
    x[3] = angles.x;
    x[4] = angles.y;
    x[5] = angles.z;
    x[6] = s;
    for k in 0..PARAMETER_COUNT {
        if let Some(v) = held(k) {
            x[k] = v;
        }
    }
    Ok(State { x, rotation: r })
}

/// Weighted centroids of the points in the fit.
fn weighted_means(p: &Problem<'_>, w: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let (mut sa, mut sb, mut sw) = (Vector3::zeros(), Vector3::zeros(), 0.0);
    for i in p.fitted() {
        sa += (Vector3::from(p.a[i]) - p.origin_a) * w[i];
        sb += (Vector3::from(p.b[i]) - p.origin_b) * w[i];
        sw += w[i];
    }
    (p.origin_a + sa / sw, p.origin_b + sb / sw)
}

/// Centred weighted sums `Σ w·(a − ā)(b − b̄)ᵀ` and `Σ w·|b − b̄|²`.
fn cross(p: &Problem<'_>, w: &[f64], wa: &Vector3<f64>, wb: &Vector3<f64>) -> (Matrix3<f64>, f64) {
    let (mut f, mut bb) = (Matrix3::zeros(), 0.0);
    for i in p.fitted() {
        let da = Vector3::from(p.a[i]) - wa;
        let db = Vector3::from(p.b[i]) - wb;
        f += da * db.transpose() * w[i];
        bb += db.norm_squared() * w[i];
    }
    (f, bb)
}

/// εZ (degrees) maximising `tr(Rzᵀ·Fʹ)` over the XY block of `Fʹ = tiltᵀ·F`: the 2-D Procrustes
/// rotation of B's horizontal coordinates onto A's, turned level.
fn levelled_angle(p: &Problem<'_>, w: &[f64], tilt: &Matrix3<f64>) -> f64 {
    let (wa, wb) = weighted_means(p, w);
    let (f, _) = cross(p, w, &wa, &wb);
    let f = tilt.transpose() * f;
    (f[(1, 0)] - f[(0, 1)])
        .atan2(f[(0, 0)] + f[(1, 1)])
        .to_degrees()
}

/// `S = Σ w·(a − ā)ᵀ·R·(b − b̄) / Σ w·|b − b̄|²`, the least-squares scale for a given R (1 when B
/// has no spread).
fn pooled_scale(
    p: &Problem<'_>,
    w: &[f64],
    r: &Matrix3<f64>,
    wa: &Vector3<f64>,
    wb: &Vector3<f64>,
) -> f64 {
    let (f, bb) = cross(p, w, wa, wb);
    let s = (r.transpose() * f).trace() / bb;
    if s.is_finite() && s > 0.0 {
        s
    } else {
        1.0
    }
}
