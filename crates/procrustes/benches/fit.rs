//! Throughput of the fit for 10 to 10⁶ point pairs, against a baseline in the same run: one plain
//! pass that reads every coordinate (the memory-speed floor). Criterion prints Melem/s (million
//! point pairs per second); the summary at the end prints fit time over baseline time.
//!
//! The rigorous adjustment of 1 000 points with full covariances in both frames is timed against
//! the closed-form fit of the same points (diagnostics off, and as the page runs it).
//!
//! `fit_into` is the fit as the zero-copy wasm path runs it: outputs kept between fits (no
//! allocation), |d| included, leave-one-out deferred; `leave_one_out` times the deferred
//! leave-one-out of 10⁴ of 10⁶ points (Melem/s = million points per second). Their figures at 10⁶
//! are what `npm run bench:web --native` sets the wasm against.
//!
//! Run with `cargo bench -p procrustes`.

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use procrustes::nalgebra::{Matrix3, Vector3};
use procrustes::rotation::CardanAngles;
use procrustes::{adjust, fit, fit_into, AdjustOptions, Cov3, FitOptions, FitOutputs, Similarity};

const SIZES: [usize; 4] = [10, 1_000, 100_000, 1_000_000];

fn data(n: usize) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let t = Similarity::new(
        1.00001,
        CardanAngles {
            x: 1.0,
            y: 2.0,
            z: 89.0,
        }
        .to_matrix(),
        [-1405.3, 1205.1, -4.4],
    );
    let b: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let x = i as f64;
            [
                4000.0 * (x * 0.618).sin(),
                4000.0 * (x * 0.414).cos(),
                600.0 * (x * 0.273).sin(),
            ]
        })
        .collect();
    let a = b
        .iter()
        .enumerate()
        .map(|(i, &p)| t.apply(p).map(|c| c + 0.01 * ((i as f64) * 12.9898).sin()))
        .collect();
    (a, b)
}

/// Full, anisotropic covariances of a tracker at `station`: 10 µm along the line of sight,
/// 5 µm + 2.5 µrad across it (mm).
fn covariances(points: &[[f64; 3]], station: [f64; 3]) -> Vec<Cov3> {
    points
        .iter()
        .map(|p| {
            let d = Vector3::from(*p) - Vector3::from(station);
            let u = d / d.norm();
            let across = 5e-3 + 2.5e-6 * d.norm();
            let uu = u * u.transpose();
            let c: Matrix3<f64> = uu * 1e-4 + (Matrix3::identity() - uu) * (across * across);
            core::array::from_fn(|i| core::array::from_fn(|j| c[(i, j)]))
        })
        .collect()
}

fn baseline(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| p[0] + p[1] + p[2] + q[0] + q[1] + q[2])
        .sum()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("fit");
    for n in SIZES {
        let (a, b) = data(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("baseline_read", n), &n, |z, _| {
            z.iter(|| baseline(black_box(&a), black_box(&b)))
        });
        group.bench_with_input(BenchmarkId::new("similarity", n), &n, |z, _| {
            z.iter(|| fit(black_box(&a), black_box(&b), &FitOptions::default()).unwrap())
        });
    }
    group.finish();

    let deferred = FitOptions {
        diagnostics_limit: 0,
        ..Default::default()
    };
    let mut group = c.benchmark_group("fit_into");
    for n in SIZES {
        let (a, b) = data(n);
        let mut out = FitOutputs::default();
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |z, _| {
            z.iter(|| fit_into(black_box(&a), black_box(&b), &deferred, &mut out).unwrap())
        });
    }
    group.finish();

    let (a, b) = data(1_000_000);
    let mut out = FitOutputs::default();
    let state = fit_into(&a, &b, &deferred, &mut out).unwrap().state;
    let mut group = c.benchmark_group("leave_one_out");
    group.throughput(Throughput::Elements(10_000));
    group.bench_function(BenchmarkId::new("of_1000000", 10_000), |z| {
        z.iter(|| state.leave_one_out(&a, &b, None, &out.residuals, 0..10_000))
    });
    group.finish();

    let (a, b, ca, cb) = adjust_inputs();
    let options = AdjustOptions {
        cov_a: Some(&ca),
        cov_b: Some(&cb),
        ..Default::default()
    };
    let closed = FitOptions {
        diagnostics_limit: 0,
        ..Default::default()
    };
    let mut group = c.benchmark_group("adjust");
    group.bench_function(BenchmarkId::new("closed_form", ADJUST_POINTS), |z| {
        z.iter(|| fit(black_box(&a), black_box(&b), &closed).unwrap())
    });
    group.bench_function(BenchmarkId::new("rigorous", ADJUST_POINTS), |z| {
        z.iter(|| adjust(black_box(&a), black_box(&b), &options).unwrap())
    });
    group.finish();
}

/// Points of the rigorous adjustment's benchmark.
const ADJUST_POINTS: usize = 1_000;

/// The adjustment's points and their tracker-like covariances, instruments in each frame.
#[allow(clippy::type_complexity)]
fn adjust_inputs() -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<Cov3>, Vec<Cov3>) {
    let (a, b) = data(ADJUST_POINTS);
    let (ca, cb) = (
        covariances(&a, [100.0, 200.0, 1500.0]),
        covariances(&b, [-300.0, 50.0, 1400.0]),
    );
    (a, b, ca, cb)
}

fn adjust_summary() {
    let (a, b, ca, cb) = adjust_inputs();
    let options = AdjustOptions {
        cov_a: Some(&ca),
        cov_b: Some(&cb),
        ..Default::default()
    };
    let closed = FitOptions {
        diagnostics_limit: 0,
        ..Default::default()
    };
    let iterations = adjust(&a, &b, &options).map_or(0, |r| r.iterations);
    let reps = 20;
    let time = |f: &mut dyn FnMut()| {
        median(15, || {
            for _ in 0..reps {
                f();
            }
        }) / reps as f64
    };
    let tr = time(&mut || {
        black_box(adjust(black_box(&a), black_box(&b), &options).unwrap());
    });
    let tc = time(&mut || {
        black_box(fit(black_box(&a), black_box(&b), &closed).unwrap());
    });
    let td = time(&mut || {
        black_box(fit(black_box(&a), black_box(&b), &FitOptions::default()).unwrap());
    });
    println!(
        "\n  rigorous adjustment of {ADJUST_POINTS} points, full covariances in A and B \
         ({iterations} iterations): {:.3} ms; {:.1} × the closed form ({:.3} ms), {:.1} × the \
         closed form with diagnostics ({:.3} ms)",
        tr * 1e3,
        tr / tc,
        tc * 1e3,
        tr / td,
        td * 1e3
    );
}

/// Median seconds of `runs` calls.
fn median(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

fn summary() {
    println!("\n  n        fit Mpairs/s   fit / baseline read   (diagnostics on up to 10^4)");
    for n in SIZES {
        let (a, b) = data(n);
        let reps = (2_000_000 / n).max(1);
        let runs = 15;
        let tf = median(runs, || {
            for _ in 0..reps {
                black_box(fit(black_box(&a), black_box(&b), &FitOptions::default()).unwrap());
            }
        });
        let tb = median(runs, || {
            for _ in 0..reps {
                black_box(baseline(black_box(&a), black_box(&b)));
            }
        });
        let rate = (n * reps) as f64 / tf / 1e6;
        println!("  {n:<8} {rate:>12.2}   {:>19.1}", tf / tb);
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    summary();
    adjust_summary();
}
