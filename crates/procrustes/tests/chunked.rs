//! `fit_into` and the deferred diagnostics of `FitState` against `fit`: the same bits for the
//! fit, the leave-one-out residuals in any chunking, and the duplicate check; and the
//! leave-one-out residuals against a second method, an independent refit without the point.

use procrustes::rotation::CardanAngles;
use procrustes::{distance, fit, fit_into, FitOptions, FitOutputs, Model, Similarity, Warning};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    a: Vec<[f64; 3]>,
    b: Vec<[f64; 3]>,
    weights: Option<Vec<f64>>,
    model: Model,
}

/// A noisy similarity of a spread cloud, at magnitude `10^k` and offset, optionally weighted
/// (about one point in five out of the fit), with a repeated point now and then.
fn case() -> impl Strategy<Value = Case> {
    (
        4usize..60,
        -2i32..4,
        prop_oneof![Just(0.0), Just(6.4e6)],
        any::<u64>(),
        0usize..3,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(n, k, offset, seed, model, weighted, repeat)| {
            let mut s = seed;
            let mut next = move || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let size = 10f64.powi(k);
            let t = Similarity::new(
                1.0 + 3e-5,
                CardanAngles {
                    x: 1.5,
                    y: -0.5,
                    z: 120.0,
                }
                .to_matrix(),
                [offset * 0.1 + 20.0, -5.0, 1.0],
            );
            let mut b: Vec<[f64; 3]> = (0..n)
                .map(|_| [offset + size * next(), size * next(), size * 0.3 * next()])
                .collect();
            if repeat {
                b[n - 1] = b[1];
            }
            let a = b
                .iter()
                .map(|&p| t.apply(p).map(|c| c + 1e-4 * size * next()))
                .collect();
            let weights = weighted.then(|| {
                (0..n)
                    .map(|i| if i % 5 == 2 { 0.0 } else { 0.5 + next() })
                    .collect()
            });
            let model = [Model::Similarity, Model::Rigid, Model::FixedScale(1.00003)][model];
            Case {
                a,
                b,
                weights,
                model,
            }
        })
}

fn options(c: &Case, diagnostics_limit: usize) -> FitOptions<'_> {
    FitOptions {
        model: c.model,
        weights: c.weights.as_deref(),
        diagnostics_limit,
    }
}

