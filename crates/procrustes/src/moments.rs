//! Weighted, centred first and second moments of the common points: everything the closed-form
//! fit needs, gathered in one pass.
//!
//! Sums are taken in coordinates shifted by the first used point, so that offsets of 10⁷ (for
//! example geocentric metres) do not cancel the spread away: the products then have the size of
//! the spread, not of the offset.

use nalgebra::{Matrix3, Vector3};

use crate::error::{check_finite, Frame};
use crate::Error;

/// Centred moments of the used points, `B → A`.
#[derive(Clone, Debug)]
pub(crate) struct Moments {
    /// Number of points with a non-zero weight.
    pub used: usize,
    /// Index of the first used point, the shift origin.
    pub first: usize,
    /// Σw.
    pub weight: f64,
    /// The shift origins: the first used point in A and in B.
    pub origin_a: Vector3<f64>,
    pub origin_b: Vector3<f64>,
    /// Weighted means relative to the origins.
    pub mean_a: Vector3<f64>,
    pub mean_b: Vector3<f64>,
    /// Σw·(a−ā)(b−b̄)ᵀ, the cross-covariance F.
    pub cross: Matrix3<f64>,
    /// Σw·(a−ā)(a−ā)ᵀ and Σw·(b−b̄)(b−b̄)ᵀ.
    pub cov_a: Matrix3<f64>,
    pub cov_b: Matrix3<f64>,
    /// Bound on the largest absolute coordinate of the used points, per frame (within a factor
    /// √3): the magnitude that sets the rounding floor of the input.
    pub magnitude_a: f64,
    pub magnitude_b: f64,
}

/// Running sums of the accumulation, as plain scalars so the loop stays in registers.
#[derive(Default)]
struct Sums {
    w: f64,
    a: [f64; 3],
    b: [f64; 3],
    ab: [f64; 9],
    aa: [f64; 6],
    bb: [f64; 6],
}

impl Sums {
    #[inline(always)]
    fn add(&mut self, w: f64, d: &[f64; 3], e: &[f64; 3]) {
        let wd = [w * d[0], w * d[1], w * d[2]];
        let we = [w * e[0], w * e[1], w * e[2]];
        self.w += w;
        for r in 0..3 {
            self.a[r] += wd[r];
            self.b[r] += we[r];
            for c in 0..3 {
                self.ab[3 * r + c] += wd[r] * e[c];
            }
        }
        for (k, (r, c)) in UPPER.iter().enumerate() {
            self.aa[k] += wd[*r] * d[*c];
            self.bb[k] += we[*r] * e[*c];
        }
    }
}

/// Index pairs of the upper triangle of a symmetric 3×3 matrix, row by row.
const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// The weighted centroids of both frames, summed relative to point `first` (so that large
/// offsets do not swamp the sums), rounded to doubles: the shift origins of the second pass.
/// Weights are validated by the caller's pass; here an invalid one only spoils the origin, which
/// that pass then reports.
#[inline]
fn centroids(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    weights: Option<&[f64]>,
    first: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let (pa, pb) = (a[first], b[first]);
    let (mut sw, mut sa, mut sb) = (0.0, [0.0; 3], [0.0; 3]);
    for (i, (qa, qb)) in a.iter().zip(b).enumerate().skip(first) {
        let w = weights.map_or(1.0, |ws| ws[i]);
        if w > 0.0 {
            sw += w;
            for k in 0..3 {
                sa[k] += w * (qa[k] - pa[k]);
                sb[k] += w * (qb[k] - pb[k]);
            }
        }
    }
    let mean = |p: [f64; 3], s: [f64; 3]| {
        Vector3::new(p[0] + s[0] / sw, p[1] + s[1] / sw, p[2] + s[2] / sw)
    };
    (mean(pa, sa), mean(pb, sb))
}

