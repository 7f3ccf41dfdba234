//! Standard deviations of the fitted parameters, from the linearised least-squares covariance at
//! the solution.
//!
//! With weights `w_i`, residuals `e_i` over the `n` used points and `p` parameters (7, or 6 when
//! the scale is not fitted), the a-posteriori standard deviation of unit weight is
//!
//! ```text
//! σ0 = √(Σ w_i·|e_i|² / r),   r = 3n − p   (the redundancy)
//! ```
//!
//! and the parameter covariance is `σ0²·(Jᵀ W J)⁻¹`, `J` the Jacobian of the residuals. Written
//! about the weighted centroid, `a_i = S·exp([ω]×)·R̂·(b_i − b̄) + t_c`, the normal matrix is
//! block-diagonal in closed form, with `C = R̂·Σ w_i (b_i − b̄)(b_i − b̄)ᵀ·R̂ᵀ`:
//!
//! ```text
//! N_tt = Σw·I,    N_ωω = S²·(tr C·I − C),    N_SS = tr C,    all cross blocks 0.
//! ```
//!
//! `T = t_c − S·R·b̄` then propagates to `Cov(T) = σ0²·(I/Σw + S²·[c]×·N_ωω⁻¹·[c]×ᵀ + c·cᵀ/N_SS)`
//! with `c = R̂·b̄`: the lever arm from B's origin to the centroid. `ω` are small rotations about
//! A's axes; the Cardan angles follow with `ε̇ = E⁻¹·ω`, where the columns of `E` are `x`,
//! `Rx(εX)·y` and `Rx(εX)·Ry(εY)·z` (det E = cos εY, so they are undefined at gimbal lock).

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::moments::Moments;
use crate::{Error, Model, Similarity};

/// Arcseconds per radian.
pub const ARCSEC_PER_RAD: f64 = 180.0 * 3600.0 / core::f64::consts::PI;

/// Standard deviations (1σ) of the fitted parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// σ of Tx, Ty, Tz, in the length unit of the input.
    pub translation: [f64; 3],
    /// σ of the Cardan angles εX, εY, εZ, arcseconds; `None` at gimbal lock.
    pub cardan_arcsec: Option<[f64; 3]>,
    /// σ of small rotations about A's x, y and z axes, arcseconds; always defined.
    pub rotation_arcsec: [f64; 3],
    /// σ of the scale in ppm; `None` when the scale is not fitted.
    pub scale_ppm: Option<f64>,
    /// σ of each element of R, row by row, from `dR = [dω]×·R`.
    pub rotation_matrix: [[f64; 3]; 3],
    /// σ of the quaternion's w, x, y, z, from `dq = ½·(0, dω) ⊗ q`.
    pub quaternion: [f64; 4],
    /// Full covariance in the order Tx, Ty, Tz, ωx, ωy, ωz (radians) and, for the 7-parameter
    /// model, S.
    pub covariance: DMatrix<f64>,
}

