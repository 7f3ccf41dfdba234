//! The rigorous adjustment: its reductions to closed forms, the exactness of held parameters,
//! its precision against a numerical Jacobian of the estimates and against Monte Carlo runs,
//! and its errors.
#![allow(clippy::needless_range_loop)]

use procrustes::nalgebra::{Matrix3, SMatrix, Vector3};
use procrustes::rotation::CardanAngles;
use procrustes::{
    adjust, fit, transform_point, transform_points, AdjustOptions, Centre, Cov3, Error, FitOptions,
    Frame, Locks, Similarity,
};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

type Mat7 = SMatrix<f64, 7, 7>;

fn m3(c: &Cov3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| c[i][j])
}

fn c3(m: &Matrix3<f64>) -> Cov3 {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

fn iso(s: f64) -> Cov3 {
    c3(&Matrix3::from_diagonal_element(s * s))
}

/// Common points over a hall of about 12 m × 8 m × 3 m, in metres, in B.
fn hall(n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let t = i as f64;
            [
                6.0 * (t * 0.9 + 0.3).sin() + 1.0,
                4.0 * (t * 1.7).cos() - 2.0,
                1.5 * (t * 0.4).sin() + 0.1 * t,
            ]
        })
        .collect()
}

fn truth() -> Similarity {
    let r = CardanAngles {
        x: 0.02,
        y: -0.015,
        z: 63.0,
    };
    Similarity::new(1.0 + 8e-6, r.to_matrix(), [12.5, -3.25, 0.75])
}

/// A tracker's covariance of a point at `p` seen from a station at `s`: σ along the line of
/// sight 10 µm + 1 ppm, across it 2.5 µrad of the distance (plus 5 µm for the target).
fn tracker(p: &Vector3<f64>, s: &Vector3<f64>) -> Matrix3<f64> {
    let d = p - s;
    let u = d / d.norm();
    let along = 10e-6 + 1e-6 * d.norm();
    let across = 5e-6 + 2.5e-6 * d.norm();
    u * u.transpose() * (along * along)
        + (Matrix3::identity() - u * u.transpose()) * (across * across)
}

/// Exact positions in B and A, and tracker covariances in both frames (A's station seen in A,
/// B's in B).
struct Scene {
    b: Vec<[f64; 3]>,
    a: Vec<[f64; 3]>,
    cov_a: Vec<Cov3>,
    cov_b: Vec<Cov3>,
}

fn scene(n: usize, t: &Similarity) -> Scene {
    let b = hall(n);
    let a: Vec<[f64; 3]> = b.iter().map(|&p| t.apply(p)).collect();
    let (sa, sb) = (Vector3::new(-1.0, 3.0, 1.2), Vector3::new(4.0, 2.0, 0.8));
    let cov_a = a
        .iter()
        .map(|p| c3(&tracker(&Vector3::from(*p), &sa)))
        .collect();
    let cov_b = b
        .iter()
        .map(|p| c3(&tracker(&Vector3::from(*p), &sb)))
        .collect();
    Scene { b, a, cov_a, cov_b }
}

fn draw(rng: &mut StdRng, c: &Cov3) -> Vector3<f64> {
    let l = m3(c).cholesky().unwrap().l();
    let z = Vector3::from_fn(|_, _| StandardNormal.sample(rng));
    l * z
}

fn noisy(s: &Scene, rng: &mut StdRng) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let a =
        s.a.iter()
            .zip(&s.cov_a)
            .map(|(p, c)| (Vector3::from(*p) + draw(rng, c)).into())
            .collect();
    let b =
        s.b.iter()
            .zip(&s.cov_b)
            .map(|(p, c)| (Vector3::from(*p) + draw(rng, c)).into())
            .collect();
    (a, b)
}

fn options<'a>(s: &'a Scene, locks: Locks, centre: Centre) -> AdjustOptions<'a> {
    AdjustOptions {
        cov_a: Some(&s.cov_a),
        cov_b: Some(&s.cov_b),
        locks,
        centre,
        ..Default::default()
    }
}

/// `Ω(x)` from its definition, for the gradient check.
fn omega_at(
    x: &[f64; 7],
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    s: &Scene,
    c_b: [f64; 3],
    c_a: [f64; 3],
) -> f64 {
    let r = CardanAngles {
        x: x[3],
        y: x[4],
        z: x[5],
    }
    .to_matrix();
    let sr = r * x[6];
    let t = Vector3::new(x[0], x[1], x[2]);
    (0..a.len())
        .map(|i| {
            let e = sr * (Vector3::from(b[i]) - Vector3::from(c_b)) + Vector3::from(c_a) + t
                - Vector3::from(a[i]);
            let c = m3(&s.cov_a[i]) + sr * m3(&s.cov_b[i]) * sr.transpose();
            (e.transpose() * c.try_inverse().unwrap() * e)[(0, 0)]
        })
        .sum()
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    got.iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / w.abs().max(1.0))
        .fold(0.0, f64::max)
}

