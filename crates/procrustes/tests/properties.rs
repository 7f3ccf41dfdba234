//! Property tests over random transforms: any rotation (near 180° included), scales 10⁻³…10³,
//! translations and offsets up to 10⁷, 3 to 1000 points, with and without noise. Tolerances scale
//! with κ, the coordinates' magnitude over the points' spread, which sets how many digits the
//! input itself holds.
#![allow(clippy::needless_range_loop)]

mod common;

use procrustes::nalgebra::{Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};
use procrustes::{fit, FitOptions, Model, Similarity, Warning};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Case {
    truth: Similarity,
    a: Vec<[f64; 3]>,
    b: Vec<[f64; 3]>,
    /// Magnitude over spread of the worse-conditioned frame, times the conditioning of the
    /// point geometry (spread along its main axis over the spread off it).
    kappa: f64,
}

fn rotation() -> impl Strategy<Value = Matrix3<f64>> {
    let axis =
        prop::array::uniform3(-1.0f64..1.0).prop_filter("axis", |v| Vector3::from(*v).norm() > 0.1);
    let angle = prop_oneof![
        0.0f64..180.0,
        179.0f64..180.0,
        179.9999f64..180.0,
        0.0f64..1e-4
    ];
    (axis, angle).prop_map(|(v, deg)| {
        *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(v)), deg.to_radians())
            .matrix()
    })
}

fn conditioning(p: &[[f64; 3]]) -> f64 {
    let n = p.len() as f64;
    let mean = p
        .iter()
        .fold(Vector3::zeros(), |s, x| s + Vector3::from(*x))
        / n;
    let cov = p.iter().fold(Matrix3::zeros(), |s, x| {
        let d = Vector3::from(*x) - mean;
        s + d * d.transpose()
    });
    let mut l: Vec<f64> = SymmetricEigen::new(cov)
        .eigenvalues
        .iter()
        .map(|v| v.max(0.0))
        .collect();
    l.sort_by(|x, y| y.total_cmp(x));
    (l[0] / l[1]).sqrt().max(1.0)
}

fn magnitude(p: &[[f64; 3]]) -> f64 {
    p.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()))
}

fn case(noisy: bool) -> impl Strategy<Value = Case> {
    let n = prop_oneof![3usize..12, 12usize..1000];
    let scale = (-3.0f64..3.0).prop_map(|e| 10f64.powf(e));
    let translation = prop::array::uniform3(-1e7f64..1e7);
    let spread = (-1.0f64..4.0).prop_map(|e| 10f64.powf(e));
    let offset = prop_oneof![Just([0.0; 3]), prop::array::uniform3(-1e7f64..1e7)];
    let noise = if noisy {
        (1e-6f64..1e-3).boxed()
    } else {
        Just(0.0).boxed()
    };
    (n, rotation(), scale, translation, spread, offset, noise)
        .prop_flat_map(|(n, r, s, t, spread, offset, noise)| {
            let unit = prop::array::uniform3(-1.0f64..1.0);
            let jitter = prop::array::uniform3(-1.0f64..1.0);
            (
                prop::collection::vec((unit, jitter), n),
                Just((r, s, t, spread, offset, noise)),
            )
        })
        .prop_map(|(pts, (r, s, t, spread, offset, noise))| {
            let truth = Similarity::new(s, r, t);
            let b: Vec<[f64; 3]> = pts
                .iter()
                .map(|(u, _)| [0, 1, 2].map(|k| offset[k] + spread * u[k]))
                .collect();
            let a = b
                .iter()
                .zip(&pts)
                .map(|(p, (_, j))| {
                    let q = truth.apply(*p);
                    [0, 1, 2].map(|k| q[k] + noise * s * spread * j[k])
                })
                .collect::<Vec<_>>();
            let digits = (magnitude(&a) / (s * spread))
                .max(magnitude(&b) / spread)
                .max(1.0);
            let kappa = digits * conditioning(&b);
            Case { truth, a, b, kappa }
        })
}

