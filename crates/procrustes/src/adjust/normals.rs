//! The linearised model of one point and the normal equations of a Gauss–Helmert step.

use nalgebra::{Matrix3, Vector3};

use super::covariance::inverse;
use super::options::PARAMETER_COUNT;
use super::problem::{Pose, Problem, State};
use super::result::{Adjustment, Jac, Mat7, Vec7};
use crate::rotation::CardanAngles;
use crate::Error;

/// Radians per degree: the angle columns of the Jacobians are per degree, the API's unit.
pub(crate) const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;

/// Smallest pivot², on the unit diagonal of the equilibrated normal matrix, of a determined
/// parameter set: below it (a condition number over 10¹⁴) the free parameters are not fixed by
/// the points.
const SINGULAR_NORMALS: f64 = 1e-14;

/// `∂e/∂x` for a point with lever `d = b − c_B` from the centre: columns `I`,
/// `E_k × (S·R·d)·π/180` (per degree) and `R·d`.
pub(crate) fn point_jacobian(
    r: &Matrix3<f64>,
    rate: &Matrix3<f64>,
    s: f64,
    d: &Vector3<f64>,
) -> Jac {
    let rd = r * d;
    let q = rd * (s * RAD_PER_DEG);
    let mut j = Jac::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    for k in 0..3 {
        j.set_column(3 + k, &rate.column(k).cross(&q));
    }
    j.set_column(6, &rd);
    j
}

/// `∂(S·R·(b − o_B) + o_A + z_t)/∂z` of a point `b` for the parameters about the centroid,
/// whose cofactor is [`Adjustment::centroid_cofactor`].
pub(crate) fn jacobian(adj: &Adjustment, b: &Vector3<f64>) -> Jac {
    let p = &adj.parameters;
    let angles = CardanAngles {
        x: p[3],
        y: p[4],
        z: p[5],
    };
    let d = b - Vector3::from(adj.centroid_b);
    point_jacobian(&adj.transform.rotation, &angles.rate_matrix(), p[6], &d)
}

/// The adjusted lever from the centroid, `b̂ − o_B` with `b̂ = b − S·C_B·Rᵀ·λ`,
/// `λ = Cᵢ⁻¹·eᵢ`: where the Gauss–Helmert model linearises, so that the step solves `∇Ω = 0`
/// for the `Ω` that includes the dependence of the weights on S and R.
pub(crate) fn adjusted_lever(
    p: &Problem<'_>,
    pose: &Pose,
    i: usize,
    lambda: &Vector3<f64>,
) -> Vector3<f64> {
    p.shifted_b(i) - p.cov_b[i] * (pose.rotation.transpose() * lambda) * pose.scale
}

/// The normal equations `N·dz = −g` at `x` for the parameters `z = (τ, ε, S)` about the
/// centroid (see [`Pose::centre_map`]), with `g = ½∇Ω`.
pub(crate) struct Normals {
    pub n: Mat7,
    pub g: Vec7,
    pub pose: Pose,
}

/// Accumulates the normal equations over the points in the fit, one fixed-size 7×7 update per
/// point. They are formed about the centroid, where they are well conditioned whatever the
/// centre and the coordinates' offset.
///
/// # Errors
/// [`Error::SingularCovariance`] for a point in the fit whose `Cᵢ` is singular.
pub(crate) fn accumulate(p: &Problem<'_>, state: &State) -> Result<Normals, Error> {
    let pose = p.pose(state);
    let mut n = Mat7::zeros();
    let mut g = Vec7::zeros();
    for i in p.fitted() {
        let m = inverse(&p.combined(&pose, i)).ok_or(Error::SingularCovariance { point: i })?;
        let e = p.residual(&pose, i);
        let lambda = m * e;
        let d = adjusted_lever(p, &pose, i, &lambda);
        let j = point_jacobian(&pose.rotation, &pose.rate, pose.scale, &d);
        let jt = j.transpose();
        n += jt * (m * j);
        g += jt * lambda;
    }
    Ok(Normals { n, g, pose })
}