#[test]
fn exact_b_and_equal_isotropic_a_is_the_closed_form() {
    let s = scene(9, &truth());
    let mut rng = StdRng::seed_from_u64(1);
    let (a, _) = noisy(&s, &mut rng);
    let b = &s.b;
    let cov = vec![iso(3e-5); 9];
    let f = fit(&a, b, &FitOptions::default()).unwrap();
    for opts in [
        AdjustOptions {
            cov_a: Some(&cov),
            ..Default::default()
        },
        AdjustOptions::default(), // unit covariance in A
    ] {
        let adj = adjust(&a, b, &opts).unwrap();
        let (ft, at) = (&f.transform, &adj.transform);
        let size = 20.0; // the coordinates' magnitude, m
        assert!((at.scale - ft.scale).abs() <= 1e-12 * ft.scale);
        assert!((at.rotation - ft.rotation).amax() <= 1e-12);
        assert!((at.translation - ft.translation).amax() <= 1e-12 * size);
        let e = ft.cardan_angles();
        assert!(max_rel(&adj.parameters[3..6], &[e.x, e.y, e.z]) <= 1e-12);
        for (ra, rf) in adj.residuals.iter().zip(&f.residuals) {
            assert!(max_rel(ra, rf) <= 1e-12 * size, "{ra:?} {rf:?}");
        }
        // Same σ of the parameters as the closed form's, once scaled by σ̂0².
        let v = adj.sigma0().powi(2);
        for k in 0..3 {
            let sd = (v * adj.cofactor[k][k]).sqrt();
            assert!(
                (sd / f.uncertainty.translation[k] - 1.0).abs() < 1e-8,
                "t{k}"
            );
        }
        let sd_ppm = (v * adj.cofactor[6][6]).sqrt() * 1e6;
        assert!((sd_ppm / f.uncertainty.scale_ppm.unwrap() - 1.0).abs() < 1e-8);
        assert_eq!(adj.redundancy, f.redundancy);
        assert!((adj.sigma0() * opts.cov_a.map_or(1.0, |_| 3e-5) / f.sigma0 - 1.0).abs() < 1e-9);
        assert!(adj.iterations <= 2, "{}", adj.iterations);
        println!(
            "closed-form reduction: |ΔS|/S {:.1e}, |ΔR| {:.1e}, |ΔT|/L {:.1e}, {} iterations",
            (at.scale - ft.scale).abs() / ft.scale,
            (at.rotation - ft.rotation).amax(),
            (at.translation - ft.translation).amax() / size,
            adj.iterations
        );
    }
}

#[test]
fn errors_in_both_frames_raise_the_scale_by_sigma_b_squared_omega_over_spread() {
    // Isotropic 1 mm in A, 2 mm in B over a few metres: a shift of about 3σ_B²/ρ², 0.2 ppm.
    let (sa, sb) = (1e-3, 2e-3);
    let t = truth();
    let b0 = hall(12);
    let mut rng = StdRng::seed_from_u64(2);
    let mut g = |s: f64| {
        Vector3::from_fn(|_, _| {
            let z: f64 = StandardNormal.sample(&mut rng);
            s * z
        })
    };
    let a: Vec<[f64; 3]> = b0
        .iter()
        .map(|&p| (Vector3::from(t.apply(p)) + g(sa)).into())
        .collect();
    let b: Vec<[f64; 3]> = b0
        .iter()
        .map(|&p| (Vector3::from(p) + g(sb)).into())
        .collect();
    let (ca, cb) = (vec![iso(sa); 12], vec![iso(sb); 12]);
    let adj = adjust(
        &a,
        &b,
        &AdjustOptions {
            cov_a: Some(&ca),
            cov_b: Some(&cb),
            ..Default::default()
        },
    )
    .unwrap();
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let mean = b.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / 12.0;
    let tr_b: f64 = b
        .iter()
        .map(|p| (Vector3::from(*p) - mean).norm_squared())
        .sum();
    let s0 = f.transform.scale;
    let want = s0 / (1.0 - sb * sb * adj.omega / tr_b);
    assert!(
        (adj.transform.scale - want).abs() < 1e-14,
        "{} {want}",
        adj.transform.scale
    );
    let shift = adj.transform.scale / s0 - 1.0;
    let expected = sb * sb * adj.redundancy as f64 / tr_b;
    assert!(
        shift > 0.0 && shift > 0.3 * expected && shift < 3.0 * expected,
        "{shift} {expected}"
    );
    assert!(shift > 1e-7, "{shift}"); // far above the convergence floor
    println!(
        "scale shift {shift:.4e} (σ_B²·r/tr_B = {expected:.4e}); identity S·(1 − σ_B²Ω/tr_B) = S₀ to {:.1e}",
        (adj.transform.scale - want).abs()
    );
    // R is the closed form's; T follows from the centroids with the new scale.
    assert!((adj.transform.rotation - f.transform.rotation).amax() < 1e-13);
    let ma = a.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / 12.0;
    let tt = ma - adj.transform.rotation * mean * adj.transform.scale;
    assert!((adj.transform.translation - tt).amax() < 1e-12);
}

