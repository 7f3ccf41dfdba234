//! The paper's published figures (Wang et al. 2014, Tables 1–5), reproduced.
#![allow(clippy::needless_range_loop)]

mod common;

use procrustes::{fit, score, FitOptions, Model};

fn um(mm: f64) -> f64 {
    mm * 1000.0
}

#[test]
fn seven_parameter_fit_reproduces_the_printed_r_s_and_t() {
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let t = f.transform;
    let paper = &g["paper"];
    let r = common::matrix(&paper["rotation"]);
    let misprints = [(1, 2), (2, 2)];
    for i in 0..3 {
        for j in 0..3 {
            let d = (t.rotation[(i, j)] - r[(i, j)]).abs();
            // 8 printed decimals: within half a unit of the last one, except the two misprints
            // (the printed third row is not unit length), which are within 5 units.
            let tol = if misprints.contains(&(i, j)) {
                5e-8
            } else {
                0.5e-8 + 1e-15
            };
            assert!(
                d <= tol,
                "R[{i}][{j}] = {} against printed {}",
                t.rotation[(i, j)],
                r[(i, j)]
            );
        }
    }
    assert!(
        (t.scale - paper["scale"].as_f64().unwrap()).abs() <= 1e-12,
        "S = {}",
        t.scale
    );
    let tp = common::vec3(&paper["translation"]);
    for k in 0..3 {
        assert!(
            (t.translation[k] - tp[k]).abs() <= 0.5e-5 + 1e-12,
            "T[{k}] = {}",
            t.translation[k]
        );
    }
}

#[test]
fn misprinted_entries_of_r_are_where_the_printed_matrix_is_not_orthonormal() {
    let g = common::paper();
    let r = common::matrix(&g["paper"]["rotation"]);
    let row_norm = |i: usize| r.row(i).norm();
    assert!((row_norm(0) - 1.0).abs() < 1e-8 && (row_norm(1) - 1.0).abs() < 1e-8);
    assert!(
        (row_norm(2) - 1.0).abs() > 4e-8,
        "third row norm {}",
        row_norm(2)
    );
}

#[test]
fn table_5_and_the_summary_figures() {
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let table5 = common::points(&g["paper"]["table5_seven_parameter"]);
    for (i, (got, want)) in f.transformed.iter().zip(&table5).enumerate() {
        for k in 0..3 {
            // 4 printed decimals of a millimetre: within 0.05 µm.
            assert!(
                um((got[k] - want[k]).abs()) <= 0.05 + 1e-9,
                "point {} axis {k}: {}",
                i + 1,
                got[k]
            );
        }
    }
    assert!(
        (um(f.used.mean_error) - 17.1).abs() <= 0.05,
        "M = {} µm",
        um(f.used.mean_error)
    );
    for (k, want) in [24.5, 42.5, 32.8].into_iter().enumerate() {
        assert!(
            (um(f.used.max_abs[k]) - want).abs() <= 0.05,
            "max axis {k}: {}",
            um(f.used.max_abs[k])
        );
    }
    assert_eq!((f.used.count, f.redundancy), (9, 20));
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
}

#[test]
fn rigid_fit_gives_the_centre_method_mean_error() {
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let f = fit(&a, &b, &FitOptions::model(Model::Rigid)).unwrap();
    assert_eq!(f.transform.scale, 1.0);
    assert!(
        (um(f.used.mean_error) - 28.7).abs() <= 0.05,
        "M = {} µm",
        um(f.used.mean_error)
    );
    assert!((um(f.used.mean_error) - 28.661).abs() <= 0.0005);
}

#[test]
fn table_3_scored_as_an_external_result() {
    let g = common::paper();
    let a = common::points(&g["a"]);
    let vendor = common::points(&g["paper"]["table3_vendor"]);
    let (_, s) = score(&vendor, &a).unwrap();
    assert!(
        (um(s.mean_error) - 25.0).abs() <= 0.05,
        "M = {} µm",
        um(s.mean_error)
    );
    for (k, want) in [52.6, 71.9, 29.9].into_iter().enumerate() {
        assert!(
            (um(s.max_abs[k]) - want).abs() <= 0.05,
            "axis {k}: {}",
            um(s.max_abs[k])
        );
    }
}

#[test]
fn agrees_with_the_independent_fit_of_the_reference_page() {
    let g = common::paper();
    let (a, b) = (common::points(&g["a"]), common::points(&g["b"]));
    let t = fit(&a, &b, &FitOptions::default()).unwrap().transform;
    let ind = &g["independent"];
    assert!((t.rotation - common::matrix(&ind["rotation"])).amax() < 1e-12);
    let e = t.cardan_angles();
    let want = common::vec3(&ind["cardan_deg"]);
    for (got, want) in [e.x, e.y, e.z].into_iter().zip(want) {
        assert!((got - want).abs() < 0.5e-8, "{got} vs {want}");
    }
    let inv = t.inverse();
    assert!((inv.scale - ind["inverse"]["scale"].as_f64().unwrap()).abs() < 1e-13);
    let ti = common::vec3(&ind["inverse"]["translation"]);
    for k in 0..3 {
        assert!((inv.translation[k] - ti[k]).abs() < 0.5e-6);
    }
}