/// The covariance of the parameters of `t`, fitted to the moments `m` under `model`.
///
/// # Errors
/// [`Error::Numerical`] when the rotation block of the normal matrix cannot be inverted, which
/// the geometry checks should have prevented.
pub(crate) fn uncertainty(
    m: &Moments,
    t: &Similarity,
    model: Model,
    sigma0: f64,
) -> Result<Uncertainty, Error> {
    let (r, s) = (t.rotation, t.scale);
    let c_mat = r * m.cov_b * r.transpose();
    let tr = c_mat.trace();
    let n_rot = (Matrix3::identity() * tr - c_mat) * (s * s);
    let var = sigma0 * sigma0;
    let cov_rot = n_rot.try_inverse().ok_or(Error::Numerical {
        what: "the rotation normal matrix is singular",
    })? * var;
    let cov_tc = Matrix3::identity() * (var / m.weight);
    let var_s = var / tr;
    let c = r * m.centroid_b();
    let cx = c.cross_matrix() * s;
    let fits_scale = model.fits_scale();
    let p = if fits_scale { 7 } else { 6 };
    let mut cov = DMatrix::zeros(p, p);
    let mut cov_t = cov_tc + cx * cov_rot * cx.transpose();
    if fits_scale {
        cov_t += c * c.transpose() * var_s;
        let ts = -c * var_s;
        cov.fixed_view_mut::<3, 1>(0, 6).copy_from(&ts);
        cov.fixed_view_mut::<1, 3>(6, 0).copy_from(&ts.transpose());
        cov[(6, 6)] = var_s;
    }
    let t_rot = cx * cov_rot;
    cov.fixed_view_mut::<3, 3>(0, 0).copy_from(&cov_t);
    cov.fixed_view_mut::<3, 3>(0, 3).copy_from(&t_rot);
    cov.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&t_rot.transpose());
    cov.fixed_view_mut::<3, 3>(3, 3).copy_from(&cov_rot);

    let sd = |v: f64| v.max(0.0).sqrt();
    let angles = t.cardan_angles();
    let cardan_arcsec = if angles.is_gimbal_locked() {
        None
    } else {
        angles.rate_matrix().try_inverse().map(|e_inv| {
            let ce = e_inv * cov_rot * e_inv.transpose();
            [0, 1, 2].map(|k| sd(ce[(k, k)]) * ARCSEC_PER_RAD)
        })
    };
    // Gradients of R's elements and of q's components with respect to ω, each as a row vector.
    let var_of = |g: &Vector3<f64>| sd((g.transpose() * cov_rot * g)[(0, 0)]);
    let axes: [Vector3<f64>; 3] = [Vector3::x(), Vector3::y(), Vector3::z()];
    let d_r: Vec<Matrix3<f64>> = axes.iter().map(|e| e.cross_matrix() * r).collect();
    let rotation_matrix =
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| var_of(&Vector3::from_fn(|k, _| d_r[k][(i, j)]))));
    let q = t.quaternion();
    let v = Vector3::new(q.x, q.y, q.z);
    let d_v = (Matrix3::identity() * q.w - v.cross_matrix()) * 0.5;
    let quaternion = [
        var_of(&(-v * 0.5)),
        var_of(&d_v.row(0).transpose()),
        var_of(&d_v.row(1).transpose()),
        var_of(&d_v.row(2).transpose()),
    ];
    Ok(Uncertainty {
        rotation_matrix,
        quaternion,
        translation: [0, 1, 2].map(|k| sd(cov_t[(k, k)])),
        cardan_arcsec,
        rotation_arcsec: [0, 1, 2].map(|k| sd(cov_rot[(k, k)]) * ARCSEC_PER_RAD),
        scale_ppm: fits_scale.then(|| sd(var_s) * 1e6),
        covariance: cov,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moments::accumulate;

    #[test]
    fn translation_sigma_at_the_centroid_is_sigma0_over_root_n() {
        // Points centred on B's origin: no lever arm, so σ(T) = σ0/√n exactly.
        let b = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, -2.0, 0.0],
            [0.0, 0.0, 3.0],
            [0.0, 0.0, -3.0],
        ];
        let m = accumulate(&b, &b, None).unwrap();
        let u = uncertainty(&m, &Similarity::identity(), Model::Similarity, 0.01).unwrap();
        for k in 0..3 {
            assert!((u.translation[k] - 0.01 / 6f64.sqrt()).abs() < 1e-15);
        }
        // About x the points at y = ±2 and z = ±3 resist: N = Σ(y² + z²) = 26.
        assert!((u.rotation_arcsec[0] - 0.01 / 26f64.sqrt() * ARCSEC_PER_RAD).abs() < 1e-9);
        // Scale: N = Σ|b|² = 28.
        assert!((u.scale_ppm.unwrap() - 0.01 / 28f64.sqrt() * 1e6).abs() < 1e-6);
        let rigid = uncertainty(&m, &Similarity::identity(), Model::Rigid, 0.01).unwrap();
        assert_eq!(rigid.scale_ppm, None);
        assert_eq!(rigid.covariance.nrows(), 6);
    }

    #[test]
    fn gimbal_lock_withholds_cardan_sigma() {
        let b = [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
        ];
        let r = crate::rotation::CardanAngles {
            x: 0.0,
            y: 90.0,
            z: 10.0,
        }
        .to_matrix();
        let t = Similarity::new(1.0, r, [0.0; 3]);
        let m = accumulate(&b, &b, None).unwrap();
        let u = uncertainty(&m, &t, Model::Rigid, 1.0).unwrap();
        assert!(u.cardan_arcsec.is_none());
        assert!(u.rotation_arcsec.iter().all(|s| s.is_finite() && *s > 0.0));
    }
}