/// 2-D rigid/similarity fit in XY plus heights, for isotropic equal weights, written from the
/// derivation: εZ = atan2(F_yx − F_xy, F_xx + F_yy); S pooled over all three axes, or held.
fn levelled_reference(a: &[[f64; 3]], b: &[[f64; 3]], scale: Option<f64>) -> [f64; 7] {
    let n = a.len() as f64;
    let ma: Vector3<f64> = a.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / n;
    let mb: Vector3<f64> = b.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / n;
    let (mut sxx, mut sxy, mut syx, mut syy, mut szz, mut bb) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        let (u, v) = (Vector3::from(*p) - ma, Vector3::from(*q) - mb);
        sxx += u.x * v.x;
        sxy += u.x * v.y;
        syx += u.y * v.x;
        syy += u.y * v.y;
        szz += u.z * v.z;
        bb += v.norm_squared();
    }
    let theta = (syx - sxy).atan2(sxx + syy);
    let s = scale.unwrap_or(((sxx + syy) * theta.cos() + (syx - sxy) * theta.sin() + szz) / bb);
    let (sn, cs) = theta.sin_cos();
    let t = [
        ma.x - s * (cs * mb.x - sn * mb.y),
        ma.y - s * (sn * mb.x + cs * mb.y),
        ma.z - s * mb.z,
    ];
    [t[0], t[1], t[2], 0.0, 0.0, theta.to_degrees(), s]
}

#[test]
fn levelled_is_a_2d_fit_in_xy_plus_a_height_shift() {
    let s = scene(10, &truth());
    let mut rng = StdRng::seed_from_u64(3);
    let (a, _) = noisy(&s, &mut rng);
    let cov = vec![iso(2e-5); 10];
    for scale in [Some(1.0), None] {
        let mut locks = Locks::levelled();
        if scale.is_some() {
            locks = locks.hold(6);
        }
        let adj = adjust(
            &a,
            &s.b,
            &AdjustOptions {
                cov_a: Some(&cov),
                locks,
                ..Default::default()
            },
        )
        .unwrap();
        let want = levelled_reference(&a, &s.b, scale);
        assert_eq!(adj.parameters[3], 0.0);
        assert_eq!(adj.parameters[4], 0.0);
        assert!(
            max_rel(&adj.parameters, &want) < 1e-12 * 20.0,
            "{:?} {want:?}",
            adj.parameters
        );
        let free = if scale.is_some() { 4 } else { 5 };
        assert_eq!(adj.redundancy, 30 - free);
        // The true tilt of 0.02° shows in the residuals: the locks were not fitted and filtered.
        assert!(adj.sigma0() > 3.0, "{}", adj.sigma0());
    }
}

#[test]
fn the_minimum_is_rigorous_the_gradient_of_omega_vanishes() {
    let t = truth();
    let s = scene(8, &t);
    let mut rng = StdRng::seed_from_u64(4);
    let (a, b) = noisy(&s, &mut rng);
    for (locks, centre) in [
        (Locks::default(), Centre::Origin),
        (Locks::levelled(), Centre::Centroid),
        (Locks::default().hold(6).with(5, 63.0), Centre::Point(2)),
    ] {
        let adj = adjust(&a, &b, &options(&s, locks, centre)).unwrap();
        let x = adj.parameters;
        let (cb, ca) = (adj.centre_b, adj.centre_a);
        let omega = omega_at(&x, &a, &b, &s, cb, ca);
        assert!(
            (omega - adj.omega).abs() < 1e-9 * omega,
            "{omega} {}",
            adj.omega
        );
        let q = Mat7::from_fn(|i, j| adj.cofactor[i][j]);
        for k in (0..7).filter(|&k| adj.free[k]) {
            // A step of 10⁻³ σ: central differences of Ω, against its curvature 2/Q_kk.
            let h = 1e-3 * q[(k, k)].sqrt();
            let mut xp = x;
            let mut xm = x;
            xp[k] += h;
            xm[k] -= h;
            let (op, om) = (
                omega_at(&xp, &a, &b, &s, cb, ca),
                omega_at(&xm, &a, &b, &s, cb, ca),
            );
            // Gradient in units of σ_k: a shift of |g|·σ/2 of the minimum.
            let grad = (op - om) / (2.0 * h) * q[(k, k)].sqrt();
            assert!(
                grad.abs() < 1e-5,
                "{locks:?} {centre:?} parameter {k}: {grad}"
            );
        }
    }
}

