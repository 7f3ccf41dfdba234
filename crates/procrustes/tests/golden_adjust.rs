//! Replays tests/golden/adjust/*.json, whose expected figures come from an independent method
//! (tests/golden/generate_adjust.py: Newton's method on the objective J itself, with
//! central-difference gradient and Hessian in 60-digit mpmath), and checks two reductions of
//! the rigorous adjustment to problems with their own closed forms.
#![allow(clippy::needless_range_loop)]

mod common;

use procrustes::nalgebra::{Matrix3, Vector3};
use procrustes::testing::{global_test, point_tests, TestOptions};
use procrustes::{adjust, fit, AdjustOptions, Adjustment, Centre, Cov3, FitOptions, Locks};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = common::golden_dir()
        .join("adjust")
        .join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(common::golden_dir().join("adjust"))
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "json")
                .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    names
}

fn covs(v: &Value) -> Vec<Cov3> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let r = common::points(m);
            [r[0], r[1], r[2]]
        })
        .collect()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Worst |got − want| / tol over one check, kept so the test can print how close it came.
#[derive(Default)]
struct Margin(Vec<(String, f64)>);

impl Margin {
    fn close(&mut self, what: String, got: f64, want: f64, tol: f64) {
        let d = (got - want).abs();
        assert!(
            d <= tol,
            "{what}: {got} against {want} (|Δ| {d:.3e}, tolerance {tol:.1e})"
        );
        let ratio = if tol > 0.0 { d / tol } else { 0.0 };
        let key = what
            .split(' ')
            .nth(1)
            .unwrap_or("")
            .split('[')
            .next()
            .unwrap()
            .to_string();
        match self.0.iter_mut().find(|(w, _)| *w == key) {
            Some(entry) => entry.1 = entry.1.max(ratio),
            None => self.0.push((key, ratio)),
        }
    }
}

struct Case {
    name: String,
    a: Vec<[f64; 3]>,
    b: Vec<[f64; 3]>,
    cov_a: Vec<Cov3>,
    cov_b: Vec<Cov3>,
    in_fit: Option<Vec<bool>>,
    locks: [Option<f64>; 7],
    centre: Centre,
}

fn case(g: &Value) -> Case {
    let mut locks = [None; 7];
    for (j, v) in g["locks"].as_array().unwrap().iter().enumerate() {
        locks[j] = v.as_f64();
    }
    let c = &g["centre"];
    let centre = match c["kind"].as_str().unwrap() {
        "origin" => Centre::Origin,
        "centroid" => Centre::Centroid,
        "point" => Centre::Point(c["index"].as_u64().unwrap() as usize),
        k => panic!("unknown centre {k}"),
    };
    Case {
        name: g["name"].as_str().unwrap().to_string(),
        a: common::points(&g["a"]),
        b: common::points(&g["b"]),
        cov_a: covs(&g["cov_a"]),
        cov_b: covs(&g["cov_b"]),
        in_fit: g["in_fit"]
            .as_array()
            .map(|v| v.iter().map(|x| x.as_bool().unwrap()).collect()),
        locks,
        centre,
    }
}

fn run(c: &Case) -> Adjustment {
    let options = AdjustOptions {
        cov_a: Some(&c.cov_a),
        cov_b: Some(&c.cov_b),
        in_fit: c.in_fit.as_deref(),
        locks: Locks(c.locks),
        centre: match c.centre {
            Centre::Origin => Centre::Origin,
            Centre::Centroid => Centre::Centroid,
            Centre::Point(i) => Centre::Point(i),
        },
        ..AdjustOptions::default()
    };
    adjust(&c.a, &c.b, &options).unwrap_or_else(|e| panic!("{}: {e}", c.name))
}

fn m3(m: &Cov3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[i][j])
}

/// Baarda's w per coordinate and the 3-D statistic of one point, from the adjustment's own
/// residual, weight and residual cofactor (σ0 known = 1).
fn point_statistics(e: &[f64; 3], p: &Cov3, qe: &Cov3) -> ([f64; 3], f64) {
    let (p, qe) = (m3(p), m3(qe));
    let pe = p * Vector3::from(*e);
    let pqp = p * qe * p;
    let w = [0, 1, 2].map(|k| pe[k] / pqp[(k, k)].sqrt());
    let t = pe.dot(&(pqp.try_inverse().unwrap() * pe));
    (w, t)
}

