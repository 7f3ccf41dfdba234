//! Iterative data snooping (Baarda): adjust, test every point, and while the point with the
//! largest test (relative to its critical value, see [`largest`]) is rejected, take it out of
//! the fit and adjust again.
//!
//! Every round is logged as a [`SnoopStep`], the last one too, so nothing leaves the fit
//! silently. Snooping stops when
//!
//! * no point is rejected ([`SnoopEnd::Clean`]);
//! * taking the rejected point out would leave no redundancy (`r ≤ 3`;
//!   [`SnoopEnd::RedundancyExhausted`]); it is reported rejected but kept;
//! * the fit without it cannot be computed, e.g. the rest are collinear
//!   ([`SnoopEnd::RefitFailed`], with the error); the point is kept and the last good fit
//!   returned.
//!
//! Points that were already out of the fit stay out. The tests are those of
//! [`crate::testing`] with the given [`TestOptions`].

use crate::testing::{largest, test_adjustment, GlobalTest, PointTest, TestOptions};
use crate::{adjust, AdjustOptions, Adjustment, Error};

/// One round of snooping: the fit as it stood and its largest point test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnoopStep {
    /// The point with the largest test (0-based); `None` when no point could be tested.
    pub point: Option<usize>,
    /// Its 3-D statistic `t3`.
    pub statistic: f64,
    /// Its critical value.
    pub critical: f64,
    /// Its largest `|w|`.
    pub w_max: f64,
    /// Ω of the fit in this round.
    pub omega: f64,
    /// σ̂0 of the fit in this round.
    pub sigma0: f64,
    /// Redundancy of the fit in this round.
    pub redundancy: usize,
    /// Whether the point was taken out of the fit after this round.
    pub removed: bool,
}

/// Why snooping stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum SnoopEnd {
    /// No point is rejected.
    Clean,
    /// A point is rejected, but taking it out would leave no redundancy.
    RedundancyExhausted,
    /// A point is rejected, but the fit without it failed with this error.
    RefitFailed(Error),
}

/// The result of snooping.
#[derive(Clone, Debug, PartialEq)]
pub struct Snooping {
    /// The final adjustment.
    pub adjustment: Adjustment,
    /// Its global test.
    pub global: GlobalTest,
    /// Its point tests (`None` out of the fit).
    pub tests: Vec<Option<PointTest>>,
    /// Every round, in order.
    pub steps: Vec<SnoopStep>,
    /// The points taken out, in order.
    pub removed: Vec<usize>,
    /// Why it stopped.
    pub end: SnoopEnd,
}