/// `∂x̂/∂l` by central differences of whole adjustments, propagated with the given covariances.
fn propagated(a: &[[f64; 3]], b: &[[f64; 3]], s: &Scene, locks: Locks) -> Mat7 {
    let mut cov = Mat7::zeros();
    let n = a.len();
    for frame in 0..2 {
        for i in 0..n {
            let c = m3(if frame == 0 { &s.cov_a[i] } else { &s.cov_b[i] });
            let mut g = SMatrix::<f64, 7, 3>::zeros();
            for axis in 0..3 {
                let h = c[(axis, axis)].sqrt();
                let run = |d: f64| {
                    let (mut a2, mut b2) = (a.to_vec(), b.to_vec());
                    if frame == 0 {
                        a2[i][axis] += d;
                    } else {
                        b2[i][axis] += d;
                    }
                    adjust(&a2, &b2, &options(s, locks, Centre::Origin))
                        .unwrap()
                        .parameters
                };
                let (p, m) = (run(h), run(-h));
                for k in 0..7 {
                    g[(k, axis)] = (p[k] - m[k]) / (2.0 * h);
                }
            }
            cov += g * c * g.transpose();
        }
    }
    cov
}

#[test]
fn cofactor_matches_a_numerical_jacobian_of_the_estimates() {
    // At exact data Q_xx is the first-order covariance exactly; at noisy data the estimator's
    // derivative also moves with the residuals, by O(σ/spread).
    let s = scene(8, &truth());
    let mut rng = StdRng::seed_from_u64(5);
    let (a, b) = noisy(&s, &mut rng);
    for (a, b, tol) in [(&s.a, &s.b, 1e-8), (&a, &b, 1e-4)] {
        for locks in [
            Locks::default(),
            Locks::default().with(3, 0.02).with(6, 1.0 + 8e-6),
        ] {
            let adj = adjust(a, b, &options(&s, locks, Centre::Origin)).unwrap();
            let want = propagated(a, b, &s, locks);
            let mut worst = 0.0_f64;
            for i in 0..7 {
                for j in 0..7 {
                    let scale = (want[(i, i)] * want[(j, j)]).sqrt();
                    if scale == 0.0 {
                        assert_eq!(adj.cofactor[i][j], 0.0);
                        continue;
                    }
                    worst = worst.max((adj.cofactor[i][j] - want[(i, j)]).abs() / scale);
                }
            }
            println!("{locks:?}: worst |ΔQ| / σσ = {worst:.2e}");
            assert!(worst < tol, "{locks:?}: {worst:.2e}");
        }
    }
}

#[test]
fn monte_carlo_sigmas_match_the_cofactor_within_5_percent() {
    const TRIALS: usize = 2000;
    for (locks, t) in [
        (Locks::default(), truth()),
        (
            Locks::levelled(),
            Similarity::new(
                1.0 - 5e-6,
                CardanAngles {
                    x: 0.0,
                    y: 0.0,
                    z: -140.0,
                }
                .to_matrix(),
                [-3.0, 7.0, 0.2],
            ),
        ),
    ] {
        let s = scene(10, &t);
        let exact = adjust(&s.a, &s.b, &options(&s, locks, Centre::Origin)).unwrap();
        let new_b = [2.0, -1.0, 4.0];
        let new_cov = c3(&tracker(
            &Vector3::from(new_b),
            &Vector3::new(4.0, 2.0, 0.8),
        ));
        let (_, predicted_cov) = transform_point(&exact, new_b, &new_cov, 1.0);
        let mut rng = StdRng::seed_from_u64(6);
        let mut sum = [0.0; 7];
        let mut sq = [0.0; 7];
        let mut pred_sq = Matrix3::zeros();
        let mut omega = 0.0;
        for _ in 0..TRIALS {
            let (a, b) = noisy(&s, &mut rng);
            let adj = adjust(&a, &b, &options(&s, locks, Centre::Origin)).unwrap();
            for k in 0..7 {
                let d = adj.parameters[k] - exact.parameters[k];
                sum[k] += d;
                sq[k] += d * d;
            }
            // A new point measured in B, carried into A, against its true position in A.
            let nb = Vector3::from(new_b) + draw(&mut rng, &new_cov);
            let e = Vector3::from(adj.transform.apply(nb.into())) - Vector3::from(t.apply(new_b));
            pred_sq += e * e.transpose();
            omega += adj.omega;
        }
        let n = TRIALS as f64;
        for k in 0..7 {
            let want = exact.cofactor[k][k].sqrt();
            if !exact.free[k] {
                assert_eq!((sq[k], want), (0.0, 0.0), "held parameter {k} moved");
                continue;
            }
            let got = (sq[k] / n).sqrt();
            let ratio = got / want;
            println!("{locks:?} parameter {k}: Monte Carlo σ / cofactor σ = {ratio:.4}");
            assert!((ratio - 1.0).abs() < 0.05, "parameter {k}: {ratio}");
            assert!(
                (sum[k] / n).abs() < 4.0 * want / n.sqrt(),
                "parameter {k} is biased"
            );
        }
        let pred = pred_sq / n;
        for k in 0..3 {
            let ratio = (pred[(k, k)] / predicted_cov[k][k]).sqrt();
            println!("{locks:?} new point axis {k}: Monte Carlo σ / propagated σ = {ratio:.4}");
            assert!((ratio - 1.0).abs() < 0.05, "new point axis {k}: {ratio}");
        }
        let mean_omega = omega / n;
        println!(
            "{locks:?} mean Ω / r = {:.4}",
            mean_omega / exact.redundancy as f64
        );
        assert!((mean_omega / exact.redundancy as f64 - 1.0).abs() < 0.05);
    }
}

