//! An instrument model for laser trackers and laser radars: the covariance of each measured
//! point, propagated from the uncertainty of the spherical observations.
//!
//! A tracker measures a distance `d`, a horizontal angle `h` and a vertical angle, each with its
//! own standard deviation and no correlation between them:
//!
//! * `σ_d = a + b·d`, with `a` in length units and `b` dimensionless (1 µm/m is `1e-6`);
//! * `σ_h` and `σ_v` in radians.
//!
//! The frame's z axis is the instrument's standing axis (trackers report their own frame that
//! way). From the instrument's position `o`, with `(x, y, z) = p − o`:
//!
//! ```text
//! d = |p − o|,   h = atan2(y, x)  (from +x towards +y),   v = asin(z/d)  (elevation)
//! x = d·cos v·cos h,   y = d·cos v·sin h,   z = d·sin v
//! ```
//!
//! A zenith angle `ζ = 90° − v` has the same σ, so the model holds for either convention. The
//! Jacobian's columns are orthogonal, so
//!
//! ```text
//! C = σ_d²·u·uᵀ + (ρ·σ_h)²·e_h·e_hᵀ + (d·σ_v)²·e_v·e_vᵀ,    ρ = d·cos v = √(x² + y²),
//! ```
//!
//! with `u` the unit line of sight, `e_h` horizontal and across it, `e_v = u × e_h` upwards
//! across it. Its eigenvalues are `σ_d²`, `(ρσ_h)²` and `(dσ_v)²`: positive definite except at
//! the instrument itself or straight above or below it, which are refused.
//!
//! ```
//! use procrustes::{instrument::{point_covariance, Instrument}, Frame};
//! // 15 µm + 6 µm/m, 1 arcsecond in both angles; a point 5 m along x (mm).
//! let t = Instrument::new(Frame::B, 0.015, 6e-6, 4.848e-6, 4.848e-6);
//! let c = point_covariance(&t, [5000.0, 0.0, 0.0])?;
//! assert!((c[0][0].sqrt() - (0.015 + 6e-6 * 5000.0)).abs() < 1e-12);
//! assert!((c[1][1].sqrt() - 5000.0 * 4.848e-6).abs() < 1e-12);
//! # Ok::<(), procrustes::Error>(())
//! ```

use crate::error::check_finite;
use crate::{Error, Frame};

type Cov3 = [[f64; 3]; 3];

/// Below this `cos v`, a point counts as straight above or below the instrument.
pub const ZENITH_LIMIT: f64 = 1e-6;

/// The uncertainty of one instrument's observations, in the frame it measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instrument {
    /// The frame the instrument measures in, for the messages.
    pub frame: Frame,
    /// Constant part `a` of the distance σ, in length units.
    pub distance_a: f64,
    /// Proportional part `b` of the distance σ, dimensionless.
    pub distance_b: f64,
    /// σ of the horizontal angle, radians.
    pub angle_h: f64,
    /// σ of the vertical angle, radians.
    pub angle_v: f64,
    /// The instrument's position in its frame.
    pub position: [f64; 3],
}