fn check(g: &Value, m: &mut Margin) -> Adjustment {
    let c = case(g);
    let name = c.name.as_str();
    let adj = run(&c);
    let (x, tol) = (&g["expected"], &g["tolerance"]);
    let t = |k: &str| num(&tol[k]);

    let want_free: Vec<bool> = x["free"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_bool().unwrap())
        .collect();
    assert_eq!(adj.free.to_vec(), want_free, "{name} free parameters");
    let p = x["parameters"].as_array().unwrap();
    for j in 0..7 {
        let tj = [t("translation"), t("angle_deg"), t("scale")][[0, 0, 0, 1, 1, 1, 2][j]];
        m.close(
            format!("{name} parameter[{j}]"),
            adj.parameters[j],
            num(&p[j]),
            tj,
        );
    }
    let tt = common::vec3(&x["translation"]);
    for k in 0..3 {
        m.close(
            format!("{name} T[{k}]"),
            adj.transform.translation[k],
            tt[k],
            t("translation"),
        );
    }
    let r = common::matrix(&x["rotation"]);
    for i in 0..3 {
        for j in 0..3 {
            // An element of R moves by the angle in radians.
            m.close(
                format!("{name} R[{i}{j}]"),
                adj.transform.rotation[(i, j)],
                r[(i, j)],
                t("angle_deg").to_radians(),
            );
        }
    }
    m.close(
        format!("{name} S"),
        adj.transform.scale,
        num(&x["scale"]),
        t("scale"),
    );
    let omega = num(&x["omega"]);
    m.close(
        format!("{name} Ω"),
        adj.omega,
        omega,
        t("omega_relative") * omega,
    );
    assert_eq!(
        adj.redundancy as u64,
        x["redundancy"].as_u64().unwrap(),
        "{name} r"
    );
    let sigma0 = (adj.omega / adj.redundancy as f64).sqrt();
    m.close(
        format!("{name} σ0"),
        sigma0,
        num(&x["sigma0"]),
        t("omega_relative") * num(&x["sigma0"]),
    );

    let q = x["cofactor"].as_array().unwrap();
    let qd = |j: usize| num(&q[j][j]);
    for j in 0..7 {
        for k in 0..7 {
            let want = num(&q[j][k]);
            if !(want_free[j] && want_free[k]) {
                assert!(want == 0.0, "{name}: locked cofactor entry expected as 0");
                continue;
            }
            // Relative to the standard deviations, so a near-zero correlation is not judged
            // relative to itself.
            let scale = (qd(j) * qd(k)).sqrt();
            m.close(
                format!("{name} Qxx[{j}{k}]"),
                adj.cofactor[j][k],
                want,
                t("cofactor_relative") * scale,
            );
        }
    }

    let res = common::points(&x["residuals"]);
    let in_fit = c.in_fit.clone().unwrap_or(vec![true; c.a.len()]);
    assert_eq!(adj.in_fit, in_fit, "{name} in_fit");
    for i in 0..c.a.len() {
        for k in 0..3 {
            m.close(
                format!("{name} residual {} [{k}]", i + 1),
                adj.residuals[i][k],
                res[i][k],
                t("residual"),
            );
        }
        let pw = covs(&Value::Array(vec![x["weights"][i].clone()]))[0];
        for j in 0..3 {
            for k in 0..3 {
                let scale = (pw[j][j] * pw[k][k]).sqrt();
                m.close(
                    format!("{name} weight {} [{j}{k}]", i + 1),
                    adj.weights[i][j][k],
                    pw[j][k],
                    t("cofactor_relative") * scale,
                );
            }
        }
        let qe = covs(&Value::Array(vec![x["residual_cofactors"][i].clone()]))[0];
        for j in 0..3 {
            for k in 0..3 {
                let scale = (qe[j][j] * qe[k][k]).sqrt().max(1e-300);
                m.close(
                    format!("{name} Qê {} [{j}{k}]", i + 1),
                    adj.residual_cofactors[i][j][k],
                    qe[j][k],
                    t("cofactor_relative") * scale,
                );
            }
        }
        if !in_fit[i] {
            continue; // a predicted residual (cofactor C + A·Q·Aᵀ): no tests
        }
        let rn = common::vec3(&x["redundancy_numbers"][i]);
        for k in 0..3 {
            m.close(
                format!("{name} redundancy-number {} [{k}]", i + 1),
                adj.redundancy_numbers[i][k],
                rn[k],
                t("redundancy_number"),
            );
        }
        let (w, t3) = point_statistics(
            &adj.residuals[i],
            &adj.weights[i],
            &adj.residual_cofactors[i],
        );
        let ww = common::vec3(&x["w"][i]);
        for k in 0..3 {
            m.close(format!("{name} w {} [{k}]", i + 1), w[k], ww[k], t("w"));
        }
        let want = num(&x["test_3d"][i]);
        m.close(
            format!("{name} 3-D {}", i + 1),
            t3,
            want,
            t("test_3d_relative") * want.max(1.0),
        );
    }
    // The statistics module's tests of the same adjustment (σ0 known = 1).
    let options = TestOptions::default();
    let g = global_test(adj.omega, adj.redundancy, &options).unwrap();
    m.close(
        format!("{name} global-Ω"),
        g.statistic,
        omega,
        t("omega_relative") * omega,
    );
    let tests = point_tests(
        &adj.residuals,
        &adj.weights,
        &adj.residual_cofactors,
        &adj.in_fit,
        adj.omega,
        adj.redundancy,
        &options,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    for (i, pt) in tests.iter().enumerate() {
        let Some(pt) = pt else {
            assert!(
                !in_fit[i],
                "{name}: point {} in the fit has no tests",
                i + 1
            );
            continue;
        };
        assert_eq!(pt.t3_dof, 3, "{name} point {}", i + 1);
        let ww = common::vec3(&x["w"][i]);
        let rn = common::vec3(&x["redundancy_numbers"][i]);
        for k in 0..3 {
            m.close(
                format!("{name} testing-w {} [{k}]", i + 1),
                pt.w[k],
                ww[k],
                t("w"),
            );
            m.close(
                format!("{name} testing-redundancy {} [{k}]", i + 1),
                pt.redundancy[k],
                rn[k],
                t("redundancy_number"),
            );
        }
        let want = num(&x["test_3d"][i]);
        m.close(
            format!("{name} testing-3-D {}", i + 1),
            pt.t3,
            want,
            t("test_3d_relative") * want.max(1.0),
        );
    }
    adj
}

#[test]
fn every_adjustment_case_matches_the_independent_newton_solver() {
    let names = names();
    assert!(names.len() >= 8, "adjustment cases found: {names:?}");
    for name in names {
        let mut m = Margin::default();
        check(&load(&name), &mut m);
        let worst =
            m.0.iter()
                .map(|(w, r)| format!("{w} {r:.1e}"))
                .collect::<Vec<_>>();
        println!(
            "{name}: worst |Δ|/tolerance by quantity: {}",
            worst.join(", ")
        );
    }
}

#[test]
fn the_planted_bias_has_the_largest_statistics() {
    let g = load("planted-bias");
    let adj = check(&g, &mut Margin::default());
    let k = g["expected"]["largest"]["point"].as_u64().unwrap() as usize;
    let stats: Vec<([f64; 3], f64)> = (0..adj.residuals.len())
        .map(|i| {
            point_statistics(
                &adj.residuals[i],
                &adj.weights[i],
                &adj.residual_cofactors[i],
            )
        })
        .collect();
    let max_w = |s: &([f64; 3], f64)| s.0.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let worst_w = (0..stats.len())
        .max_by(|&i, &j| max_w(&stats[i]).total_cmp(&max_w(&stats[j])))
        .unwrap();
    let worst_t = (0..stats.len())
        .max_by(|&i, &j| stats[i].1.total_cmp(&stats[j].1))
        .unwrap();
    assert_eq!((worst_w, worst_t), (k, k));
    // 3.29 is Baarda's two-sided 0.1 % critical value of w; 16.27 the 0.1 % point of χ²(3).
    assert!(max_w(&stats[k]) > 3.29 && stats[k].1 > 16.27);
}

#[test]
fn isotropic_a_with_b_exact_is_the_closed_form_fit() {
    let g = load("isotropic-a-b-exact");
    let adj = check(&g, &mut Margin::default());
    let c = case(&g);
    let f = fit(&c.a, &c.b, &FitOptions::default()).unwrap();
    assert!((adj.transform.scale - f.transform.scale).abs() < 1e-14);
    let dr = (adj.transform.rotation - f.transform.rotation).amax();
    assert!(dr < 1e-14, "R differs by {dr}");
    let dt = (adj.transform.translation - f.transform.translation).amax();
    assert!(dt < 1e-10, "T differs by {dt}");
    println!(
        "closed form: |ΔS| {:.1e}, max |ΔR| {dr:.1e}, max |ΔT| {dt:.1e} mm",
        (adj.transform.scale - f.transform.scale).abs()
    );
    // Ω is the plain sum of squares over σ², and σ̂0 scales the fit's σ0 by 1/σ.
    let sigma = c.cov_a[0][0][0].sqrt();
    let sum_squares = f.sigma0.powi(2) * f.redundancy as f64;
    assert!((adj.omega * sigma * sigma - sum_squares).abs() < 1e-10 * sum_squares);
}

/// 2-D Procrustes in XY (rotation about z and a shift), then the height shift on its own: with
/// εX = εY = 0 and S = 1 locked, isotropic σ in A and B exact, J separates into these two.
fn levelled_closed_form(a: &[[f64; 3]], b: &[[f64; 3]]) -> (f64, [f64; 3]) {
    let n = a.len() as f64;
    let mean = |p: &[[f64; 3]], k: usize| p.iter().map(|q| q[k]).sum::<f64>() / n;
    let (ax, ay, az) = (mean(a, 0), mean(a, 1), mean(a, 2));
    let (bx, by, bz) = (mean(b, 0), mean(b, 1), mean(b, 2));
    let (mut sin, mut cos) = (0.0, 0.0);
    for (pa, pb) in a.iter().zip(b) {
        let (u, v) = (pb[0] - bx, pb[1] - by);
        let (x, y) = (pa[0] - ax, pa[1] - ay);
        cos += u * x + v * y;
        sin += u * y - v * x;
    }
    let theta = sin.atan2(cos);
    let (s, c) = theta.sin_cos();
    let t = [ax - (c * bx - s * by), ay - (s * bx + c * by), az - bz];
    (theta.to_degrees(), t)
}

#[test]
fn levelled_with_fixed_scale_is_a_2d_fit_and_a_height_shift() {
    let g = load("locked-levelled");
    let mut c = case(&g);
    let sigma = 0.015;
    c.cov_a = vec![
        [
            [sigma * sigma, 0.0, 0.0],
            [0.0, sigma * sigma, 0.0],
            [0.0, 0.0, sigma * sigma]
        ];
        c.a.len()
    ];
    c.cov_b = vec![[[0.0; 3]; 3]; c.a.len()];
    c.locks = [None, None, None, Some(0.0), Some(0.0), None, Some(1.0)];
    c.centre = Centre::Origin;
    let adj = run(&c);
    let (ez, t) = levelled_closed_form(&c.a, &c.b);
    let d_angle = (adj.parameters[5] - ez).abs();
    assert!(
        d_angle < 1e-12,
        "εZ {} against {ez} (|Δ| {d_angle:.2e}°)",
        adj.parameters[5]
    );
    for k in 0..3 {
        let d = (adj.parameters[k] - t[k]).abs();
        assert!(
            d < 1e-10,
            "t[{k}] {} against {} (|Δ| {d:.2e} mm)",
            adj.parameters[k],
            t[k]
        );
        assert!((adj.transform.translation[k] - t[k]).abs() < 1e-10);
    }
    let dt = (0..3).fold(0.0f64, |m, k| m.max((adj.parameters[k] - t[k]).abs()));
    println!("levelled 2-D + height: |ΔεZ| {d_angle:.1e}°, max |Δt| {dt:.1e} mm");
    assert_eq!(&adj.parameters[3..5], &[0.0, 0.0]);
    assert_eq!(adj.parameters[6], 1.0);
    assert_eq!(adj.redundancy, 3 * c.a.len() - 4);
}
