//! The result of an adjustment and the propagation of its uncertainty to new points.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::covariance::{checked, inverse};
use super::normals::{adjusted_lever, jacobian, point_jacobian, Step};
use super::options::{Cov3, PARAMETER_COUNT};
use super::problem::{cardan, Problem, State};
use crate::error::check_finite;
use crate::{Error, Frame, Similarity};

/// The rigorous adjustment `B → A`, `a = S·R·(b − c_B) + c_A + t`.
#[derive(Clone, Debug, PartialEq)]
pub struct Adjustment {
    /// The transform `a = S·R·b + T`.
    pub transform: Similarity,
    /// tx, ty, tz (length), εX, εY, εZ (degrees), S (factor); held ones at their value.
    pub parameters: [f64; PARAMETER_COUNT],
    /// Which parameters were estimated.
    pub free: [bool; PARAMETER_COUNT],
    /// The cofactor matrix `Q_xx` of the parameters for an a-priori σ0 = 1, in the units of
    /// `parameters` (length², degree², …); rows and columns of held parameters are 0.
    pub cofactor: [[f64; PARAMETER_COUNT]; PARAMETER_COUNT],
    /// The centre `c_A` of the translation parameters.
    pub centre_a: [f64; 3],
    /// The centre `c_B` of the translation parameters.
    pub centre_b: [f64; 3],
    /// The centroid `o_B` of the points in the fit in B.
    pub centroid_b: [f64; 3],
    /// `Q_zz`, the cofactor of the parameters taken about the centroids of the points in the
    /// fit (`c_B = o_B`, `c_A = o_A`); the same as `cofactor` with [`Centre::Centroid`]. The
    /// propagation to points uses it: it keeps its digits however far the centre is from the
    /// points.
    ///
    /// [`Centre::Centroid`]: super::Centre::Centroid
    pub centroid_cofactor: [[f64; PARAMETER_COUNT]; PARAMETER_COUNT],
    /// Gauss–Helmert steps taken.
    pub iterations: usize,
    /// `r = 3·n_fit − free`.
    pub redundancy: usize,
    /// `Ω = Σ eᵢᵀ·Cᵢ⁻¹·eᵢ` over the points in the fit.
    pub omega: f64,
    /// `eᵢ = S·R·bᵢ + T − aᵢ` of every point.
    pub residuals: Vec<[f64; 3]>,
    /// `Pᵢ = Cᵢ⁻¹`, `Cᵢ = C_Aᵢ + S²·R·C_Bᵢ·Rᵀ` at the final S, R, of every point (zero for a point
    /// out of the fit whose `Cᵢ` is singular).
    pub weights: Vec<Cov3>,
    /// In the fit `Q_êᵢ = Cᵢ − Jᵢ·Q_xx·Jᵢᵀ`; out of the fit `Cᵢ + Jᵢ·Q_xx·Jᵢᵀ` (prediction).
    pub residual_cofactors: Vec<Cov3>,
    /// `diag(Q_êᵢ·Pᵢ)` per coordinate of the points in the fit (they sum to r); 0 out of it.
    pub redundancy_numbers: Vec<[f64; 3]>,
    /// Whether each point was in the fit.
    pub in_fit: Vec<bool>,
}

impl Adjustment {
    /// The correlation matrix of the parameters; 0 in the rows and columns of held parameters,
    /// 1 on the diagonal of free ones.
    pub fn correlation(&self) -> [[f64; PARAMETER_COUNT]; PARAMETER_COUNT] {
        let q = &self.cofactor;
        let sd: [f64; PARAMETER_COUNT] = core::array::from_fn(|k| q[k][k].max(0.0).sqrt());
        core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                let d = sd[i] * sd[j];
                if i == j && d > 0.0 {
                    1.0
                } else if d > 0.0 {
                    (q[i][j] / d).clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            })
        })
    }

    /// The a-posteriori standard deviation of unit weight, `σ̂0 = √(Ω/r)`.
    pub fn sigma0(&self) -> f64 {
        (self.omega / self.redundancy as f64).sqrt()
    }
}

pub(crate) type Mat7 = SMatrix<f64, PARAMETER_COUNT, PARAMETER_COUNT>;
pub(crate) type Vec7 = SVector<f64, PARAMETER_COUNT>;
pub(crate) type Jac = SMatrix<f64, 3, PARAMETER_COUNT>;

pub(crate) fn to_cov(m: &Matrix3<f64>) -> Cov3 {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

pub(crate) fn from_cov(c: &Cov3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| c[i][j])
}

/// [`transform_point`] for many points, after checking the input.
///
/// `cov_b` holds one covariance per point, `None` for exact points.
///
/// # Errors
/// [`Error::InvalidVarianceFactor`] unless the factor is finite and ≥ 0, and naming the point
/// in frame B: [`Error::NonFinite`], [`Error::CovarianceCountMismatch`],
/// [`Error::NonFiniteCovariance`], [`Error::AsymmetricCovariance`],
/// [`Error::NegativeCovariance`].
pub fn transform_points(
    adj: &Adjustment,
    points: &[[f64; 3]],
    cov_b: Option<&[Cov3]>,
    variance_factor: f64,
) -> Result<Vec<([f64; 3], Cov3)>, Error> {
    if !(variance_factor.is_finite() && variance_factor >= 0.0) {
        return Err(Error::InvalidVarianceFactor {
            factor: variance_factor,
        });
    }
    check_finite(points, Frame::B)?;
    let covs = checked(cov_b, Frame::B, points.len())?;
    Ok(points
        .iter()
        .zip(&covs)
        .map(|(p, c)| transform_point(adj, *p, &to_cov(c), variance_factor))
        .collect())
}