impl Instrument {
    /// A model at the frame's origin.
    pub fn new(frame: Frame, distance_a: f64, distance_b: f64, angle_h: f64, angle_v: f64) -> Self {
        Instrument {
            frame,
            distance_a,
            distance_b,
            angle_h,
            angle_v,
            position: [0.0; 3],
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::InvalidInstrument`] naming the field: `distance_a` or `distance_b` negative or
    /// not finite, both zero (reported on `distance_a`), an angle σ not finite and positive, a
    /// position coordinate not finite.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field, value| {
            Err(Error::InvalidInstrument {
                frame: self.frame,
                field,
                value,
            })
        };
        for (field, value) in [
            ("distance_a", self.distance_a),
            ("distance_b", self.distance_b),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return bad(field, value);
            }
        }
        if self.distance_a == 0.0 && self.distance_b == 0.0 {
            return bad("distance_a", 0.0);
        }
        for (field, value) in [("angle_h", self.angle_h), ("angle_v", self.angle_v)] {
            if !(value > 0.0 && value.is_finite()) {
                return bad(field, value);
            }
        }
        if let Some(&value) = self.position.iter().find(|c| !c.is_finite()) {
            return bad("position", value);
        }
        Ok(())
    }
}

/// The covariance of a point measured by `model`.
///
/// # Errors
/// Whatever [`Instrument::validate`] refuses; [`Error::NonFinite`], [`Error::PointAtInstrument`]
/// or [`Error::PointAtZenith`] for the point, named as point 1 (index 0; see
/// [`point_covariances`] for lists).
pub fn point_covariance(model: &Instrument, point: [f64; 3]) -> Result<Cov3, Error> {
    model.validate()?;
    covariance(model, point, 0)
}

/// The covariance of each point of a list measured by `model`; errors name the point.
///
/// # Errors
/// As [`point_covariance`].
pub fn point_covariances(model: &Instrument, points: &[[f64; 3]]) -> Result<Vec<Cov3>, Error> {
    model.validate()?;
    check_finite(points, model.frame)?;
    points
        .iter()
        .enumerate()
        .map(|(i, p)| covariance(model, *p, i))
        .collect()
}

fn covariance(model: &Instrument, point: [f64; 3], index: usize) -> Result<Cov3, Error> {
    check_finite(&[point], model.frame).map_err(|e| match e {
        Error::NonFinite { frame, axis, .. } => Error::NonFinite {
            frame,
            point: index,
            axis,
        },
        other => other,
    })?;
    let o = model.position;
    let (x, y, z) = (point[0] - o[0], point[1] - o[1], point[2] - o[2]);
    let d = x.hypot(y).hypot(z);
    let frame = model.frame;
    if d == 0.0 || !d.is_finite() {
        return Err(Error::PointAtInstrument {
            frame,
            point: index,
        });
    }
    let rho = x.hypot(y);
    if rho <= ZENITH_LIMIT * d {
        return Err(Error::PointAtZenith {
            frame,
            point: index,
        });
    }
    let u = [x / d, y / d, z / d];
    let eh = [-y / rho, x / rho, 0.0];
    let ev = [-z * x / (rho * d), -z * y / (rho * d), rho / d];
    let sd = model.distance_a + model.distance_b * d;
    let (vd, vh, vv) = (
        sd * sd,
        (rho * model.angle_h).powi(2),
        (d * model.angle_v).powi(2),
    );
    Ok(core::array::from_fn(|i| {
        core::array::from_fn(|j| vd * u[i] * u[j] + vh * eh[i] * eh[j] + vv * ev[i] * ev[j])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Axis;
    use nalgebra::{Matrix3, SymmetricEigen};
    use rand::{rngs::StdRng, Rng, SeedableRng};
    use rand_distr::StandardNormal;

    const ARCSEC: f64 = core::f64::consts::PI / 648_000.0;

    fn tracker() -> Instrument {
        Instrument::new(Frame::B, 0.015, 6e-6, 1.0 * ARCSEC, 2.0 * ARCSEC)
    }

    #[test]
    fn straight_ahead_on_each_axis() {
        let t = tracker();
        let l = 8000.0;
        let sd = 0.015 + 6e-6 * l;
        let c = point_covariance(&t, [l, 0.0, 0.0]).unwrap();
        let want = [sd * sd, (l * ARCSEC).powi(2), (l * 2.0 * ARCSEC).powi(2)];
        for i in 0..3 {
            for j in 0..3 {
                let w = if i == j { want[i] } else { 0.0 };
                assert!((c[i][j] - w).abs() < 1e-15, "{i}{j}: {} {w}", c[i][j]);
            }
        }
        // On y the horizontal angle moves the point along −x; the position shifts everything.
        let moved = Instrument {
            position: [100.0, -20.0, 3.0],
            ..t
        };
        let c = point_covariance(&moved, [100.0, l - 20.0, 3.0]).unwrap();
        assert!((c[0][0] - want[1]).abs() < 1e-15 && (c[1][1] - want[0]).abs() < 1e-15);
        assert!((c[2][2] - want[2]).abs() < 1e-15 && c[0][1].abs() < 1e-15);
    }

    #[test]
    fn elevated_point_in_closed_form() {
        // At 30° elevation the vertical-angle error moves the point along (−sin v, 0, cos v) and
        // the horizontal one along y by d·cos v·σ_h.
        let t = tracker();
        let (d, v) = (5000.0f64, 30f64.to_radians());
        let c = point_covariance(&t, [d * v.cos(), 0.0, d * v.sin()]).unwrap();
        let sd = 0.015 + 6e-6 * d;
        let sv = d * 2.0 * ARCSEC;
        let xx = (sd * v.cos()).powi(2) + (sv * v.sin()).powi(2);
        let xz = (sd * sd - sv * sv) * v.sin() * v.cos();
        assert!((c[0][0] - xx).abs() < 1e-14 && (c[0][2] - xz).abs() < 1e-14);
        assert!((c[1][1] - (d * v.cos() * ARCSEC).powi(2)).abs() < 1e-15);
    }

    #[test]
    fn positive_definite_with_the_three_sigmas_as_eigenvalues() {
        let t = tracker();
        let mut rng = StdRng::seed_from_u64(1);
        for _ in 0..200 {
            let p: [f64; 3] = core::array::from_fn(|_| rng.random_range(-10_000.0..10_000.0));
            let c = point_covariance(&t, p).unwrap();
            let m = Matrix3::from_fn(|i, j| c[i][j]);
            assert!(m.cholesky().is_some());
            let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let rho = p[0].hypot(p[1]);
            let mut want = [
                (0.015 + 6e-6 * d).powi(2),
                (rho * ARCSEC).powi(2),
                (d * 2.0 * ARCSEC).powi(2),
            ];
            want.sort_by(f64::total_cmp);
            let mut got: Vec<f64> = SymmetricEigen::new(m).eigenvalues.iter().copied().collect();
            got.sort_by(f64::total_cmp);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-12 * want[2],
                    "{got:?} {want:?}"
                );
            }
        }
    }

    #[test]
    fn monte_carlo_of_the_spherical_observations() {
        // 20 000 simulated measurements of a point; sample covariance against the propagation,
        // each element within 4.5 standard errors √((C_ii·C_jj + C_ij²)/N).
        let t = Instrument::new(Frame::A, 0.02, 1e-5, 3.0 * ARCSEC, 2.0 * ARCSEC);
        let p = [3000.0, -4000.0, 1500.0];
        let c = point_covariance(&t, p).unwrap();
        let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let (h, v) = (p[1].atan2(p[0]), (p[2] / d).asin());
        let sd = 0.02 + 1e-5 * d;
        let n = 20_000;
        let mut rng = StdRng::seed_from_u64(9);
        let samples: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                let z: [f64; 3] = core::array::from_fn(|_| rng.sample(StandardNormal));
                let (dd, hh, vv) = (d + sd * z[0], h + t.angle_h * z[1], v + t.angle_v * z[2]);
                [
                    dd * vv.cos() * hh.cos(),
                    dd * vv.cos() * hh.sin(),
                    dd * vv.sin(),
                ]
            })
            .collect();
        let mean: [f64; 3] =
            core::array::from_fn(|k| samples.iter().map(|s| s[k]).sum::<f64>() / n as f64);
        for i in 0..3 {
            for j in 0..3 {
                let s = samples
                    .iter()
                    .map(|s| (s[i] - mean[i]) * (s[j] - mean[j]))
                    .sum::<f64>()
                    / (n - 1) as f64;
                let se = ((c[i][i] * c[j][j] + c[i][j] * c[i][j]) / n as f64).sqrt();
                assert!(
                    (s - c[i][j]).abs() < 4.5 * se,
                    "{i}{j}: {s} {} ± {se}",
                    c[i][j]
                );
            }
        }
    }

    #[test]
    fn bad_models_and_points_are_named() {
        let t = tracker();
        let err = |m: Instrument| m.validate().unwrap_err();
        assert_eq!(
            err(Instrument { angle_h: 0.0, ..t }),
            Error::InvalidInstrument {
                frame: Frame::B,
                field: "angle_h",
                value: 0.0
            }
        );
        assert!(matches!(
            err(Instrument {
                angle_v: f64::NAN,
                ..t
            }),
            Error::InvalidInstrument {
                field: "angle_v",
                ..
            }
        ));
        assert!(matches!(
            err(Instrument {
                distance_b: -1e-6,
                ..t
            }),
            Error::InvalidInstrument {
                field: "distance_b",
                ..
            }
        ));
        assert!(matches!(
            err(Instrument {
                distance_a: 0.0,
                distance_b: 0.0,
                ..t
            }),
            Error::InvalidInstrument {
                field: "distance_a",
                ..
            }
        ));
        assert!(matches!(
            err(Instrument {
                position: [0.0, f64::INFINITY, 0.0],
                ..t
            }),
            Error::InvalidInstrument {
                field: "position",
                ..
            }
        ));
        // a = 0 with b > 0 is a valid model.
        assert!(Instrument {
            distance_a: 0.0,
            ..t
        }
        .validate()
        .is_ok());
        let pts = [[1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 0.0, 5.0]];
        assert_eq!(
            point_covariances(&t, &pts),
            Err(Error::PointAtInstrument {
                frame: Frame::B,
                point: 1
            })
        );
        assert_eq!(
            point_covariances(&t, &[pts[0], pts[2]]),
            Err(Error::PointAtZenith {
                frame: Frame::B,
                point: 1
            })
        );
        assert_eq!(
            point_covariances(&t, &[pts[0], [f64::NAN, 0.0, 1.0]]),
            Err(Error::NonFinite {
                frame: Frame::B,
                point: 1,
                axis: Axis::X
            })
        );
        assert!(point_covariance(&t, [1.0, 0.0, 0.0]).is_ok());
    }
}