/// A solved step: `dx` of the API's parameters, their cofactor `Q_xx`, and the cofactor
/// `Q_zz` of the parameters about the centroid, `Q_xx = H·Q_zz·Hᵀ`, `H = G⁻¹`.
pub(crate) struct Step {
    pub dx: Vec7,
    pub q: Mat7,
    pub q_centred: Mat7,
}

/// `G = [[I, A], [0, I]]`, `z = G·x` to first order, and its inverse `[[I, −A], [0, I]]`.
fn maps(pose: &Pose) -> (Mat7, Mat7) {
    let mut g = Mat7::identity();
    g.fixed_view_mut::<3, 4>(0, 3).copy_from(&pose.centre_map);
    let mut h = Mat7::identity();
    h.fixed_view_mut::<3, 4>(0, 3)
        .copy_from(&(-pose.centre_map));
    (g, h)
}

/// Solves the normal equations with the held parameters removed.
///
/// With tx, ty, tz all free, holding (ε, S) in x is holding them in z, so the step is solved
/// about the centroid and mapped, `dx = H·dz`, `Q_xx = H·Q_zz·Hᵀ`: accurate however far the
/// centre is from the points. A held translation constrains z along `t = τ − A·(ε, S) + …`,
/// so the normal equations are then mapped first, `Gᵀ·N·G`.
///
/// # Errors
/// [`Error::Numerical`] when the free parameters are not determined (a singular normal matrix).
pub(crate) fn solve(normals: &Normals, free: &[bool; PARAMETER_COUNT]) -> Result<Step, Error> {
    let (g, h) = maps(&normals.pose);
    if free[..3].iter().all(|&f| f) {
        let (dz, q_centred) = solve_held(&normals.n, &normals.g, free)?;
        let q = h * q_centred * h.transpose();
        Ok(Step {
            dx: h * dz,
            q: (q + q.transpose()) * 0.5,
            q_centred,
        })
    } else {
        let gt = g.transpose();
        let (dx, q) = solve_held(&(gt * normals.n * g), &(gt * normals.g), free)?;
        let q_centred = g * q * gt;
        Ok(Step {
            dx,
            q,
            q_centred: (q_centred + q_centred.transpose()) * 0.5,
        })
    }
}

/// `N·dx = −g` with the rows and columns of held parameters replaced by the identity, so their
/// step is 0 exactly; returns the step and `N_ff⁻¹` (0 in held rows and columns). The matrix is
/// equilibrated to a unit diagonal before its Cholesky factorisation.
fn solve_held(n: &Mat7, g: &Vec7, free: &[bool; PARAMETER_COUNT]) -> Result<(Vec7, Mat7), Error> {
    let singular = Error::Numerical {
        what: "the normal matrix of the adjustment is singular: the points do not fix the free parameters",
    };
    let mut n = *n;
    let mut g = *g;
    for k in (0..PARAMETER_COUNT).filter(|&k| !free[k]) {
        n.row_mut(k).fill(0.0);
        n.column_mut(k).fill(0.0);
        n[(k, k)] = 1.0;
        g[k] = 0.0;
    }
    let mut d = Vec7::zeros();
    for k in 0..PARAMETER_COUNT {
        let v = n[(k, k)];
        if !(v.is_finite() && v > 0.0) {
            return Err(singular);
        }
        d[k] = 1.0 / v.sqrt();
    }
    let scaled = Mat7::from_fn(|i, j| n[(i, j)] * d[i] * d[j]);
    let Some(chol) = scaled.cholesky() else {
        return Err(singular);
    };
    let least = chol.l_dirty().diagonal().min();
    if least * least < SINGULAR_NORMALS {
        return Err(singular);
    }
    let inv = chol.inverse();
    let mut q = Mat7::from_fn(|i, j| inv[(i, j)] * d[i] * d[j]);
    for k in (0..PARAMETER_COUNT).filter(|&k| !free[k]) {
        q.row_mut(k).fill(0.0);
        q.column_mut(k).fill(0.0);
    }
    let step = -(q * g);
    if !(step.iter().chain(q.iter()).all(|v| v.is_finite())) {
        return Err(Error::Numerical {
            what: "the adjustment step is not finite",
        });
    }
    Ok((step, q))
}
