//! The data of one adjustment, checked and arranged for the iterations: covariances as
//! matrices, the centres, and shift origins that keep the residuals accurate.

use nalgebra::{Matrix3, Rotation3, SMatrix, Vector3};

use super::covariance::checked;
use super::normals::RAD_PER_DEG;
use super::options::{AdjustOptions, Centre, PARAMETER_COUNT};
use super::result::Vec7;
use crate::error::check_finite;
use crate::rotation::CardanAngles;
use crate::{Error, Frame};

/// The checked input of [`adjust`](super::adjust).
pub(crate) struct Problem<'p> {
    pub a: &'p [[f64; 3]],
    pub b: &'p [[f64; 3]],
    pub cov_a: Vec<Matrix3<f64>>,
    pub cov_b: Vec<Matrix3<f64>>,
    pub in_fit: Vec<bool>,
    pub used: usize,
    pub free: [bool; PARAMETER_COUNT],
    /// All three angles free: the steps are small rotations ω about A's axes (degrees),
    /// `R ← exp([ω]×)·R`, which stay well defined at gimbal lock, and the angles follow from R.
    pub spin: bool,
    pub centre_a: Vector3<f64>,
    pub centre_b: Vector3<f64>,
    /// Centroids of the points in the fit: residuals are formed as
    /// `S·R·(b − o_B) + τ − (a − o_A)`, differences of the size of the spread, not of the
    /// coordinates.
    pub origin_a: Vector3<f64>,
    pub origin_b: Vector3<f64>,
}

/// The parameters (tx, ty, tz, εX, εY, εZ in degrees, S) and R, which is `Rx·Ry·Rz` of the
/// angles, or with [`Problem::spin`] the product of the steps' rotations (the angles then only
/// report it).
#[derive(Clone, Debug)]
pub(crate) struct State {
    pub x: Vec7,
    pub rotation: Matrix3<f64>,
}

/// The Cardan angles of a parameter vector.
pub(crate) fn cardan(x: &Vec7) -> CardanAngles {
    CardanAngles {
        x: x[3],
        y: x[4],
        z: x[5],
    }
}

/// The transform at a state.
pub(crate) struct Pose {
    pub rotation: Matrix3<f64>,
    /// `E`, with `dR = [E·dε]×·R` for dε in radians; the identity when the steps are
    /// rotations about A's axes ([`Problem::spin`]).
    pub rate: Matrix3<f64>,
    pub scale: f64,
    /// `τ = S·R·(o_B − c_B) + c_A − o_A + t`, the translation between the shifted frames.
    pub shift: Vector3<f64>,
    /// `A = ∂τ/∂(εX, εY, εZ, S)` (per degree): the parameters about the centroid are
    /// `G·(t, ε, S)` with `G = [[I, A], [0, I]]`.
    pub centre_map: SMatrix<f64, 3, 4>,
}

impl Problem<'_> {
    /// The transform of the state.
    pub fn pose(&self, state: &State) -> Pose {
        let x = &state.x;
        let rotation = state.rotation;
        let scale = x[6];
        let t = Vector3::new(x[0], x[1], x[2]);
        let arm = rotation * (self.origin_b - self.centre_b);
        let shift = arm * scale + (self.centre_a - self.origin_a) + t;
        let rate = if self.spin {
            Matrix3::identity()
        } else {
            cardan(x).rate_matrix()
        };
        let mut centre_map = SMatrix::<f64, 3, 4>::zeros();
        for k in 0..3 {
            centre_map.set_column(k, &rate.column(k).cross(&(arm * (scale * RAD_PER_DEG))));
        }
        centre_map.set_column(3, &arm);
        Pose {
            rotation,
            rate,
            scale,
            shift,
            centre_map,
        }
    }

    /// The state after the step `dx`: added, except that with [`Problem::spin`] its angle part
    /// turns R, `R ← exp([ω]×)·R`, and the angles are read from R (only for the report: near
    /// gimbal lock reading them loses digits that R keeps).
    pub fn advance(&self, state: &State, dx: &Vec7) -> State {
        let mut x = state.x + dx;
        let rotation = if self.spin {
            let omega = Vector3::new(dx[3], dx[4], dx[5]) * RAD_PER_DEG;
            let r = Rotation3::new(omega).into_inner() * state.rotation;
            let e = CardanAngles::from_matrix(&r);
            x[3] = e.x;
            x[4] = e.y;
            x[5] = e.z;
            r
        } else {
            cardan(&x).to_matrix()
        };
        State { x, rotation }
    }

    /// `eᵢ = S·R·bᵢ + T − aᵢ`.
    pub fn residual(&self, pose: &Pose, i: usize) -> Vector3<f64> {
        let db = Vector3::from(self.b[i]) - self.origin_b;
        let da = Vector3::from(self.a[i]) - self.origin_a;
        (pose.rotation * db) * pose.scale + pose.shift - da
    }

    /// `bᵢ − c_B`, the lever of point `i`.
    pub fn lever(&self, i: usize) -> Vector3<f64> {
        Vector3::from(self.b[i]) - self.centre_b
    }

    /// `bᵢ − o_B`, the lever of point `i` from the centroid, where the normal equations are
    /// formed.
    pub fn shifted_b(&self, i: usize) -> Vector3<f64> {
        Vector3::from(self.b[i]) - self.origin_b
    }

    /// `Cᵢ = C_Aᵢ + S²·R·C_Bᵢ·Rᵀ`.
    pub fn combined(&self, pose: &Pose, i: usize) -> Matrix3<f64> {
        let sr = pose.rotation * pose.scale;
        self.cov_a[i] + sr * self.cov_b[i] * sr.transpose()
    }

    /// Indices of the points in the fit.
    pub fn fitted(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.a.len()).filter(|&i| self.in_fit[i])
    }
}

