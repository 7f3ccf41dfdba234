//! Precision on geodetic data: a 100 km network about 6400 km from the origin, against the
//! 50-digit reference of tests/golden/geodetic.json (Horn's method in mpmath, see
//! tests/golden/highprec.py). A float64 LAPACK-based SVD fit reaches about 1.2·10⁻¹⁴ in R and
//! 0.08 µm in T on such data; this fit measured 1.5·10⁻¹⁵ and 0.006 µm.

mod common;

use procrustes::{fit, FitOptions};

#[test]
fn geodetic_fit_is_as_accurate_as_double_precision_allows() {
    let g = common::load("geodetic");
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let x = &g["expected"];
    let dr = (f.transform.rotation - common::matrix(&x["rotation"])).amax();
    let t = common::vec3(&x["translation"]);
    let dt = (0..3)
        .map(|k| (f.transform.translation[k] - t[k]).abs())
        .fold(0.0, f64::max);
    let ds = (f.transform.scale - x["scale"].as_f64().unwrap()).abs();
    println!("geodetic: max|ΔR| {dr:.2e}  max|ΔT| {dt:.2e} m  |ΔS| {ds:.2e}");
    // Rounding the input alone (ε·|F|/σ) allows a few 10⁻¹⁶ in R; T carries R's error over the
    // 6.4·10⁶ m lever arm.
    assert!(dr < 5e-15, "max |ΔR| {dr:e}");
    assert!(dt < 2e-8, "max |ΔT| {dt:e} m");
    assert!(ds < 5e-15, "|ΔS| {ds:e}");
}
