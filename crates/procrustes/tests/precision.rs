//! Large offsets and large n: centring in double precision must lose nothing. The naive one-pass
//! accumulation this guards against gets the rotation 14° wrong at 10⁷ points with a 10⁶ offset,
//! and plain two-pass means leave the RMS 0.8 % high.
#![allow(clippy::needless_range_loop)]

use procrustes::rotation::CardanAngles;
use procrustes::{fit, FitOptions, Similarity, Warning};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rand_distr::StandardNormal;

fn cloud(
    n: usize,
    offset: f64,
    noise: f64,
    truth: &Similarity,
    seed: u64,
) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut rng = StdRng::seed_from_u64(seed);
    let b: Vec<[f64; 3]> = (0..n)
        .map(|_| [0; 3].map(|_| offset + rng.random_range(-50.0..50.0)))
        .collect();
    let a = b
        .iter()
        .map(|&p| {
            truth
                .apply(p)
                .map(|c| c + noise * rng.sample::<f64, _>(StandardNormal))
        })
        .collect();
    (a, b)
}

fn truth() -> Similarity {
    Similarity::new(
        1.0 - 3e-6,
        CardanAngles {
            x: 20.0,
            y: -35.0,
            z: 140.0,
        }
        .to_matrix(),
        [2e6, -1e6, 5e5],
    )
}

#[test]
fn a_million_exact_points_at_an_offset_of_a_million() {
    let (a, b) = cloud(1_000_000, 1e6, 0.0, &truth(), 7);
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    let dr = (f.transform.rotation - truth().rotation).amax();
    assert!(dr < 1e-12, "ΔR = {dr:e}");
    assert!((f.transform.scale - truth().scale).abs() < 1e-12);
    // Coordinates near 10⁶ hold about 10⁻¹⁰ each.
    assert!(
        f.all.max_distance < 5e-9,
        "max |d| {:e}",
        f.all.max_distance
    );
    assert!(f.warnings.contains(&Warning::DiagnosticsSkipped {
        points: 1_000_000,
        limit: 10_000
    }));
}

#[test]
fn a_million_noisy_points_give_the_noise_as_rms() {
    let noise = 1e-3;
    let (a, b) = cloud(1_000_000, 1e6, noise, &truth(), 8);
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    // The RMS is the noise to within its own sampling error (√(1/6n) ≈ 0.04 %).
    let ratio = f.used.mean_error / noise;
    assert!((ratio - 1.0).abs() < 0.002, "M / σ = {ratio}");
    // Statistical rotation error: noise / (spread·√n) ≈ 3.5·10⁻⁸.
    assert!((f.transform.rotation - truth().rotation).amax() < 2e-7);
}

#[test]
fn exact_data_at_geocentric_offsets_fits_to_rounding() {
    let truth = Similarity::new(
        1.0 + 2e-6,
        CardanAngles {
            x: 0.1,
            y: 0.2,
            z: -60.0,
        }
        .to_matrix(),
        [1e3, 2e3, -3e3],
    );
    let (a, b) = cloud(1000, 6.4e6, 0.0, &truth, 11);
    let f = fit(&a, &b, &FitOptions::default()).unwrap();
    // Coordinates near 6.4·10⁶ hold about 10⁻⁹ each; nothing may be lost beyond that.
    assert!(f.all.max_distance < 1e-8, "max |d| {}", f.all.max_distance);
    assert!((f.transform.rotation - truth.rotation).amax() < 1e-12);
}