#[test]
fn held_angles_and_a_held_centre_point_are_exact() {
    let s = scene(9, &truth());
    let mut rng = StdRng::seed_from_u64(7);
    let (a, b) = noisy(&s, &mut rng);
    let locks = Locks::levelled().with(5, 62.987654321).with(6, 1.000003);
    let adj = adjust(&a, &b, &options(&s, locks, Centre::Origin)).unwrap();
    assert_eq!(&adj.parameters[3..], &[0.0, 0.0, 62.987654321, 1.000003]);
    assert_eq!(adj.free, [true, true, true, false, false, false, false]);
    assert_eq!(adj.transform.scale, 1.000003);
    let e = adj.transform.cardan_angles();
    assert!(e.x.abs() < 1e-15 && e.y.abs() < 1e-15 && (e.z - 62.987654321).abs() < 1e-12);
    for row in &adj.cofactor[3..] {
        assert!(row.iter().all(|&q| q == 0.0));
    }
    // Holding t = 0 about point 4 puts that point exactly onto its A coordinates.
    let locks = Locks::default().hold(0).hold(1).hold(2);
    let adj = adjust(&a, &b, &options(&s, locks, Centre::Point(3))).unwrap();
    let moved = adj.transform.apply(b[3]);
    for k in 0..3 {
        assert!(
            (moved[k] - a[3][k]).abs() < 1e-12 * 20.0,
            "{moved:?} {:?}",
            a[3]
        );
    }
    assert_eq!(adj.redundancy, 27 - 4);
}

#[test]
fn centre_changes_t_but_not_the_transform_or_its_precision() {
    let s = scene(9, &truth());
    let mut rng = StdRng::seed_from_u64(8);
    let (a, b) = noisy(&s, &mut rng);
    let o = adjust(&a, &b, &options(&s, Locks::default(), Centre::Origin)).unwrap();
    let c = adjust(&a, &b, &options(&s, Locks::default(), Centre::Centroid)).unwrap();
    assert!((o.transform.translation - c.transform.translation).amax() < 1e-12 * 20.0);
    assert!((o.transform.rotation - c.transform.rotation).amax() < 1e-14);
    assert!((o.transform.scale - c.transform.scale).abs() < 1e-14);
    for i in 3..7 {
        for j in 3..7 {
            let d = (o.cofactor[i][j] - c.cofactor[i][j]).abs();
            assert!(d < 1e-9 * (o.cofactor[i][i] * o.cofactor[j][j]).sqrt());
        }
    }
    // The translation is far better known at the centroid than at the origin.
    assert!(c.cofactor[0][0] < o.cofactor[0][0]);
    let p = [3.0, 3.0, 3.0];
    let cov = iso(1e-5);
    let (po, co) = transform_point(&o, p, &cov, 1.0);
    let (pc, cc) = transform_point(&c, p, &cov, 1.0);
    for i in 0..3 {
        assert!((po[i] - pc[i]).abs() < 1e-12 * 20.0);
        for j in 0..3 {
            assert!((co[i][j] - cc[i][j]).abs() < 1e-8 * co[i][i].max(co[j][j]));
        }
    }
}

#[test]
fn residual_cofactors_weights_and_redundancy_numbers() {
    let s = scene(9, &truth());
    let mut rng = StdRng::seed_from_u64(9);
    let (a, b) = noisy(&s, &mut rng);
    let in_fit = [true, true, false, true, true, true, true, false, true];
    let opts = AdjustOptions {
        in_fit: Some(&in_fit),
        ..options(&s, Locks::levelled(), Centre::Centroid)
    };
    let adj = adjust(&a, &b, &opts).unwrap();
    assert_eq!(adj.redundancy, 3 * 7 - 5);
    let total: f64 = adj.redundancy_numbers.iter().flatten().sum();
    assert!((total - adj.redundancy as f64).abs() < 1e-9, "{total}");
    let r = adj.transform.rotation * adj.transform.scale;
    for i in 0..9 {
        let c = m3(&s.cov_a[i]) + r * m3(&s.cov_b[i]) * r.transpose();
        assert!((m3(&adj.weights[i]) * c - Matrix3::identity()).amax() < 1e-9);
        let q = m3(&adj.residual_cofactors[i]);
        assert!((q - q.transpose()).amax() <= 1e-12 * q.amax());
        if in_fit[i] {
            assert!(adj.redundancy_numbers[i]
                .iter()
                .all(|&z| z > 0.0 && z < 1.0));
            assert!((q - c).amax() < c.amax()); // the fit takes up part of C
        } else {
            assert_eq!(adj.redundancy_numbers[i], [0.0; 3]);
            // A point out of the fit is predicted: its cofactor is C_A plus the carried B point's.
            let (p, pc) = transform_point(&adj, b[i], &s.cov_b[i], 1.0);
            let want = m3(&s.cov_a[i]) + m3(&pc);
            assert!((q - want).amax() < 1e-12 * want.amax());
            let e = Vector3::from(p) - Vector3::from(a[i]);
            assert!((e - Vector3::from(adj.residuals[i])).amax() < 1e-12 * 20.0);
        }
    }
    let rho = adj.correlation();
    for k in 0..7 {
        assert_eq!(rho[k][k], if adj.free[k] { 1.0 } else { 0.0 });
    }
}

