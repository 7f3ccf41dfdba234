//! Replays tests/golden/*.json, whose expected figures come from an independent pure-Python
//! solver (tests/golden/generate.py). The TypeScript side replays the same files.
#![allow(clippy::needless_range_loop)]

mod common;

use procrustes::{fit, Fit, FitOptions, Model, Warning};
use serde_json::Value;

fn model(v: &Value) -> Model {
    match v["kind"].as_str().unwrap() {
        "similarity" => Model::Similarity,
        "rigid" => Model::Rigid,
        "fixed_scale" => Model::FixedScale(v["scale"].as_f64().unwrap()),
        k => panic!("unknown model {k}"),
    }
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got} against {want} (tolerance {tol})"
    );
}

fn check_statistics(name: &str, s: &procrustes::Statistics, want: &Value, tol: f64) {
    assert_eq!(
        s.count as u64,
        want["count"].as_u64().unwrap(),
        "{name} count"
    );
    close(
        &format!("{name} M"),
        s.mean_error,
        want["mean_error"].as_f64().unwrap(),
        tol,
    );
    close(
        &format!("{name} max |d|"),
        s.max_distance,
        want["max_distance"].as_f64().unwrap(),
        tol,
    );
    let (rms, max) = (common::vec3(&want["rms"]), common::vec3(&want["max_abs"]));
    for k in 0..3 {
        close(&format!("{name} rms[{k}]"), s.rms[k], rms[k], tol);
        close(&format!("{name} max[{k}]"), s.max_abs[k], max[k], tol);
    }
}

fn check_case(g: &Value) -> Fit {
    let name = g["name"].as_str().unwrap();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let weights: Option<Vec<f64>> = g["weights"]
        .as_array()
        .map(|w| w.iter().map(|x| x.as_f64().unwrap()).collect());
    let options = FitOptions {
        model: model(&g["model"]),
        weights: weights.as_deref(),
        ..FitOptions::default()
    };
    let f = fit(&a, &b, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
    let (x, tol) = (&g["expected"], &g["tolerance"]);
    let t_len = tol["length"].as_f64().unwrap();
    let t_rot = tol["rotation"].as_f64().unwrap();
    let t_s = tol["scale"].as_f64().unwrap();
    close(
        &format!("{name} S"),
        f.transform.scale,
        x["scale"].as_f64().unwrap(),
        t_s,
    );
    let dr = (f.transform.rotation - common::matrix(&x["rotation"])).amax();
    assert!(dr <= t_rot, "{name} R differs by {dr}");
    let tt = common::vec3(&x["translation"]);
    let magnitude = common::points(&g["b"])
        .iter()
        .flatten()
        .fold(1.0f64, |m, c| m.max(c.abs()));
    for k in 0..3 {
        // T carries the lever arm from B's origin, so its rounding scales with the coordinates.
        close(
            &format!("{name} T[{k}]"),
            f.transform.translation[k],
            tt[k],
            t_len * magnitude.max(1.0) / 1e3,
        );
    }
    for (i, (got, want)) in f
        .residuals
        .iter()
        .zip(common::points(&x["residuals"]))
        .enumerate()
    {
        for k in 0..3 {
            close(
                &format!("{name} residual {} [{k}]", i + 1),
                got[k],
                want[k],
                t_len,
            );
        }
    }
    check_statistics(&format!("{name} used"), &f.used, &x["used"], t_len);
    check_statistics(&format!("{name} all"), &f.all, &x["all"], t_len);
    assert_eq!(f.redundancy as u64, x["redundancy"].as_u64().unwrap());
    close(
        &format!("{name} σ0"),
        f.sigma0,
        x["sigma0"].as_f64().unwrap(),
        t_len,
    );
    let loo = f.leave_one_out.as_ref().unwrap();
    for (i, want) in x["leave_one_out"].as_array().unwrap().iter().enumerate() {
        let got = loo[i].unwrap_or_else(|| panic!("{name}: no leave-one-out for point {}", i + 1));
        close(
            &format!("{name} leave-one-out {}", i + 1),
            got,
            want.as_f64().unwrap(),
            t_len * 10.0,
        );
    }
    let rel = tol["sigma_relative"].as_f64().unwrap();
    let abs = tol["sigma_absolute"].as_f64().unwrap();
    let sigma = |what: &str, got: f64, want: f64| close(what, got, want, rel * want + abs);
    let u = &f.uncertainty;
    let (st, sc) = (
        common::vec3(&x["sigma"]["translation"]),
        common::vec3(&x["sigma"]["cardan_arcsec"]),
    );
    let cardan = u.cardan_arcsec.unwrap();
    for k in 0..3 {
        sigma(&format!("{name} σT[{k}]"), u.translation[k], st[k]);
        sigma(&format!("{name} σε[{k}]"), cardan[k], sc[k]);
    }
    match x["sigma"]["scale_ppm"].as_f64() {
        Some(want) => sigma(&format!("{name} σS"), u.scale_ppm.unwrap(), want),
        None => assert_eq!(u.scale_ppm, None, "{name}"),
    }
    let mut tags: Vec<&str> = f.warnings.iter().map(Warning::code).collect();
    tags.sort();
    let mut want: Vec<&str> = g["expected_warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    want.sort();
    assert_eq!(tags, want, "{name} warnings: {:?}", f.warnings);
    f
}

#[test]
fn every_golden_case_matches_the_independent_solver() {
    let mut names: Vec<String> = std::fs::read_dir(common::golden_dir())
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "json")
                .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    assert!(names.len() >= 6, "golden cases found: {names:?}");
    for name in names {
        check_case(&common::load(&name));
    }
}

#[test]
fn exact_cases_recover_the_truth() {
    for name in ["exact-near-180", "unit-mix-up"] {
        let g = common::load(name);
        let f = check_case(&g);
        let truth = &g["truth"];
        assert!(
            (f.transform.rotation - common::matrix(&truth["rotation"])).amax() < 1e-12,
            "{name}"
        );
        let s = truth["scale"].as_f64().unwrap();
        assert!((f.transform.scale - s).abs() <= 1e-13 * s, "{name}");
        assert!(
            f.used.max_distance < 1e-9,
            "{name}: {}",
            f.used.max_distance
        );
    }
}
