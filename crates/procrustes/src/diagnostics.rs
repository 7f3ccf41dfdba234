//! Per-point diagnostics: the leave-one-out residual, which finds a bumped nest, and the check for
//! repeated points.
//!
//! The leave-one-out residual of a used point is its `|d|` under the transform fitted to all the
//! other used points. Because the closed-form fit depends on the points only through their
//! centred moments, each refit is an exact rank-one downdate of the moments plus one 3×3 SVD:
//! O(n) in all, not O(n²). For a point left out of the fit it is simply its `|d|`.
//!
//! Both diagnostics are skipped above [`crate::FitOptions::diagnostics_limit`] points (10⁴ by
//! default). Each refit costs one 3×3 SVD, about a microsecond, so 10⁶ points would add a second
//! to a fit that otherwise takes tens of milliseconds; and with that many points one point's own
//! influence on the fit, about p/n, is too small to make its leave-one-out residual differ from
//! its plain residual.

use nalgebra::Vector3;

use crate::moments::Moments;
use crate::solve::solve;
use crate::statistics::distance;
use crate::{Frame, Model, Warning};

/// Leave-one-out `|d|` for every point; `None` where the remaining points cannot be fitted.
pub(crate) fn leave_one_out(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    weight: impl Fn(usize) -> f64,
    m: &Moments,
    model: Model,
    residuals: &[[f64; 3]],
) -> Vec<Option<f64>> {
    (0..a.len())
        .map(|i| {
            let w = weight(i);
            if w == 0.0 {
                return Some(distance(&residuals[i]));
            }
            // The solve's own rank test of F is enough here: it rejects a remainder that is
            // collinear in either frame.
            let s = solve(&m.without(&a[i], &b[i], w)?, model).ok()?;
            let t = &s.transform;
            let pred =
                t.scale * (t.rotation * (Vector3::from(b[i]) - m.origin_b)) + s.shifted_translation;
            Some((pred - (Vector3::from(a[i]) - m.origin_a)).norm())
        })
        .collect()
}

/// At most this many duplicate warnings per frame, so a pasted block does not flood the list.
const MAX_DUPLICATES: usize = 5;

/// Pairs of used points with identical coordinates in one frame.
pub(crate) fn duplicates(points: &[[f64; 3]], frame: Frame, used: &[bool]) -> Vec<Warning> {
    // Adding 0.0 maps −0.0 to +0.0 so that the total order puts equal points side by side.
    let key = |i: usize| points[i].map(|c| c + 0.0);
    let mut idx: Vec<usize> = (0..points.len()).filter(|&i| used[i]).collect();
    idx.sort_unstable_by(|&i, &j| {
        let (p, q) = (key(i), key(j));
        (0..3)
            .map(|k| p[k].total_cmp(&q[k]))
            .find(|o| o.is_ne())
            .unwrap_or(core::cmp::Ordering::Equal)
            .then(i.cmp(&j))
    });
    idx.windows(2)
        .filter(|w| key(w[0]) == key(w[1]))
        .take(MAX_DUPLICATES)
        .map(|w| Warning::DuplicatePoint {
            frame,
            first: w[0],
            second: w[1],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_found_in_any_order_and_ignore_excluded_points() {
        let p = [
            [1.0, 2.0, 3.0],
            [0.0, 0.0, 0.0],
            [4.0, 5.0, 6.0],
            [-0.0, 0.0, 0.0],
            [1.0, 2.0, 3.0],
        ];
        let all = duplicates(&p, Frame::B, &[true; 5]);
        assert_eq!(
            all,
            vec![
                Warning::DuplicatePoint {
                    frame: Frame::B,
                    first: 1,
                    second: 3
                },
                Warning::DuplicatePoint {
                    frame: Frame::B,
                    first: 0,
                    second: 4
                },
            ]
        );
        assert_eq!(
            duplicates(&p, Frame::B, &[true, true, true, true, false]).len(),
            1
        );
        assert!(duplicates(&p[..3], Frame::A, &[true; 3]).is_empty());
    }
}