/// Rejects draws whose geometry the solver itself calls weak or degenerate.
fn fit_well_posed(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    model: Model,
) -> Result<procrustes::Fit, TestCaseError> {
    match fit(a, b, &FitOptions::model(model)) {
        Ok(f)
            if f.warnings
                .iter()
                .any(|w| matches!(w, Warning::WeakGeometry { .. })) =>
        {
            Err(TestCaseError::reject("weak geometry"))
        }
        Ok(f) => Ok(f),
        Err(e) => Err(TestCaseError::reject(e.to_string())),
    }
}

fn rotation_tolerance(kappa: f64) -> f64 {
    1e-13 * kappa + 1e-12
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, max_global_rejects: 2000, ..ProptestConfig::default() })]

    #[test]
    fn exact_data_recovers_the_transform(c in case(false)) {
        let f = fit_well_posed(&c.a, &c.b, Model::Similarity)?;
        let t = f.transform;
        let tol = rotation_tolerance(c.kappa);
        prop_assert!((t.rotation - c.truth.rotation).amax() <= tol,
            "ΔR = {:e}, κ = {:e}", (t.rotation - c.truth.rotation).amax(), c.kappa);
        prop_assert!((t.scale / c.truth.scale - 1.0).abs() <= tol, "ΔS/S = {:e}", t.scale / c.truth.scale - 1.0);
        prop_assert!((t.rotation.determinant() - 1.0).abs() < 1e-12);
        let lever = c.truth.translation.norm() + c.truth.scale * magnitude(&c.b);
        prop_assert!((t.translation - c.truth.translation).amax() <= tol * lever);
        // Residuals at rounding level of A's coordinates.
        let floor = tol * c.truth.scale * magnitude(&c.b) + 1e-15 * magnitude(&c.a);
        prop_assert!(f.all.max_distance <= 4.0 * floor, "max |d| {:e} against {:e}", f.all.max_distance, floor);
    }

    #[test]
    fn permuting_the_points_changes_nothing(c in case(true), seed in any::<u64>()) {
        let f = fit_well_posed(&c.a, &c.b, Model::Similarity)?;
        let mut order: Vec<usize> = (0..c.a.len()).collect();
        let mut s = seed;
        for i in (1..order.len()).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            order.swap(i, (s >> 33) as usize % (i + 1));
        }
        let pa: Vec<_> = order.iter().map(|&i| c.a[i]).collect();
        let pb: Vec<_> = order.iter().map(|&i| c.b[i]).collect();
        let g = fit(&pa, &pb, &FitOptions::default()).unwrap();
        let tol = rotation_tolerance(c.kappa);
        prop_assert!((f.transform.rotation - g.transform.rotation).amax() <= tol);
        prop_assert!((f.transform.scale / g.transform.scale - 1.0).abs() <= tol);
        let len = tol * c.truth.scale * magnitude(&c.b) + 1e-15 * magnitude(&c.a);
        for (k, &i) in order.iter().enumerate() {
            for ax in 0..3 {
                prop_assert!((g.residuals[k][ax] - f.residuals[i][ax]).abs() <= 4.0 * len);
            }
        }
        prop_assert!((f.used.mean_error - g.used.mean_error).abs() <= 4.0 * len);
    }

    #[test]
    fn swapping_the_frames_gives_the_inverse(c in case(false)) {
        let f = fit_well_posed(&c.a, &c.b, Model::Similarity)?;
        let g = fit_well_posed(&c.b, &c.a, Model::Similarity)?;
        let inv = f.transform.inverse();
        let tol = rotation_tolerance(c.kappa);
        prop_assert!((g.transform.rotation - inv.rotation).amax() <= tol);
        prop_assert!((g.transform.scale / inv.scale - 1.0).abs() <= tol);
        for p in c.a.iter().take(10) {
            let (x, y) = (g.transform.apply(*p), inv.apply(*p));
            for k in 0..3 {
                prop_assert!((x[k] - y[k]).abs() <= tol * (magnitude(&c.b) + magnitude(&c.a) / c.truth.scale));
            }
        }
    }

    #[test]
    fn noisy_fit_agrees_with_horns_quaternion_method(c in case(true)) {
        let f = fit_well_posed(&c.a, &c.b, Model::Similarity)?;
        let (s, r, _) = common::horn(&c.a, &c.b, &vec![1.0; c.a.len()]);
        // Horn's centroids are sums of raw coordinates, so its own rounding grows with κ².
        let tol = 1e-12 * c.kappa * c.kappa.sqrt() + 1e-11;
        prop_assert!((f.transform.rotation - r).amax() <= tol, "ΔR = {:e} κ = {:e}", (f.transform.rotation - r).amax(), c.kappa);
        prop_assert!((f.transform.scale / s - 1.0).abs() <= tol);
    }

    #[test]
    fn forward_then_inverse_returns_the_input(c in case(true)) {
        let t = c.truth;
        let back = t.inverse().apply_all(&t.apply_all(&c.b).unwrap()).unwrap();
        let tol = 1e-14 * (magnitude(&c.b) + t.translation.norm() / t.scale + 1.0);
        for (p, q) in c.b.iter().zip(&back) {
            for k in 0..3 {
                prop_assert!((p[k] - q[k]).abs() <= tol, "{:e} against {:e}", (p[k] - q[k]).abs(), tol);
            }
        }
    }

    #[test]
    fn weight_two_equals_a_repeated_point(c in case(true)) {
        let f0 = fit_well_posed(&c.a, &c.b, Model::Similarity)?;
        let n = c.a.len();
        let mut w = vec![1.0; n];
        w[0] = 2.0;
        let fw = fit(&c.a, &c.b, &FitOptions { weights: Some(&w), ..FitOptions::default() }).unwrap();
        let (mut a2, mut b2) = (c.a.clone(), c.b.clone());
        a2.push(c.a[0]);
        b2.push(c.b[0]);
        let fd = fit(&a2, &b2, &FitOptions::default()).unwrap();
        let tol = rotation_tolerance(c.kappa);
        prop_assert!((fw.transform.rotation - fd.transform.rotation).amax() <= tol);
        prop_assert!((fw.transform.scale / fd.transform.scale - 1.0).abs() <= tol);
        prop_assert!(f0.used.count == n && fw.used.count == n && fd.used.count == n + 1);
    }
}