#[test]
fn two_points_suffice_for_a_levelled_tracker_and_one_for_a_shift() {
    let s = scene(
        2,
        &Similarity::new(
            1.0,
            CardanAngles {
                x: 0.0,
                y: 0.0,
                z: 30.0,
            }
            .to_matrix(),
            [1.0, 2.0, 3.0],
        ),
    );
    let adj = adjust(&s.a, &s.b, &options(&s, Locks::levelled(), Centre::Origin)).unwrap();
    assert_eq!(adj.redundancy, 1);
    assert!((adj.parameters[5] - 30.0).abs() < 1e-9);
    let all_but_t = Locks::levelled().with(5, 30.0).hold(6);
    let one = AdjustOptions {
        cov_a: Some(&s.cov_a[..1]),
        cov_b: Some(&s.cov_b[..1]),
        locks: all_but_t,
        ..Default::default()
    };
    assert_eq!(
        adjust(&s.a[..1], &s.b[..1], &one).unwrap_err(),
        Error::NoRedundancy { points: 1, free: 3 }
    );
    let adj = adjust(&s.a, &s.b, &options(&s, all_but_t, Centre::Origin)).unwrap();
    assert_eq!(adj.redundancy, 3);
    assert!(max_rel(&adj.parameters[..3], &[1.0, 2.0, 3.0]) < 1e-9);
}

#[test]
fn bad_input_is_an_error_naming_the_point() {
    let s = scene(5, &truth());
    let (a, b) = (&s.a, &s.b);
    let zero = vec![[[0.0; 3]; 3]; 5];
    let mut ca = s.cov_a.clone();
    ca[2] = zero[2];
    let exact_both = AdjustOptions {
        cov_a: Some(&ca),
        cov_b: Some(&zero),
        ..Default::default()
    };
    assert_eq!(
        adjust(a, b, &exact_both).unwrap_err(),
        Error::SingularCovariance { point: 2 }
    );
    // Out of the fit, an exact point is only predicted.
    let in_fit = [true, true, false, true, true];
    let adj = adjust(
        a,
        b,
        &AdjustOptions {
            in_fit: Some(&in_fit),
            ..exact_both
        },
    )
    .unwrap();
    assert_eq!(adj.weights[2], [[0.0; 3]; 3]);
    let mut neg = s.cov_b.clone();
    neg[4][1][1] = -1e-10;
    assert!(matches!(
        adjust(
            a,
            b,
            &AdjustOptions {
                cov_b: Some(&neg),
                ..options(&s, Locks::default(), Centre::Origin)
            }
        ),
        Err(Error::NegativeCovariance {
            frame: Frame::B,
            point: 4,
            ..
        })
    ));
    assert_eq!(
        adjust(
            a,
            b,
            &AdjustOptions {
                cov_b: Some(&neg[..3]),
                ..Default::default()
            }
        )
        .unwrap_err(),
        Error::CovarianceCountMismatch {
            frame: Frame::B,
            covariances: 3,
            points: 5
        }
    );
    assert_eq!(
        adjust(
            a,
            b,
            &AdjustOptions {
                in_fit: Some(&in_fit[..2]),
                ..Default::default()
            }
        )
        .unwrap_err(),
        Error::InFitCountMismatch {
            flags: 2,
            points: 5
        }
    );
    assert_eq!(
        adjust(
            a,
            b,
            &AdjustOptions {
                locks: Locks::default().with(6, 0.0),
                ..Default::default()
            }
        )
        .unwrap_err(),
        Error::InvalidLock {
            parameter: "S",
            value: 0.0
        }
    );
    assert!(matches!(
        adjust(
            a,
            b,
            &AdjustOptions {
                locks: Locks::default().with(4, f64::NAN),
                ..Default::default()
            }
        ),
        Err(Error::InvalidLock {
            parameter: "εY",
            ..
        })
    ));
    assert_eq!(
        adjust(
            a,
            b,
            &AdjustOptions {
                centre: Centre::Point(5),
                ..Default::default()
            }
        )
        .unwrap_err(),
        Error::CentreOutOfRange {
            point: 5,
            points: 5
        }
    );
    let none = [false; 5];
    assert_eq!(
        adjust(
            a,
            b,
            &AdjustOptions {
                in_fit: Some(&none),
                ..Default::default()
            }
        )
        .unwrap_err(),
        Error::AllWeightsZero
    );
    assert!(matches!(
        adjust(
            a,
            b,
            &AdjustOptions {
                max_iterations: 0,
                ..options(&s, Locks::default(), Centre::Origin)
            }
        ),
        Err(Error::NotConverged { iterations: 0, .. })
    ));
    let e = adjust(a, b, &exact_both).unwrap_err().to_string();
    assert!(e.starts_with("point 3 is exact in both frames"), "{e}");
}