/// Snoops `B → A`.
///
/// # Errors
/// Invalid test options, and any error of the first [`adjust`] (later failures end snooping
/// with [`SnoopEnd::RefitFailed`] instead).
pub fn snoop(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    options: &AdjustOptions<'_>,
    test_options: &TestOptions,
) -> Result<Snooping, Error> {
    test_options.validate()?;
    let mut in_fit: Vec<bool> = match options.in_fit {
        Some(f) => f.to_vec(),
        None => vec![true; a.len()],
    };
    let run = |in_fit: &[bool]| {
        adjust(
            a,
            b,
            &AdjustOptions {
                in_fit: Some(in_fit),
                ..*options
            },
        )
    };
    let mut adjustment = run(&in_fit)?;
    let mut steps = Vec::new();
    let mut removed = Vec::new();
    loop {
        let (global, tests) = test_adjustment(&adjustment, test_options)?;
        let worst = largest(&tests);
        let picked = worst.and_then(|i| tests[i].map(|t| (i, t)));
        let mut step = SnoopStep {
            point: worst,
            statistic: picked.map_or(f64::NAN, |(_, t)| t.t3),
            critical: picked.map_or(f64::NAN, |(_, t)| t.t3_critical),
            w_max: picked.map_or(f64::NAN, |(_, t)| {
                t.w.iter().map(|w| w.abs()).fold(f64::NAN, f64::max)
            }),
            omega: adjustment.omega,
            sigma0: global.sigma0,
            redundancy: adjustment.redundancy,
            removed: false,
        };
        let finish = |steps: Vec<SnoopStep>, removed, end, adjustment| Snooping {
            adjustment,
            global,
            tests: tests.clone(),
            steps,
            removed,
            end,
        };
        let Some((i, _)) = picked.filter(|(_, t)| t.rejected) else {
            steps.push(step);
            return Ok(finish(steps, removed, SnoopEnd::Clean, adjustment));
        };
        if adjustment.redundancy <= 3 {
            steps.push(step);
            return Ok(finish(
                steps,
                removed,
                SnoopEnd::RedundancyExhausted,
                adjustment,
            ));
        }
        in_fit[i] = false;
        match run(&in_fit) {
            Ok(next) => {
                step.removed = true;
                steps.push(step);
                removed.push(i);
                adjustment = next;
            }
            Err(e) => {
                steps.push(step);
                return Ok(finish(steps, removed, SnoopEnd::RefitFailed(e), adjustment));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distributions::{chi2_upper_quantile, ncx2_sf, non_centrality};
    use crate::instrument::{point_covariances, Instrument};
    use crate::{Cov3, Frame, Similarity};
    use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Vector3};
    use rand::{rngs::StdRng, Rng, SeedableRng};
    use rand_distr::StandardNormal;

    const ARCSEC: f64 = core::f64::consts::PI / 648_000.0;

    /// Eight common points over a 6 m × 4 m × 2 m volume (mm), measured by a tracker in A at
    /// the origin and one in B at another station; the covariances come from the instrument
    /// model, so they are anisotropic and differ per point.
    struct Scene {
        a: Vec<[f64; 3]>,
        b: Vec<[f64; 3]>,
        cov_a: Vec<Cov3>,
        cov_b: Vec<Cov3>,
    }

    fn scene() -> Scene {
        let a: Vec<[f64; 3]> = vec![
            [3000.0, -2000.0, -800.0],
            [4500.0, 1500.0, 200.0],
            [2500.0, 2200.0, 1100.0],
            [6000.0, -500.0, -300.0],
            [-1500.0, 3500.0, 600.0],
            [-3000.0, -2500.0, 1300.0],
            [1000.0, -4000.0, 400.0],
            [-4200.0, 800.0, -900.0],
        ];
        let t = Similarity {
            scale: 1.0 + 12e-6,
            rotation: *Rotation3::from_euler_angles(0.01, -0.02, 1.2).matrix(),
            translation: Vector3::new(1200.0, -300.0, 45.0),
        };
        let inv = t.inverse();
        let b: Vec<[f64; 3]> = a.iter().map(|p| inv.apply(*p)).collect();
        let ta = Instrument::new(Frame::A, 0.015, 6e-6, 1.0 * ARCSEC, 1.0 * ARCSEC);
        let tb = Instrument {
            position: [-500.0, 400.0, 100.0],
            ..Instrument::new(Frame::B, 0.010, 5e-6, 1.5 * ARCSEC, 1.5 * ARCSEC)
        };
        let cov_a = point_covariances(&ta, &a).unwrap();
        let cov_b = point_covariances(&tb, &b).unwrap();
        Scene { a, b, cov_a, cov_b }
    }

    fn noisy(points: &[[f64; 3]], cov: &[Cov3], rng: &mut StdRng) -> Vec<[f64; 3]> {
        points
            .iter()
            .zip(cov)
            .map(|(p, c)| {
                let l = Matrix3::from_fn(|i, j| c[i][j]).cholesky().unwrap().l();
                let z = Vector3::from_fn(|_, _| rng.sample(StandardNormal));
                let v = Vector3::from(*p) + l * z;
                [v[0], v[1], v[2]]
            })
            .collect()
    }

    fn options(s: &Scene) -> AdjustOptions<'_> {
        AdjustOptions {
            cov_a: Some(&s.cov_a),
            cov_b: Some(&s.cov_b),
            ..AdjustOptions::default()
        }
    }

    /// The weakest direction of point `i`'s 3-D test, scaled to `factor × MDB3`.
    fn weakest_bias(
        adj: &Adjustment,
        tests: &[Option<PointTest>],
        i: usize,
        factor: f64,
    ) -> [f64; 3] {
        let m = |c: &Cov3| Matrix3::from_fn(|r, k| c[r][k]);
        let p = m(&adj.weights[i]);
        let eig = SymmetricEigen::new(p * m(&adj.residual_cofactors[i]) * p);
        let v = eig.eigenvectors.column(eig.eigenvalues.imin()) * (factor * tests[i].unwrap().mdb3);
        [v[0], v[1], v[2]]
    }

    fn within(hits: usize, trials: usize, p: f64, what: &str) {
        let rate = hits as f64 / trials as f64;
        let sd = (p * (1.0 - p) / trials as f64).sqrt();
        println!("{what}: rate {rate:.4}, expected {p:.4} ± {sd:.4} ({trials} trials)");
        assert!(
            (rate - p).abs() < 4.0 * sd,
            "{what}: {rate} against {p} ± {sd} ({trials} trials)"
        );
    }

    /// Monte Carlo of the adjustment itself: 3000 noisy station moves under the stated
    /// covariances. α = 5 % for the global test; α0 = 5 % (not the default 0.1 %) so that a
    /// point's false-alarm rate is measurable in 3000 trials; each bound is 4 binomial σ.
    #[test]
    fn monte_carlo_false_alarm_rates() {
        let s = scene();
        let o = TestOptions {
            alpha0: 0.05,
            ..TestOptions::default()
        };
        let trials = 3000;
        let mut rng = StdRng::seed_from_u64(21);
        let (mut global, mut point, mut w) = (0, 0, 0);
        for _ in 0..trials {
            let a = noisy(&s.a, &s.cov_a, &mut rng);
            let b = noisy(&s.b, &s.cov_b, &mut rng);
            let adj = adjust(&a, &b, &options(&s)).unwrap();
            let (g, t) = test_adjustment(&adj, &o).unwrap();
            global += !g.passed as usize;
            let t0 = t[0].unwrap();
            point += t0.rejected as usize;
            w += (t0.w[2].abs() > t0.w_critical) as usize;
        }
        within(global, trials, 0.05, "global test");
        within(point, trials, 0.05, "3-D test of point 1");
        within(w, trials, 0.05, "w-test of point 1, z");
    }

    /// With σ0 estimated (unit weights, isotropic noise of unknown size) the leave-one-out F and
    /// t tests keep their level exactly: 3000 trials, α0 = 5 %.
    #[test]
    fn monte_carlo_false_alarms_with_sigma0_estimated() {
        let s = scene();
        let o = TestOptions {
            alpha0: 0.05,
            sigma0_known: false,
            ..TestOptions::default()
        };
        let iso = vec![
            [
                [0.04f64.powi(2), 0.0, 0.0],
                [0.0, 0.04f64.powi(2), 0.0],
                [0.0, 0.0, 0.04f64.powi(2)]
            ];
            8
        ];
        let trials = 3000;
        let mut rng = StdRng::seed_from_u64(22);
        let (mut point, mut w) = (0, 0);
        for _ in 0..trials {
            let a = noisy(&s.a, &iso, &mut rng);
            let adj = adjust(&a, &s.b, &AdjustOptions::default()).unwrap();
            let (g, t) = test_adjustment(&adj, &o).unwrap();
            assert!(!g.tested);
            let t3 = t[3].unwrap();
            point += t3.rejected as usize;
            w += (t3.w[0].abs() > t3.w_critical) as usize;
        }
        within(point, trials, 0.05, "F test of point 4");
        within(w, trials, 0.05, "studentized w of point 4, x");
    }

    /// A bias of 1.5 × MDB: the non-centrality is 1.5² = 2.25 times λ0, so the power is
    /// `P(χ′²(m, 2.25·λ0) > χ²_{1−α0}(m))`, more than β. With α0 = 5 %, β = 80 %: for the 3-D
    /// test along the weakest direction λ0(3) = 10.90 and the expected rate 0.992; for the
    /// w-test of one coordinate λ0(1) = 7.85, δ = 1.5·2.80 = 4.20 and the rate Φ(4.20 − 1.96) =
    /// 0.987. 2000 trials each.
    #[test]
    fn monte_carlo_detects_a_bias_of_1_5_mdb_at_the_predicted_rate() {
        let s = scene();
        let o = TestOptions {
            alpha0: 0.05,
            ..TestOptions::default()
        };
        let clean = adjust(&s.a, &s.b, &options(&s)).unwrap();
        let (_, t) = test_adjustment(&clean, &o).unwrap();
        let k = 5;
        let bias = weakest_bias(&clean, &t, k, 1.5);
        let wbias = 1.5 * t[k].unwrap().mdb[1];
        let l3 = non_centrality(0.05, 0.8, 3.0);
        let p3 = ncx2_sf(chi2_upper_quantile(0.05, 3.0), 3.0, 2.25 * l3);
        let l1 = non_centrality(0.05, 0.8, 1.0);
        let p1 = ncx2_sf(chi2_upper_quantile(0.05, 1.0), 1.0, 2.25 * l1);
        assert!(
            (l3 - 10.90).abs() < 0.01 && (p3 - 0.992).abs() < 0.001,
            "{l3} {p3}"
        );
        assert!(
            (l1 - 7.849).abs() < 0.001 && (p1 - 0.987).abs() < 0.001,
            "{l1} {p1}"
        );
        let trials = 2000;
        let mut rng = StdRng::seed_from_u64(23);
        let (mut hits3, mut hits1) = (0, 0);
        for _ in 0..trials {
            let mut a = noisy(&s.a, &s.cov_a, &mut rng);
            let b = noisy(&s.b, &s.cov_b, &mut rng);
            let mut a1 = a.clone();
            for c in 0..3 {
                a[k][c] += bias[c];
            }
            a1[k][1] += wbias;
            let t = test_adjustment(&adjust(&a, &b, &options(&s)).unwrap(), &o)
                .unwrap()
                .1;
            hits3 += t[k].unwrap().rejected as usize;
            let t1 = test_adjustment(&adjust(&a1, &b, &options(&s)).unwrap(), &o)
                .unwrap()
                .1[k]
                .unwrap();
            hits1 += (t1.w[1].abs() > t1.w_critical) as usize;
        }
        within(hits3, trials, p3, "3-D test at 1.5 MDB3");
        within(hits1, trials, p1, "w-test at 1.5 MDB");
    }

    #[test]
    fn snooping_removes_a_planted_blunder_and_logs_every_round() {
        let s = scene();
        let mut rng = StdRng::seed_from_u64(24);
        let mut a = noisy(&s.a, &s.cov_a, &mut rng);
        let b = noisy(&s.b, &s.cov_b, &mut rng);
        a[2][0] += 1.0; // 1 mm, some 40 σ
        let r = snoop(&a, &b, &options(&s), &TestOptions::default()).unwrap();
        assert_eq!(r.removed, vec![2]);
        assert_eq!(r.end, SnoopEnd::Clean);
        assert_eq!(r.steps.len(), 2);
        assert!(r.steps[0].removed && r.steps[0].point == Some(2));
        assert!(r.steps[0].statistic > r.steps[0].critical);
        assert_eq!(r.steps[0].redundancy, r.steps[1].redundancy + 3);
        assert!(!r.steps[1].removed && r.steps[1].statistic <= r.steps[1].critical);
        assert!(!r.adjustment.in_fit[2] && r.tests[2].is_none());
        assert!(r.global.passed);
        // The last round is the returned fit.
        assert_eq!(r.steps[1].omega, r.adjustment.omega);
    }

    #[test]
    fn snooping_stops_when_the_redundancy_runs_out() {
        // Four points, 7 parameters: r = 5; two blunders, the second cannot be taken out.
        let s = scene();
        let (a4, b4) = (&s.a[..4], &s.b[..4]);
        let mut a = a4.to_vec();
        a[0][2] += 2.0;
        a[1][1] -= 3.0;
        let o = AdjustOptions {
            cov_a: Some(&s.cov_a[..4]),
            cov_b: Some(&s.cov_b[..4]),
            ..AdjustOptions::default()
        };
        let r = snoop(&a, b4, &o, &TestOptions::default()).unwrap();
        assert_eq!(r.removed.len(), 1);
        assert_eq!(r.end, SnoopEnd::RedundancyExhausted);
        let last = r.steps.last().unwrap();
        assert!(!last.removed && last.statistic > last.critical && last.redundancy == 2);
        // No blunder: one round, nothing removed.
        let clean = snoop(a4, b4, &o, &TestOptions::default()).unwrap();
        assert_eq!((clean.steps.len(), clean.end), (1, SnoopEnd::Clean));
        assert!(snoop(
            a4,
            b4,
            &o,
            &TestOptions {
                beta: 2.0,
                ..TestOptions::default()
            }
        )
        .is_err());
    }
}
