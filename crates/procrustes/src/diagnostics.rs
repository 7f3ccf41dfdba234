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
    heap_sort(&mut idx, |i, j| {
        let (p, q) = (key(i), key(j));
        (0..3)
            .map(|k| p[k].total_cmp(&q[k]))
            .find(|o| o.is_ne())
            .unwrap_or(core::cmp::Ordering::Equal)
            .then(i.cmp(&j))
            .is_lt()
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

/// Sorts by a strict total order `less`: a heapsort of a few hundred bytes of wasm, where
/// `sort_unstable_by` brought 5 KB. (With the index as the tie-break every sort gives the same
/// order.)
fn heap_sort(v: &mut [usize], less: impl Fn(usize, usize) -> bool) {
    let sift = |v: &mut [usize], mut root: usize, end: usize| loop {
        let mut child = 2 * root + 1;
        if child >= end {
            break;
        }
        if child + 1 < end && less(v[child], v[child + 1]) {
            child += 1;
        }
        if !less(v[root], v[child]) {
            break;
        }
        v.swap(root, child);
        root = child;
    };
    let n = v.len();
    for start in (0..n / 2).rev() {
        sift(v, start, n);
    }
    for end in (1..n).rev() {
        v.swap(0, end);
        sift(v, 0, end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heap_sort_matches_the_standard_sort() {
        let mut seed = 12345_u64;
        for n in 0..40 {
            let keys: Vec<u64> = (0..n)
                .map(|_| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (seed >> 33) % 7
                })
                .collect();
            let order = |i: usize, j: usize| keys[i].cmp(&keys[j]).then(i.cmp(&j));
            let mut want: Vec<usize> = (0..n).rev().collect();
            want.sort_unstable_by(|&i, &j| order(i, j));
            let mut got: Vec<usize> = (0..n).rev().collect();
            heap_sort(&mut got, |i, j| order(i, j).is_lt());
            assert_eq!(got, want, "n = {n}");
        }
    }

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