/// Same bits, NaN equal to NaN.
fn same(x: f64, y: f64) -> bool {
    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn fit_into_is_fit_bit_for_bit(c in case()) {
        let Ok(want) = fit(&c.a, &c.b, &options(&c, usize::MAX)) else {
            return Err(TestCaseError::reject("no fit"));
        };
        let mut out = FitOutputs::default();
        // Twice into the same outputs: the second fit reuses their memory.
        for _ in 0..2 {
            let s = fit_into(&c.a, &c.b, &options(&c, usize::MAX), &mut out).unwrap();
            prop_assert_eq!(s.transform, want.transform);
            prop_assert_eq!(s.used, want.used);
            prop_assert_eq!(s.all, want.all);
            prop_assert_eq!(s.sigma0.to_bits(), want.sigma0.to_bits());
            prop_assert_eq!(&s.uncertainty, &want.uncertainty);
            prop_assert_eq!(&s.warnings, &want.warnings);
            prop_assert_eq!(&out.transformed, &want.transformed);
            prop_assert_eq!(&out.residuals, &want.residuals);
            prop_assert_eq!(&out.in_fit, &want.in_fit);
            let d: Vec<f64> = want.residuals.iter().map(distance).collect();
            prop_assert_eq!(&out.distances, &d);
        }
    }

    #[test]
    fn chunked_leave_one_out_is_the_fits_and_a_refit_without_the_point(c in case(), chunk in 1usize..20) {
        let Ok(want) = fit(&c.a, &c.b, &options(&c, usize::MAX)) else {
            return Err(TestCaseError::reject("no fit"));
        };
        let whole = want.leave_one_out.clone().unwrap();
        let mut out = FitOutputs::default();
        let s = fit_into(&c.a, &c.b, &options(&c, 0), &mut out).unwrap();
        let n = c.a.len();
        let skipped = Warning::DiagnosticsSkipped { points: n, limit: 0 };
        prop_assert!(s.warnings.contains(&skipped));
        let w = c.weights.as_deref();
        let mut got = Vec::new();
        for start in (0..n).step_by(chunk) {
            got.extend(s.state.leave_one_out(&c.a, &c.b, w, &out.residuals, start..(start + chunk).min(n)).unwrap());
        }
        prop_assert_eq!(got.len(), n);
        for (i, (g, h)) in got.iter().zip(&whole).enumerate() {
            prop_assert!(match (g, h) { (Some(x), Some(y)) => same(*x, *y), (None, None) => true, _ => false }, "point {}: {:?} against {:?}", i, g, h);
        }
        // The duplicate check at any size gives the fit's.
        let dups: Vec<Warning> = want.warnings.iter().filter(|w| matches!(w, Warning::DuplicatePoint { .. })).cloned().collect();
        prop_assert_eq!(s.state.duplicates(&c.a, &c.b, w).unwrap(), dups);

        // Second method: refit from scratch with the point's weight set to 0.
        let size = c.b.iter().flatten().map(|x| (x - c.b[0][0]).abs()).fold(0.0, f64::max).max(1e-300);
        let magnitude = c.a.iter().chain(&c.b).flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            let mut wi: Vec<f64> = c.weights.clone().unwrap_or_else(|| vec![1.0; n]);
            if wi[i] == 0.0 {
                prop_assert!(same(got[i].unwrap(), want.distance(i).unwrap()));
                continue;
            }
            wi[i] = 0.0;
            let Ok(refit) = fit(&c.a, &c.b, &FitOptions { model: c.model, weights: Some(&wi), diagnostics_limit: 0 }) else {
                continue; // the rest cannot be fitted (too few points, weak geometry)
            };
            let (Some(d), Some(r)) = (got[i], refit.distance(i)) else { continue };
            let tol = 1e-10 * size + 1e-13 * magnitude;
            prop_assert!((d - r).abs() <= tol, "point {}: downdate {:e}, refit {:e}, tolerance {:e}", i, d, r, tol);
        }
    }
}

#[test]
fn bad_ranges_and_lists_compute_nothing() {
    let b: Vec<[f64; 3]> = (0..10)
        .map(|i| {
            let t = i as f64;
            [t.sin() * 10.0, t.cos() * 7.0, t * 0.3]
        })
        .collect();
    let a: Vec<[f64; 3]> = b.iter().map(|p| [p[1], -p[0], p[2] + 1.0]).collect();
    let deferred = FitOptions {
        diagnostics_limit: 0,
        ..Default::default()
    };
    let mut out = FitOutputs::default();
    let s = fit_into(&a, &b, &deferred, &mut out).unwrap().state;
    let e = &out.residuals;
    assert_eq!(s.points(), 10);
    assert!(s.leave_one_out(&a, &b, None, e, 0..11).is_none());
    #[allow(clippy::reversed_empty_ranges)]
    let backwards = 5..4;
    assert!(s.leave_one_out(&a, &b, None, e, backwards).is_none());
    assert!(s.leave_one_out(&a[..9], &b, None, e, 0..3).is_none());
    assert!(s.leave_one_out(&a, &b, Some(&[1.0; 3]), e, 0..3).is_none());
    assert!(s.leave_one_out(&a, &b, None, &e[..9], 0..3).is_none());
    assert!(s.duplicates(&a, &b[..9], None).is_none());
    assert_eq!(s.leave_one_out(&a, &b, None, e, 10..10), Some(vec![]));
    assert_eq!(s.leave_one_out(&a, &b, None, e, 0..10).unwrap().len(), 10);
    // A failed fit leaves the outputs usable for the next one.
    let mut bad = b.clone();
    bad[3][1] = f64::NAN;
    assert!(fit_into(&a, &bad, &deferred, &mut out).is_err());
    assert!(fit_into(&a, &b, &deferred, &mut out).is_ok());
    assert_eq!(out.residuals.len(), 10);
}
