//! The closed-form parameter covariance against a numerical Jacobian and a Monte-Carlo run.
#![allow(clippy::needless_range_loop)]

mod common;

use procrustes::nalgebra::{DMatrix, Vector3};
use procrustes::rotation::CardanAngles;
use procrustes::uncertainty::ARCSEC_PER_RAD;
use procrustes::{fit, Fit, FitOptions, Model, Similarity};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rand_distr::StandardNormal;

/// σ of (T, εX, εY, εZ[, S]) from a central-difference Jacobian of the residuals in the Cardan
/// parameterisation, with T taken about B's first point and propagated back to B's origin.
fn numerical_sigmas(a: &[[f64; 3]], b: &[[f64; 3]], f: &Fit) -> Vec<f64> {
    let t = f.transform;
    let fits_scale = f.model.fits_scale();
    let e = t.cardan_angles();
    let b0 = Vector3::from(b[0]);
    let tp = t.scale * (t.rotation * b0) + t.translation;
    let mut p0 = vec![
        tp.x,
        tp.y,
        tp.z,
        e.x.to_radians(),
        e.y.to_radians(),
        e.z.to_radians(),
    ];
    if fits_scale {
        p0.push(t.scale);
    }
    let unpack = |p: &[f64]| {
        let r = CardanAngles {
            x: p[3].to_degrees(),
            y: p[4].to_degrees(),
            z: p[5].to_degrees(),
        }
        .to_matrix();
        (
            Vector3::new(p[0], p[1], p[2]),
            r,
            if fits_scale { p[6] } else { t.scale },
        )
    };
    let residuals = |p: &[f64]| -> Vec<f64> {
        let (tq, r, s) = unpack(p);
        a.iter()
            .zip(b)
            .flat_map(|(pa, pb)| {
                let e = (r * (Vector3::from(*pb) - b0)) * s + tq - Vector3::from(*pa);
                [e.x, e.y, e.z]
            })
            .collect()
    };
    let origin_t = |p: &[f64]| {
        let (tq, r, s) = unpack(p);
        tq - r * b0 * s
    };
    let m = p0.len();
    let mut jac = DMatrix::zeros(3 * a.len(), m);
    let mut g = DMatrix::zeros(3, m);
    for j in 0..m {
        let h = if j < 3 { 1e-3 } else { 1e-7 };
        let (mut pp, mut pm) = (p0.clone(), p0.clone());
        pp[j] += h;
        pm[j] -= h;
        let (rp, rm) = (residuals(&pp), residuals(&pm));
        for i in 0..rp.len() {
            jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
        }
        let d = (origin_t(&pp) - origin_t(&pm)) / (2.0 * h);
        g.set_column(j, &d);
    }
    let cov = (jac.transpose() * &jac).try_inverse().unwrap() * f.sigma0.powi(2);
    let cov_t = &g * &cov * g.transpose();
    let mut out: Vec<f64> = (0..3).map(|k| cov_t[(k, k)].sqrt()).collect();
    out.extend((3..6).map(|k| cov[(k, k)].sqrt() * ARCSEC_PER_RAD));
    if fits_scale {
        out.push(cov[(6, 6)].sqrt() * 1e6);
    }
    out
}

fn closed_form_sigmas(f: &Fit) -> Vec<f64> {
    let u = &f.uncertainty;
    let mut out = u.translation.to_vec();
    out.extend(u.cardan_arcsec.unwrap());
    out.extend(u.scale_ppm);
    out
}

#[test]
fn closed_form_matches_a_numerical_jacobian_on_the_paper_data() {
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    for model in [Model::Similarity, Model::Rigid, Model::FixedScale(1.00002)] {
        let f = fit(&a, &b, &FitOptions::model(model)).unwrap();
        let (num, closed) = (numerical_sigmas(&a, &b, &f), closed_form_sigmas(&f));
        assert_eq!(num.len(), closed.len());
        for (k, (n, c)) in num.iter().zip(&closed).enumerate() {
            assert!(
                (n / c - 1.0).abs() < 1e-6,
                "{model:?} parameter {k}: numerical {n} closed {c}"
            );
        }
    }
}

