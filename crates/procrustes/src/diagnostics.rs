//! Per-point diagnostics: the leave-one-out residual, which finds a bumped nest, and the check for
//! repeated points.
//!
//! The leave-one-out residual of a used point is its `|d|` under the transform fitted to all the
//! other used points. Because the closed-form fit depends on the points only through their
//! centred moments, each refit is an exact rank-one downdate of the moments plus one 3×3 SVD:
//! O(n) in all, not O(n²). For a point left out of the fit it is simply its `|d|`.
//!
//! [`crate::fit`] skips both above [`crate::FitOptions::diagnostics_limit`] points (10⁴ by
//! default): each refit costs one 3×3 SVD, about a microsecond, so 10⁶ points would add a second
//! to a fit that otherwise takes milliseconds. [`crate::FitState`] computes them at any size
//! instead, the leave-one-out residuals for any range of points (so a worker can run them in
//! chunks with progress and cancel) and the duplicate check in expected O(n): a hash pass keeps
//! only the points whose coordinates occur twice, and only those are sorted.

use core::ops::Range;

use nalgebra::Vector3;

use crate::moments::Moments;
use crate::solve::solve;
use crate::statistics::distance;
use crate::{Frame, Model, Warning};

/// Leave-one-out `|d|` for the points in `range` (within the lists: the caller checks);
/// `None` where the remaining points cannot be fitted.
#[inline]
pub(crate) fn leave_one_out(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    weight: impl Fn(usize) -> f64,
    m: &Moments,
    model: Model,
    residuals: &[[f64; 3]],
    range: Range<usize>,
) -> Vec<Option<f64>> {
    range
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
#[inline]
pub(crate) fn duplicates(points: &[[f64; 3]], frame: Frame, used: &[bool]) -> Vec<Warning> {
    // Adding 0.0 maps −0.0 to +0.0 so that the total order puts equal points side by side.
    let key = |i: usize| points[i].map(|c| c + 0.0);
    let mut idx = repeated(points, used);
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

/// Below this many used points the sort takes them all; above, the hash pass picks first.
const SORT_ALL: usize = 64;

/// The used points whose coordinates (−0 read as +0) equal another used point's, in index order:
/// all used points when they are few. Equal points stay side by side, in the same order, when
/// the sort in [`duplicates`] sees only these, so the warnings are those of sorting them all.
/// Expected O(n), by linear probing in a table of at least twice as many slots as points; each
/// slot keeps 32 bits of the hash beside the index, so a probe reads another point's coordinates
/// only when those bits match (one cache miss a point rather than two).
#[inline]
fn repeated(points: &[[f64; 3]], used: &[bool]) -> Vec<usize> {
    let idx: Vec<usize> = (0..points.len()).filter(|&i| used[i]).collect();
    if idx.len() <= SORT_ALL {
        return idx;
    }
    let key = |i: usize| points[i].map(|c| c + 0.0);
    let slots = (2 * idx.len()).next_power_of_two();
    let mask = slots - 1;
    let mut table: Vec<(u32, usize)> = vec![(0, usize::MAX); slots];
    let mut twice = vec![false; points.len()];
    for &i in &idx {
        let k = key(i);
        let bits = k.map(f64::to_bits);
        // A multiplicative mix of the three bit patterns; the top bits are the best mixed.
        let h = (bits[0].wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ bits[1].wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
            ^ bits[2].wrapping_mul(0x1656_67B1_9E37_79F9))
        .wrapping_mul(0xFF51_AFD7_ED55_8CCD);
        let tag = h as u32;
        let mut slot = (h >> 32) as usize & mask;
        loop {
            let (t, j) = table[slot];
            if j == usize::MAX {
                table[slot] = (tag, i);
                break;
            }
            if t == tag && key(j) == k {
                twice[i] = true;
                twice[j] = true;
                break;
            }
            slot = (slot + 1) & mask;
        }
    }
    idx.into_iter().filter(|&i| twice[i]).collect()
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

    /// The warnings of sorting every used point, without the hash pass.
    fn by_full_sort(points: &[[f64; 3]], frame: Frame, used: &[bool]) -> Vec<Warning> {
        let key = |i: usize| points[i].map(|c| c + 0.0);
        let mut idx: Vec<usize> = (0..points.len()).filter(|&i| used[i]).collect();
        idx.sort_by(|&i, &j| {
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

    #[test]
    fn the_hash_pass_gives_the_warnings_of_the_full_sort() {
        let mut seed = 99_u64;
        let mut next = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        for n in [10, 65, 200, 3000] {
            for round in 0..20 {
                // Few distinct values, so that repeats of 2, 3 and more points are common;
                // some points left out of the fit, and −0 beside +0.
                let spread = 1 + n as u64 / (1 + round % 4) as u64;
                let points: Vec<[f64; 3]> = (0..n)
                    .map(|_| {
                        let v = next(spread) as f64 - 3.0;
                        [v * 0.5, if next(2) == 0 { -0.0 } else { 0.0 }, v * v]
                    })
                    .collect();
                let used: Vec<bool> = (0..n).map(|_| next(5) != 0).collect();
                assert_eq!(
                    duplicates(&points, Frame::A, &used),
                    by_full_sort(&points, Frame::A, &used),
                    "n = {n}, round {round}"
                );
            }
        }
    }

    #[test]
    fn a_million_distinct_points_have_no_repeats() {
        let points: Vec<[f64; 3]> = (0..1_000_000)
            .map(|i| [i as f64, (i % 7) as f64, 0.0])
            .collect();
        assert!(repeated(&points, &vec![true; points.len()]).is_empty());
    }
}