/// Validates the input and accumulates the moments in two passes: the centroids first, then the
/// sums of products about them.
///
/// Coordinates are checked through the sums: a NaN or infinite coordinate of a used point makes
/// them non-finite, and only then are the points scanned to name it. Points with weight 0 are
/// checked by the residual pass.
///
/// # Errors
/// Non-finite coordinates, invalid weights, and fewer than three used points.
#[inline]
pub(crate) fn accumulate(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    weights: Option<&[f64]>,
) -> Result<Moments, Error> {
    // Find the shift origin first, so the hot loop below has no branch on it.
    let weight = |i: usize| -> Result<f64, Error> {
        let w = weights.map_or(1.0, |ws| ws[i]);
        if w.is_finite() && w >= 0.0 {
            Ok(w)
        } else {
            Err(Error::InvalidWeight {
                point: i,
                weight: w,
            })
        }
    };
    let mut first = None;
    for i in 0..a.len() {
        if weight(i)? > 0.0 {
            first = Some(i);
            break;
        }
    }
    let (oa, ob) = match first {
        Some(i) => centroids(a, b, weights, i),
        None => (Vector3::zeros(), Vector3::zeros()),
    };
    // Plain scalar sums: Σw, Σw·a, Σw·b, Σw·a·bᵀ, and the upper triangles of Σw·a·aᵀ and Σw·b·bᵀ.
    let mut s = Sums::default();
    let (mut far_a, mut far_b) = (0.0f64, 0.0f64);
    let mut used = 0usize;
    for (i, (pa, pb)) in a.iter().zip(b).enumerate() {
        let w = weight(i)?;
        if w == 0.0 {
            continue;
        }
        let d = [pa[0] - oa.x, pa[1] - oa.y, pa[2] - oa.z];
        let e = [pb[0] - ob.x, pb[1] - ob.y, pb[2] - ob.z];
        s.add(w, &d, &e);
        let (ra, rb) = (
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2],
            e[0] * e[0] + e[1] * e[1] + e[2] * e[2],
        );
        far_a = if ra > far_a { ra } else { far_a };
        far_b = if rb > far_b { rb } else { far_b };
        used += 1;
    }
    let sym = |u: &[f64; 6]| Matrix3::new(u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5]);
    let (sw, sa, sb) = (s.w, Vector3::from(s.a), Vector3::from(s.b));
    let (sab, saa, sbb) = (Matrix3::from_row_slice(&s.ab), sym(&s.aa), sym(&s.bb));
    let Some(first) = first else {
        return Err(if a.is_empty() {
            Error::TooFewPoints { found: 0 }
        } else {
            Error::AllWeightsZero
        });
    };
    if !(saa.trace() + sbb.trace() + oa.amax() + ob.amax()).is_finite() {
        check_finite(a, Frame::A)?;
        check_finite(b, Frame::B)?;
        return Err(Error::Overflow);
    }
    if used < 3 {
        return Err(Error::TooFewUsedPoints { used });
    }
    let (mean_a, mean_b) = (sa / sw, sb / sw);
    Ok(Moments {
        used,
        first,
        weight: sw,
        origin_a: oa,
        origin_b: ob,
        mean_a,
        mean_b,
        cross: sab - sa * mean_b.transpose(),
        cov_a: saa - sa * mean_a.transpose(),
        cov_b: sbb - sb * mean_b.transpose(),
        magnitude_a: oa.amax() + far_a.sqrt(),
        magnitude_b: ob.amax() + far_b.sqrt(),
    })
}

impl Moments {
    /// The moments with one used point taken out: an exact rank-one downdate of the centred
    /// sums. Returns `None` when fewer than three points would remain.
    #[inline]
    pub fn without(&self, a: &[f64; 3], b: &[f64; 3], w: f64) -> Option<Moments> {
        if self.used <= 3 {
            return None;
        }
        let rest = self.weight - w;
        let da = Vector3::from(*a) - self.origin_a - self.mean_a;
        let db = Vector3::from(*b) - self.origin_b - self.mean_b;
        let k = w * self.weight / rest;
        Some(Moments {
            used: self.used - 1,
            weight: rest,
            mean_a: self.mean_a - da * (w / rest),
            mean_b: self.mean_b - db * (w / rest),
            cross: self.cross - da * db.transpose() * k,
            cov_a: self.cov_a - da * da.transpose() * k,
            cov_b: self.cov_b - db * db.transpose() * k,
            ..*self
        })
    }