/// σ of R's elements and of the quaternion by a second route: numerical derivatives with respect
/// to the Cardan angles, propagated with the Cardan covariance from the numerical Jacobian.
#[test]
fn rotation_matrix_and_quaternion_sigmas_match_a_cardan_propagation() {
    use procrustes::rotation::Quaternion;
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let e0 = f.transform.cardan_angles();
    // The Cardan covariance (radians) from the ω block, ε̇ = E⁻¹·ω.
    let cov_w = f
        .uncertainty
        .covariance
        .fixed_view::<3, 3>(3, 3)
        .into_owned();
    let e_inv = {
        let (sx, cx) = e0.x.to_radians().sin_cos();
        let (sy, cy) = e0.y.to_radians().sin_cos();
        procrustes::nalgebra::Matrix3::new(1.0, 0.0, sy, 0.0, cx, -sx * cy, 0.0, sx, cx * cy)
            .try_inverse()
            .unwrap()
    };
    let cov_e = e_inv * cov_w * e_inv.transpose();
    let h = 1e-7_f64;
    let at = |k: usize, d: f64| {
        let mut e = e0;
        match k {
            0 => e.x += d.to_degrees(),
            1 => e.y += d.to_degrees(),
            _ => e.z += d.to_degrees(),
        }
        let r = e.to_matrix();
        let q = Quaternion::from_matrix(&r);
        (r, [q.w, q.x, q.y, q.z])
    };
    let grads: Vec<_> = (0..3)
        .map(|k| {
            let ((rp, qp), (rm, qm)) = (at(k, h), at(k, -h));
            (
                (rp - rm) / (2.0 * h),
                [0, 1, 2, 3].map(|c| (qp[c] - qm[c]) / (2.0 * h)),
            )
        })
        .collect();
    let sd = |g: [f64; 3]| {
        let g = Vector3::from(g);
        (g.transpose() * cov_e * g)[(0, 0)].sqrt()
    };
    for i in 0..3 {
        for j in 0..3 {
            let want = sd([0, 1, 2].map(|k| grads[k].0[(i, j)]));
            let got = f.uncertainty.rotation_matrix[i][j];
            assert!(
                (got - want).abs() <= 1e-6 * want + 1e-15,
                "σR[{i}][{j}] {got} vs {want}"
            );
        }
    }
    for c in 0..4 {
        let want = sd([0, 1, 2].map(|k| grads[k].1[c]));
        let got = f.uncertainty.quaternion[c];
        assert!(
            (got - want).abs() <= 1e-6 * want + 1e-15,
            "σq[{c}] {got} vs {want}"
        );
    }
}

#[test]
fn paper_sigmas_are_plausible_for_a_tracker() {
    // 9 points spread over ~8 m with σ0 ≈ 20 µm: sub-arcsecond rotations, ppm-level scale.
    let g = common::paper();
    let f = fit(
        &common::points(&g["a"]),
        &common::points(&g["b"]),
        &FitOptions::default(),
    )
    .unwrap();
    let u = &f.uncertainty;
    assert!(f.sigma0 > 0.015 && f.sigma0 < 0.025, "σ0 {}", f.sigma0);
    assert!(
        u.cardan_arcsec
            .unwrap()
            .iter()
            .all(|s| *s > 0.1 && *s < 2.0),
        "{u:?}"
    );
    assert!(
        u.scale_ppm.unwrap() > 0.5 && u.scale_ppm.unwrap() < 5.0,
        "{u:?}"
    );
}

#[test]
fn closed_form_matches_a_monte_carlo_run() {
    let mut rng = StdRng::seed_from_u64(2014);
    let truth = Similarity::new(
        1.0 + 15e-6,
        CardanAngles {
            x: 1.5,
            y: -0.7,
            z: 88.0,
        }
        .to_matrix(),
        [-1405.0, 1205.0, -4.4],
    );
    let b: Vec<[f64; 3]> = (0..10)
        .map(|_| {
            [
                rng.random_range(-4000.0..4000.0),
                rng.random_range(-4000.0..4000.0),
                rng.random_range(-1200.0..0.0),
            ]
        })
        .collect();
    let exact: Vec<[f64; 3]> = b.iter().map(|&p| truth.apply(p)).collect();
    let sigma = 0.02;
    let options = FitOptions {
        diagnostics_limit: 0,
        ..FitOptions::default()
    };
    let trials = 4000;
    let mut params: Vec<Vec<f64>> = Vec::with_capacity(trials);
    let mut predicted = [0.0; 7];
    let mut sigma0_sq = 0.0;
    for _ in 0..trials {
        let a: Vec<[f64; 3]> = exact
            .iter()
            .map(|p| p.map(|c| c + sigma * rng.sample::<f64, _>(StandardNormal)))
            .collect();
        let f = fit(&a, &b, &options).unwrap();
        let e = f.transform.cardan_angles();
        let t = f.transform.translation;
        params.push(vec![
            t.x,
            t.y,
            t.z,
            e.x * 3600.0,
            e.y * 3600.0,
            e.z * 3600.0,
            f.transform.scale_ppm(),
        ]);
        // The closed form at the true σ: σ0 only scales it.
        for (p, s) in predicted.iter_mut().zip(closed_form_sigmas(&f)) {
            *p += s * sigma / f.sigma0 / trials as f64;
        }
        sigma0_sq += f.sigma0 * f.sigma0 / trials as f64;
    }
    for k in 0..7 {
        let mean = params.iter().map(|p| p[k]).sum::<f64>() / trials as f64;
        let var = params.iter().map(|p| (p[k] - mean).powi(2)).sum::<f64>() / (trials - 1) as f64;
        let ratio = var.sqrt() / predicted[k];
        // 4000 trials estimate a σ to about 1.1 %; allow 5 of those.
        assert!(
            (ratio - 1.0).abs() < 0.056,
            "parameter {k}: Monte-Carlo σ / closed form = {ratio}"
        );
    }
    // σ0² is unbiased for σ² with r = 3n − 7.
    assert!(
        (sigma0_sq.sqrt() / sigma - 1.0).abs() < 0.02,
        "rms σ0 {}",
        sigma0_sq.sqrt()
    );
}