/// Checks the input and arranges it.
///
/// # Errors
/// Lengths that differ, fewer than 3 points, bad coordinates, covariances or held values, a
/// centre point out of range, no point in the fit, and no redundancy.
pub(crate) fn problem<'p>(
    a: &'p [[f64; 3]],
    b: &'p [[f64; 3]],
    options: &AdjustOptions<'_>,
) -> Result<Problem<'p>, Error> {
    let n = a.len();
    if n != b.len() {
        return Err(Error::LengthMismatch { a: n, b: b.len() });
    }
    let in_fit = match options.in_fit {
        Some(f) if f.len() != n => {
            return Err(Error::InFitCountMismatch {
                flags: f.len(),
                points: n,
            })
        }
        Some(f) => f.to_vec(),
        None => vec![true; n],
    };
    check_finite(a, Frame::A)?;
    check_finite(b, Frame::B)?;
    options.locks.validate()?;
    let mut cov_a = checked(options.cov_a, Frame::A, n)?;
    let cov_b = checked(options.cov_b, Frame::B, n)?;
    if options.cov_a.is_none() && options.cov_b.is_none() {
        cov_a.fill(Matrix3::identity());
    }
    let used = in_fit.iter().filter(|&&f| f).count();
    if n == 0 {
        return Err(Error::TooFewPoints { found: 0 });
    }
    if used == 0 {
        return Err(Error::AllWeightsZero);
    }
    let free = options.locks.free();
    let free_count = free.iter().filter(|&&f| f).count();
    if 3 * used <= free_count {
        return Err(Error::NoRedundancy {
            points: used,
            free: free_count,
        });
    }
    let mean = |pts: &[[f64; 3]]| {
        let first = Vector3::from(pts[in_fit.iter().position(|&f| f).unwrap_or(0)]);
        let sum: Vector3<f64> = pts
            .iter()
            .zip(&in_fit)
            .filter(|(_, &f)| f)
            .map(|(p, _)| Vector3::from(*p) - first)
            .sum();
        first + sum / used as f64
    };
    let (origin_a, origin_b) = (mean(a), mean(b));
    let (centre_a, centre_b) = match options.centre {
        Centre::Origin => (Vector3::zeros(), Vector3::zeros()),
        Centre::Centroid => (origin_a, origin_b),
        Centre::Point(i) if i < n => (Vector3::from(a[i]), Vector3::from(b[i])),
        Centre::Point(point) => return Err(Error::CentreOutOfRange { point, points: n }),
    };
    if !(origin_a.iter().chain(&origin_b).all(|x| x.is_finite())) {
        return Err(Error::Overflow);
    }
    Ok(Problem {
        a,
        b,
        cov_a,
        cov_b,
        in_fit,
        used,
        free,
        spin: free[3..6].iter().all(|&f| f),
        centre_a,
        centre_b,
        origin_a,
        origin_b,
    })
}