    /// The weighted centroid of the used points of B, in B's own coordinates.
    pub fn centroid_b(&self) -> Vector3<f64> {
        self.origin_b + self.mean_b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_pass(a: &[[f64; 3]], b: &[[f64; 3]], w: &[f64]) -> (Matrix3<f64>, Matrix3<f64>) {
        let sw: f64 = w.iter().sum();
        let mean = |p: &[[f64; 3]]| {
            p.iter()
                .zip(w)
                .fold(Vector3::zeros(), |s, (x, &wi)| s + Vector3::from(*x) * wi)
                / sw
        };
        let (ma, mb) = (mean(a), mean(b));
        let mut cross = Matrix3::zeros();
        let mut cov_b = Matrix3::zeros();
        for ((pa, pb), &wi) in a.iter().zip(b).zip(w) {
            let (da, db) = (Vector3::from(*pa) - ma, Vector3::from(*pb) - mb);
            cross += da * db.transpose() * wi;
            cov_b += db * db.transpose() * wi;
        }
        (cross, cov_b)
    }

    fn sample() -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>) {
        let a: Vec<[f64; 3]> = (0..7)
            .map(|i| {
                let t = i as f64;
                [t * 1.5 + 0.3, (t * 0.7).sin() * 4.0, t * t * 0.25 - 1.0]
            })
            .collect();
        let b = a
            .iter()
            .map(|p| [p[1] + 2.0, -p[0], p[2] * 1.1 + 0.05])
            .collect();
        let w = vec![1.0, 0.0, 2.0, 0.5, 1.0, 3.0, 1.0];
        (a, b, w)
    }

    #[test]
    fn one_pass_matches_two_pass() {
        let (a, b, w) = sample();
        let m = accumulate(&a, &b, Some(&w)).unwrap();
        let (cross, cov_b) = two_pass(&a, &b, &w);
        assert!((m.cross - cross).amax() < 1e-12);
        assert!((m.cov_b - cov_b).amax() < 1e-12);
        assert_eq!(m.used, 6);
        assert_eq!(m.weight, 8.5);
        assert_eq!(m.first, 0);
    }

    #[test]
    fn downdate_equals_refit_without_the_point() {
        let (a, b, w) = sample();
        let m = accumulate(&a, &b, Some(&w)).unwrap();
        let k = 3;
        let d = m.without(&a[k], &b[k], w[k]).unwrap();
        let mut w2 = w.clone();
        w2[k] = 0.0;
        let (cross, cov_b) = two_pass(&a, &b, &w2);
        assert!((d.cross - cross).amax() < 1e-12);
        assert!((d.cov_b - cov_b).amax() < 1e-12);
        let direct = accumulate(&a, &b, Some(&w2)).unwrap();
        assert!(((d.origin_a + d.mean_a) - (direct.origin_a + direct.mean_a)).amax() < 1e-13);
        assert_eq!(d.used, 5);
    }

    #[test]
    fn validation_errors() {
        let (a, b, _) = sample();
        let mut bad = b.clone();
        bad[4][0] = f64::NEG_INFINITY;
        assert!(matches!(
            accumulate(&a, &bad, None),
            Err(Error::NonFinite {
                frame: Frame::B,
                point: 4,
                ..
            })
        ));
        let w = [1.0, 1.0, -0.5, 1.0, 1.0, 1.0, 1.0];
        assert!(matches!(
            accumulate(&a, &b, Some(&w)),
            Err(Error::InvalidWeight { point: 2, .. })
        ));
        assert_eq!(
            accumulate(&a, &b, Some(&[0.0; 7])).unwrap_err(),
            Error::AllWeightsZero
        );
        let w = [0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        assert_eq!(
            accumulate(&a, &b, Some(&w)).unwrap_err(),
            Error::TooFewUsedPoints { used: 2 }
        );
    }

    #[test]
    fn large_offsets_do_not_cancel_the_spread() {
        // A unit cube 10⁷ away: naive raw sums would lose every digit of the spread.
        let off = 1e7;
        let cube: Vec<[f64; 3]> = (0..8)
            .map(|i| {
                [
                    off + (i & 1) as f64,
                    off + ((i >> 1) & 1) as f64,
                    off + (i >> 2) as f64,
                ]
            })
            .collect();
        let m = accumulate(&cube, &cube, None).unwrap();
        assert!((m.cov_b - Matrix3::identity() * 2.0).amax() < 1e-12);
    }
}