/// Coordinates and weights a careless paste or a hostile script might send.
fn garbage() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e-310),
        Just(1e300),
        Just(1.0),
        -1e4f64..1e4,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn no_input_panics(
        (a, b, w) in (0usize..8).prop_flat_map(|n| {
            let pts = |n| prop::collection::vec(prop::array::uniform3(garbage()), n);
            let m = prop_oneof![4 => Just(n), 1 => 0usize..8];
            (pts(n), m.prop_flat_map(pts), prop::option::of(prop::collection::vec(garbage(), n)))
        }),
        model in prop_oneof![Just(Model::Similarity), Just(Model::Rigid), garbage().prop_map(Model::FixedScale)],
        nominal in garbage(),
    ) {
        let options = FitOptions { model, weights: w.as_deref(), ..FitOptions::default() };
        if let Ok(f) = fit(&a, &b, &options) {
            // A fit that succeeds must be a usable one.
            prop_assert!((f.transform.rotation.determinant() - 1.0).abs() < 1e-9);
            prop_assert!(f.transform.scale.is_finite() && f.transform.scale > 0.0);
            prop_assert!(f.all.mean_error.is_finite() && f.sigma0.is_finite());
        }
        let _ = procrustes::score(&a, &b);
        let t = Similarity::new(nominal, Matrix3::identity(), [nominal; 3]);
        let _ = t.apply_all(&b);
        let bars: Vec<procrustes::ScaleBar> = a.iter().zip(&b).map(|(p, q)| procrustes::ScaleBar { end_1: *p, end_2: *q }).collect();
        let _ = procrustes::check_scale_bars(&t, &bars, nominal);
    }
}