#[test]
fn a_levelled_lock_far_from_the_data_still_converges() {
    // B tilted 2° against A: the held εX = εY = 0 leave large residuals, but the iterations
    // converge to the constrained minimum, its gradient zero in the free parameters.
    let t = Similarity::new(
        1.0,
        CardanAngles {
            x: 2.0,
            y: -1.0,
            z: 10.0,
        }
        .to_matrix(),
        [0.0; 3],
    );
    let s = scene(7, &t);
    let adj = adjust(
        &s.a,
        &s.b,
        &options(&s, Locks::levelled(), Centre::Centroid),
    )
    .unwrap();
    println!(
        "2° off the levelled lock: {} iterations, σ̂0 {:.0}",
        adj.iterations,
        adj.sigma0()
    );
    assert!(adj.iterations < 20, "{}", adj.iterations);
    assert_eq!((adj.parameters[3], adj.parameters[4]), (0.0, 0.0));
    let x = adj.parameters;
    for k in [0, 1, 2, 5, 6] {
        let h = 1e-3 * adj.cofactor[k][k].sqrt();
        let (mut p, mut m) = (x, x);
        p[k] += h;
        m[k] -= h;
        let g = (omega_at(&p, &s.a, &s.b, &s, adj.centre_b, adj.centre_a)
            - omega_at(&m, &s.a, &s.b, &s, adj.centre_b, adj.centre_a))
            / (2.0 * h);
        assert!(
            g.abs() * adj.cofactor[k][k].sqrt() < 1e-4 * adj.omega,
            "{k}: {g}"
        );
    }
}

#[test]
fn transform_points_checks_its_input() {
    let s = scene(6, &truth());
    let adj = adjust(&s.a, &s.b, &options(&s, Locks::default(), Centre::Origin)).unwrap();
    let pts = [[1.0, 2.0, 3.0], [0.0, 0.0, 0.0]];
    let covs = [iso(1e-5), iso(0.0)];
    let out = transform_points(&adj, &pts, Some(&covs), 1.0).unwrap();
    assert_eq!(out[0], transform_point(&adj, pts[0], &covs[0], 1.0));
    let exact = transform_points(&adj, &pts, None, 0.0).unwrap();
    assert_eq!(exact[1].1, [[0.0; 3]; 3]);
    assert_eq!(
        transform_points(&adj, &pts, None, -1.0).unwrap_err(),
        Error::InvalidVarianceFactor { factor: -1.0 }
    );
    assert!(matches!(
        transform_points(&adj, &[[0.0, f64::NAN, 0.0]], None, 1.0),
        Err(Error::NonFinite {
            frame: Frame::B,
            point: 0,
            ..
        })
    ));
    assert!(matches!(
        transform_points(&adj, &pts, Some(&covs[..1]), 1.0),
        Err(Error::CovarianceCountMismatch { .. })
    ));
}

#[test]
fn every_subset_of_held_parameters_is_solved_exactly() {
    // Each of the 128 subsets held near (not at) the truth, about 10 µm off at the points: held
    // values kept bit for bit, the redundancy counts the free ones, and Ω is stationary in
    // every free parameter.
    let t = truth();
    let s = scene(8, &t);
    let mut rng = StdRng::seed_from_u64(10);
    let (a, b) = noisy(&s, &mut rng);
    let e = t.cardan_angles();
    let near = [
        12.5 + 1e-5,
        -3.25,
        0.75 - 2e-5,
        e.x + 1e-4,
        e.y,
        e.z - 1e-4,
        t.scale + 2e-6,
    ];
    for mask in 0..128u32 {
        let mut locks = Locks::default();
        for k in 0..7 {
            if mask & (1 << k) != 0 {
                locks = locks.with(k, near[k]);
            }
        }
        let adj = adjust(&a, &b, &options(&s, locks, Centre::Origin))
            .unwrap_or_else(|e| panic!("{locks:?}: {e}"));
        let free = (0..7).filter(|&k| mask & (1 << k) == 0).count();
        assert_eq!(adj.redundancy, 24 - free);
        for k in 0..7 {
            if let Some(v) = locks.0[k] {
                assert_eq!(adj.parameters[k], v);
                assert!(adj.cofactor[k].iter().all(|&q| q == 0.0));
            } else {
                let sd = adj.cofactor[k][k].sqrt();
                let h = 1e-3 * sd;
                let (mut p, mut m) = (adj.parameters, adj.parameters);
                p[k] += h;
                m[k] -= h;
                let g = (omega_at(&p, &a, &b, &s, adj.centre_b, adj.centre_a)
                    - omega_at(&m, &a, &b, &s, adj.centre_b, adj.centre_a))
                    / (2.0 * h);
                assert!(
                    (g * sd).abs() < 1e-5 * adj.omega.max(1.0),
                    "{locks:?} {k}: {g}"
                );
            }
        }
    }
}