/// Carries a point measured in B into A with its covariance
/// `Jx·(s0²·Q_xx)·Jxᵀ + S²·R·C_b·Rᵀ`; pass `variance_factor` = s0² (1 when the σ are known a
/// priori, σ̂0² when estimated).
///
/// `Jx·Q_xx·Jxᵀ` does not depend on the centre; it is formed about the centroid
/// ([`Adjustment::centroid_cofactor`]), where it keeps its digits.
pub fn transform_point(
    adj: &Adjustment,
    b: [f64; 3],
    cov_b: &Cov3,
    variance_factor: f64,
) -> ([f64; 3], Cov3) {
    let t = &adj.transform;
    let p = t.apply(b);
    let sr = t.rotation * t.scale;
    let cb = sr * from_cov(cov_b) * sr.transpose();
    let j = jacobian(adj, &Vector3::from(b));
    let q = Mat7::from_fn(|i, k| adj.centroid_cofactor[i][k]);
    let c = j * q * j.transpose() * variance_factor + cb;
    (p, to_cov(&c))
}

/// The result at the converged parameters `x` with their cofactors: one pass over every point
/// for its residual, weight, residual cofactor and redundancy numbers (`Jᵢ·Q_xx·Jᵢᵀ` formed
/// about the centroid, as `Jᵢ·G·Q_zz·Gᵀ·Jᵢᵀ`, free of the centre's lever).
///
/// # Errors
/// [`Error::Numerical`] at gimbal lock (εY = ±90°) when the angles were free: their cofactor
/// is undefined there.
pub(crate) fn finish(
    p: &Problem<'_>,
    state: &State,
    step: &Step,
    iterations: usize,
) -> Result<Adjustment, Error> {
    let x = &state.x;
    let qc = &step.q_centred;
    let (q_out, qc_out) = if p.spin {
        cardan_cofactors(x, &step.q, qc)?
    } else {
        (step.q, *qc)
    };
    let pose = p.pose(state);
    let (r, s) = (pose.rotation, pose.scale);
    let t = Vector3::new(x[0], x[1], x[2]);
    let translation = p.centre_a + t - (r * p.centre_b) * s;
    let n = p.a.len();
    let mut residuals = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    let mut residual_cofactors = Vec::with_capacity(n);
    let mut redundancy_numbers = Vec::with_capacity(n);
    let mut omega = 0.0;
    for i in 0..n {
        let c = p.combined(&pose, i);
        let m = inverse(&c);
        let e = p.residual(&pose, i);
        let w = m.unwrap_or_else(Matrix3::zeros);
        let (cofactor, numbers) = match (p.in_fit[i], m) {
            (true, Some(m)) => {
                let lambda = m * e;
                omega += e.dot(&lambda);
                let d = adjusted_lever(p, &pose, i, &lambda);
                let j = point_jacobian(&r, &pose.rate, s, &d);
                let qe = c - j * qc * j.transpose();
                let qp = qe * m;
                (qe, [qp[(0, 0)], qp[(1, 1)], qp[(2, 2)]])
            }
            _ => {
                let j = point_jacobian(&r, &pose.rate, s, &p.shifted_b(i));
                (c + j * qc * j.transpose(), [0.0; 3])
            }
        };
        residuals.push(e.into());
        weights.push(to_cov(&w));
        residual_cofactors.push(to_cov(&cofactor));
        redundancy_numbers.push(numbers);
    }
    let free = p.free;
    let free_count = free.iter().filter(|&&f| f).count();
    Ok(Adjustment {
        transform: Similarity::new(s, r, translation.into()),
        parameters: core::array::from_fn(|k| x[k]),
        free,
        cofactor: core::array::from_fn(|i| core::array::from_fn(|j| q_out[(i, j)])),
        centre_a: p.centre_a.into(),
        centre_b: p.centre_b.into(),
        centroid_b: p.origin_b.into(),
        centroid_cofactor: core::array::from_fn(|i| core::array::from_fn(|j| qc_out[(i, j)])),
        iterations,
        redundancy: 3 * p.used - free_count,
        omega,
        residuals,
        weights,
        residual_cofactors,
        redundancy_numbers,
        in_fit: p.in_fit.clone(),
    })
}

/// Cofactors of small rotations ω about A's axes turned into the Cardan angles',
/// `dε = E⁻¹·dω`.
fn cardan_cofactors(x: &Vec7, q: &Mat7, qc: &Mat7) -> Result<(Mat7, Mat7), Error> {
    let angles = cardan(x);
    let inverse = (!angles.is_gimbal_locked())
        .then(|| angles.rate_matrix().try_inverse())
        .flatten()
        .ok_or(Error::Numerical {
            what:
                "the Cardan angles are at gimbal lock (εY = ±90°), so their cofactor is undefined",
        })?;
    let mut k = Mat7::identity();
    k.fixed_view_mut::<3, 3>(3, 3).copy_from(&inverse);
    let turn = |m: &Mat7| {
        let t = k * m * k.transpose();
        (t + t.transpose()) * 0.5
    };
    Ok((turn(q), turn(qc)))
}
