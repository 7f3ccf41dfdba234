//! What an adjustment is asked to do: covariances, the points in the fit, held parameters and
//! the centre of the translation.

use crate::similarity::{MAX_SCALE, MIN_SCALE};
use crate::Error;

/// A 3×3 covariance (or weight) matrix, row by row, in squared length units.
pub type Cov3 = [[f64; 3]; 3];

/// Number of parameters of the adjustment: tx, ty, tz, εX, εY, εZ, S.
pub const PARAMETER_COUNT: usize = 7;

/// Names of the parameters in order, as the messages show them.
pub const PARAMETER_NAMES: [&str; PARAMETER_COUNT] = ["tx", "ty", "tz", "εX", "εY", "εZ", "S"];

/// Where the translation parameters are taken: `a = S·R·(b − c_B) + c_A + t`, so
/// `T = c_A + t − S·R·c_B`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Centre {
    /// `c_A = c_B = 0`: `t = T`.
    #[default]
    Origin,
    /// `c_B`, `c_A` are the centroids of the points in the fit in B and in A.
    Centroid,
    /// `c_B = b_i`, `c_A = a_i` of common point `i` (0-based); holding `t = 0` makes that point
    /// map exactly onto its A coordinates.
    Point(usize),
}

/// Parameters held at a value, in the order tx, ty, tz (length), εX, εY, εZ (degrees), S
/// (factor); `None` is free.
///
/// ```
/// use procrustes::Locks;
/// let l = Locks::levelled();
/// assert_eq!(l.0[3], Some(0.0));
/// assert_eq!(Locks::default().hold(6).0[6], Some(1.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Locks(pub [Option<f64>; PARAMETER_COUNT]);

impl Locks {
    /// A levelled tracker: εX = εY = 0, the rest free.
    pub fn levelled() -> Locks {
        Locks::default().hold(3).hold(4)
    }

    /// The value a parameter is usually held at: 1 for the scale (index 6), 0 otherwise.
    pub fn default_value(parameter: usize) -> f64 {
        if parameter == 6 {
            1.0
        } else {
            0.0
        }
    }

    /// These locks with `parameter` held at its [`Locks::default_value`]. An index of 7 or more
    /// changes nothing.
    pub fn hold(self, parameter: usize) -> Locks {
        self.with(parameter, Locks::default_value(parameter))
    }

    /// These locks with `parameter` held at `value`. An index of 7 or more changes nothing.
    pub fn with(mut self, parameter: usize, value: f64) -> Locks {
        if let Some(slot) = self.0.get_mut(parameter) {
            *slot = Some(value);
        }
        self
    }

    /// Which parameters are free.
    pub fn free(&self) -> [bool; PARAMETER_COUNT] {
        self.0.map(|l| l.is_none())
    }

    /// Checks the held values.
    ///
    /// # Errors
    /// [`Error::InvalidLock`] for a non-finite value, or a scale outside
    /// [`MIN_SCALE`]`..=`[`MAX_SCALE`].
    pub fn validate(&self) -> Result<(), Error> {
        for (k, lock) in self.0.iter().enumerate() {
            let Some(value) = *lock else { continue };
            let ok = if k == 6 {
                (MIN_SCALE..=MAX_SCALE).contains(&value)
            } else {
                value.is_finite()
            };
            if !ok {
                return Err(Error::InvalidLock {
                    parameter: PARAMETER_NAMES[k],
                    value,
                });
            }
        }
        Ok(())
    }
}

/// Options of [`adjust`](crate::adjust()).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdjustOptions<'a> {
    /// Covariance of each point in A, one per common point; `None` is exact (zero) — unless
    /// `cov_b` is `None` too, when every point gets the unit covariance in A (the ordinary
    /// least-squares fit, σ0 estimated from the residuals).
    pub cov_a: Option<&'a [Cov3]>,
    /// Covariance of each point in B, one per common point; `None` is exact (zero).
    pub cov_b: Option<&'a [Cov3]>,
    /// Which points are in the fit; `None` is all. Points out of the fit are still transformed
    /// and reported, with prediction cofactors.
    pub in_fit: Option<&'a [bool]>,
    /// Parameters held at a value.
    pub locks: Locks,
    /// Where the translation parameters are taken.
    pub centre: Centre,
    /// Most Gauss–Helmert iterations before [`Error::NotConverged`].
    pub max_iterations: usize,
}

impl Default for AdjustOptions<'_> {
    fn default() -> Self {
        AdjustOptions {
            cov_a: None,
            cov_b: None,
            in_fit: None,
            locks: Locks::default(),
            centre: Centre::Origin,
            max_iterations: 50,
        }
    }
}