#[test]
fn geocentric_offsets_keep_the_solution_and_its_precision() {
    // The same station move 6 400 km from the origin, in both frames: t = T is then almost
    // perfectly correlated with the rotation (1 − 10⁻¹²), but R, S, their cofactors and the
    // redundancy numbers must not change.
    let s = scene(9, &truth());
    let mut rng = StdRng::seed_from_u64(11);
    let (a, b) = noisy(&s, &mut rng);
    let near = adjust(&a, &b, &options(&s, Locks::default(), Centre::Centroid)).unwrap();
    let (oa, ob) = ([4.1e6, 0.9e6, 4.8e6], [4.2e6, 0.8e6, 4.7e6]);
    let shift = |p: &[[f64; 3]], o: [f64; 3]| -> Vec<[f64; 3]> {
        p.iter()
            .map(|q| [q[0] + o[0], q[1] + o[1], q[2] + o[2]])
            .collect()
    };
    let (fa, fb) = (shift(&a, oa), shift(&b, ob));
    let far = adjust(&fa, &fb, &options(&s, Locks::default(), Centre::Origin)).unwrap();
    println!(
        "geocentric: {} iterations, |ΔR| {:.1e}, |ΔS| {:.1e}",
        far.iterations,
        (far.transform.rotation - near.transform.rotation).amax(),
        (far.transform.scale - near.transform.scale).abs()
    );
    // The input itself is rounded to 2⁻³¹ m ≈ 5·10⁻¹⁰ m at 6 400 km, over a 10 m spread.
    assert!((far.transform.rotation - near.transform.rotation).amax() < 1e-9);
    assert!((far.transform.scale - near.transform.scale).abs() < 1e-9);
    let mut worst = 0.0_f64;
    for i in 3..7 {
        for j in 3..7 {
            let scale = (near.cofactor[i][i] * near.cofactor[j][j]).sqrt();
            worst = worst.max((far.cofactor[i][j] - near.cofactor[i][j]).abs() / scale);
        }
    }
    println!("geocentric: worst |ΔQ| of angles and scale / σσ = {worst:.1e}");
    assert!(worst < 1e-8, "{worst}");
    // A new point carried into A has the same covariance.
    let cov = iso(1e-5);
    let (_, cf) = transform_point(&far, shift(&[[2.0, 1.0, 0.5]], ob)[0], &cov, 1.0);
    let (_, cn) = transform_point(&near, [2.0, 1.0, 0.5], &cov, 1.0);
    assert!((m3(&cf) - m3(&cn)).amax() < 1e-8 * m3(&cn).amax());
    // The residual cofactors, and so every test statistic, are formed free of the lever.
    for i in 0..9 {
        for k in 0..3 {
            let (f, n) = (far.redundancy_numbers[i][k], near.redundancy_numbers[i][k]);
            assert!((f - n).abs() < 1e-8, "point {i}: {f} {n}");
        }
    }
    let moved = far.transform.apply(fb[4]);
    let e = [
        moved[0] - fa[4][0],
        moved[1] - fa[4][1],
        moved[2] - fa[4][2],
    ];
    assert!(
        max_rel(&e, &near.residuals[4]) < 1e-8,
        "{e:?} {:?}",
        near.residuals[4]
    );
}

#[test]
fn a_frame_turned_90_degrees_about_y_converges() {
    // At εY = 90° the Cardan angles are at gimbal lock: the steps turn R about A's axes instead,
    // so the iterations converge and R keeps its digits.
    let t = Similarity::new(
        1.0,
        CardanAngles {
            x: 10.0,
            y: 90.0,
            z: 20.0,
        }
        .to_matrix(),
        [1.0, 2.0, 3.0],
    );
    let s = scene(8, &t);
    let mut rng = StdRng::seed_from_u64(12);
    let (a, b) = noisy(&s, &mut rng);
    let cov = vec![iso(2e-5); 8];
    let f = fit(&a, &s.b, &FitOptions::default()).unwrap();
    let adj = adjust(
        &a,
        &s.b,
        &AdjustOptions {
            cov_a: Some(&cov),
            ..Default::default()
        },
    )
    .unwrap();
    assert!((adj.transform.rotation - f.transform.rotation).amax() < 1e-12);
    assert!(adj.iterations <= 2, "{}", adj.iterations);
    let both = adjust(&a, &b, &options(&s, Locks::default(), Centre::Centroid)).unwrap();
    assert!(both.iterations <= 4, "{}", both.iterations);
    assert!((both.transform.rotation - t.rotation).amax() < 1e-4);
    assert!(both.cofactor[4][4].is_finite() && both.cofactor[4][4] > 0.0);
}
