//! The statistics that decide: the global test of an adjustment and, per common point, Baarda's
//! w-test of each coordinate, a 3-D outlier test, and the minimal detectable biases (MDB).
//!
//! The inputs are what an adjustment gives per point `i`: the residual `ê_i`, its weight
//! `P_i = C_i⁻¹` and the cofactor `Q_ê_i` of the residual, for an a-priori σ0 = 1. Weights are
//! block-diagonal across points, so a bias in point `i` is tested with point `i`'s blocks only.
//!
//! # σ0 known (uncertainties given, a-priori σ0 = 1)
//!
//! * Global test: `Ω = Σ êᵀPê ~ χ²(r)`; rejected when `Ω > χ²_{1−α}(r)`.
//! * w-test of coordinate `k` (`c` the unit vector): `w = cᵀPê / √(cᵀPQ_êPc) ~ N(0, 1)`,
//!   rejected when `|w| > √χ²_{1−α0}(1)`.
//! * 3-D test: with a bias `∇` of point `i` estimated, `∇̂ = (PQ_êP)⁻¹Pê` and
//!   `T = ∇̂ᵀ(PQ_êP)∇̂ = êᵀP(PQ_êP)⁻¹Pê ~ χ²(3)`, rejected when `T > χ²_{1−α0}(3)`. It is the
//!   decrease of Ω when the point's bias is estimated (`Ω = Ω_∇ + T`).
//!
//! # σ0 estimated (no uncertainties: unit weights, σ0 unknown)
//!
//! Dividing by σ̂0 from all points (Pope's τ) puts the tested point's own residual in the
//! denominator. Instead each test divides by the *leave-one-out* variance, the Ω of the model
//! with the bias estimated, `σ̂²_(i) = (Ω − T)/(r − m)`, which is independent of `T` under H0.
//! So, exactly, `w/σ̂_(i) ~ t(r − 1)` (critical value `√F_{1−α0}(1, r − 1)`) and
//! `T/(m·σ̂²_(i)) ~ F(m, r − m)`; no τ table is needed. The global test is not defined then
//! ([`GlobalTest::tested`] is false).
//!
//! # Minimal detectable bias
//!
//! A bias `∇` shifts the 3-D test's statistic by the non-centrality `λ = ∇ᵀ(PQ_êP)∇/σ0²`.
//! `λ0` is solved from α0, β and the test's degrees of freedom (see
//! [`non_centrality`]; its F analogue when σ0 is estimated), so
//!
//! * the MDB of coordinate `k` is `σ0·√(λ0(1) / (cᵀPQ_êPc))`;
//! * the 3-D MDB is the longest bias that is still detected with power only β: the biases with
//!   `λ = λ0(3)` form an ellipsoid whose longest semi-axis lies along the eigenvector of
//!   `PQ_êP` with the least eigenvalue μ, `MDB3 = σ0·√(λ0(3)/μ)`.
//!
//! σ0 is 1 when known, σ̂0 when estimated.
//!
//! # Points controlled by nothing
//!
//! In whitened coordinates (`P = UUᵀ`, `u = Uᵀê`) the residual's cofactor is `R = UᵀQ_êU`, with
//! eigenvalues in `[0, 1]`: the redundancy of each direction. Directions whose eigenvalue is at
//! most [`REDUNDANCY_FLOOR`] are not checked by the other points at all. The 3-D test then runs
//! on the controlled directions only (`T = uᵀR⁺u ~ χ²(m)`, `m` = [`PointTest::t3_dof`] < 3), and
//! the 3-D MDB is infinite. A coordinate with `cᵀPQ_êPc ≤ floor·cᵀPc` has no w-test: its `w` and
//! standardized residual are NaN, [`PointTest::controlled`] says so, and its MDB is infinite.
//!
//! ```
//! use procrustes::testing::{global_test, TestOptions};
//! let g = global_test(12.0, 10, &TestOptions::default())?;
//! assert!(g.passed && (g.critical - 18.307).abs() < 1e-3);
//! # Ok::<(), procrustes::Error>(())
//! ```

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::distributions::{
    chi2_sf, chi2_upper_quantile, f_sf, f_upper_quantile, non_centrality, non_centrality_f,
};
use crate::{Adjustment, Error};

type Cov3 = [[f64; 3]; 3];

/// Below this redundancy (of a whitened direction, in `[0, 1]`) a direction counts as
/// controlled by nothing: its MDB would exceed 1000 σ.
pub const REDUNDANCY_FLOOR: f64 = 1e-6;

/// Significance levels and power of the tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TestOptions {
    /// Level of the global test.
    pub alpha: f64,
    /// Level of each point's tests (w and 3-D).
    pub alpha0: f64,
    /// Power at which the MDB are stated.
    pub beta: f64,
    /// True when uncertainties were given (a-priori σ0 = 1); false when σ0 is estimated.
    pub sigma0_known: bool,
}

impl Default for TestOptions {
    /// α = 5 %, α0 = 0.1 %, β = 80 %, σ0 known.
    fn default() -> Self {
        TestOptions {
            alpha: 0.05,
            alpha0: 0.001,
            beta: 0.80,
            sigma0_known: true,
        }
    }
}

impl TestOptions {
    /// Checks that the levels are probabilities and β > α0.
    ///
    /// # Errors
    /// [`Error::InvalidTestOption`] naming the option, [`Error::PowerBelowLevel`].
    pub fn validate(&self) -> Result<(), Error> {
        for (option, value) in [
            ("alpha", self.alpha),
            ("alpha0", self.alpha0),
            ("beta", self.beta),
        ] {
            if !(value > 0.0 && value < 1.0) {
                return Err(Error::InvalidTestOption { option, value });
            }
        }
        if self.beta <= self.alpha0 {
            return Err(Error::PowerBelowLevel {
                beta: self.beta,
                alpha0: self.alpha0,
            });
        }
        Ok(())
    }
}

/// The global (variance factor) test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlobalTest {
    /// `Ω = Σ eᵀPe` over the fit.
    pub omega: f64,
    /// `r`.
    pub redundancy: usize,
    /// `σ̂0 = √(Ω/r)`.
    pub sigma0: f64,
    /// The test statistic Ω, `χ²(r)` under H0.
    pub statistic: f64,
    /// `χ²_{1−α}(r)`; NaN when not tested.
    pub critical: f64,
    /// `P(χ²(r) > Ω)`; NaN when not tested.
    pub p_value: f64,
    /// `Ω ≤ critical`; true when not tested (nothing was rejected).
    pub passed: bool,
    /// False when σ0 is estimated: there is no a-priori σ0 to test against.
    pub tested: bool,
}

/// The tests of one common point in the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTest {
    /// Baarda's w per coordinate (σ0 known), or the studentized `w/σ̂_(i)` (σ0 estimated);
    /// NaN where the coordinate is not controlled.
    pub w: [f64; 3],
    /// `√χ²_{1−α0}(1)`, or `√F_{1−α0}(1, r − 1)`.
    pub w_critical: f64,
    /// `ê_k/(σ0·√Q_ê,kk)`, descriptive (it is w when P is diagonal); NaN where not controlled.
    pub standardized: [f64; 3],
    /// The 3-D statistic, `T` (χ²(m)) or `T/(m·σ̂²_(i))` (F(m, r − m)); NaN when undefined.
    pub t3: f64,
    /// Its critical value at α0.
    pub t3_critical: f64,
    /// Degrees of freedom `m` of the 3-D test: the directions the other points control.
    pub t3_dof: usize,
    /// `P(statistic > t3)` under H0.
    pub p_value: f64,
    /// The 3-D test rejects the point (`t3 > t3_critical`).
    pub rejected: bool,
    /// MDB per coordinate, in length units; infinite where not controlled.
    pub mdb: [f64; 3],
    /// Longest bias detected only with power β, along the weakest direction; infinite when a
    /// direction is not controlled.
    pub mdb3: f64,
    /// Redundancy numbers `diag(Q_ê·P)`.
    pub redundancy: [f64; 3],
    /// Whether each coordinate has a w-test.
    pub controlled: [bool; 3],
}

/// The global test of an adjustment with weighted square sum `omega` and redundancy `r`.
///
/// # Errors
/// Invalid options; [`Error::ZeroRedundancy`] when `r = 0`; [`Error::InvalidOmega`] when Ω is
/// negative or not finite.
pub fn global_test(
    omega: f64,
    redundancy: usize,
    options: &TestOptions,
) -> Result<GlobalTest, Error> {
    options.validate()?;
    if redundancy == 0 {
        return Err(Error::ZeroRedundancy);
    }
    if !(omega >= 0.0 && omega.is_finite()) {
        return Err(Error::InvalidOmega { omega });
    }
    let r = redundancy as f64;
    let sigma0 = (omega / r).sqrt();
    let (critical, p_value, passed) = if options.sigma0_known {
        let c = chi2_upper_quantile(options.alpha, r);
        (c, chi2_sf(omega, r), omega <= c)
    } else {
        (f64::NAN, f64::NAN, true)
    };
    Ok(GlobalTest {
        omega,
        redundancy,
        sigma0,
        statistic: omega,
        critical,
        p_value,
        passed,
        tested: options.sigma0_known,
    })
}

fn mat(c: &Cov3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| c[i][j])
}

/// Critical values and λ0 of an `m`-dimensional test (`m` = 1, 2, 3; index `m − 1`).
#[derive(Clone, Copy)]
struct Thresholds {
    critical: f64,
    lambda0: f64,
}

fn thresholds(m: usize, redundancy: usize, options: &TestOptions) -> Thresholds {
    let (a0, b) = (options.alpha0, options.beta);
    let mf = m as f64;
    if options.sigma0_known {
        Thresholds {
            critical: chi2_upper_quantile(a0, mf),
            lambda0: non_centrality(a0, b, mf),
        }
    } else if redundancy > m {
        let d2 = (redundancy - m) as f64;
        Thresholds {
            critical: f_upper_quantile(a0, mf, d2),
            lambda0: non_centrality_f(a0, b, mf, d2),
        }
    } else {
        Thresholds {
            critical: f64::NAN,
            lambda0: f64::NAN,
        }
    }
}

/// The tests of every point: `None` for points out of the fit.
///
/// `residuals`, `weights` (`P_i`), `cofactors` (`Q_ê_i`) and `in_fit` are per point, as an
/// adjustment gives them; `omega` and `redundancy` are the fit's.
///
/// # Errors
/// Invalid options; [`Error::TestInputMismatch`] when the lists differ in length;
/// [`Error::ZeroRedundancy`]; [`Error::Numerical`] when a point in the fit has a weight that
/// is not positive definite or a non-finite residual or cofactor.
pub fn point_tests(
    residuals: &[[f64; 3]],
    weights: &[Cov3],
    cofactors: &[Cov3],
    in_fit: &[bool],
    omega: f64,
    redundancy: usize,
    options: &TestOptions,
) -> Result<Vec<Option<PointTest>>, Error> {
    options.validate()?;
    let n = residuals.len();
    for found in [weights.len(), cofactors.len(), in_fit.len()] {
        if found != n {
            return Err(Error::TestInputMismatch { found, points: n });
        }
    }
    if redundancy == 0 {
        return Err(Error::ZeroRedundancy);
    }
    if !(omega >= 0.0 && omega.is_finite()) {
        return Err(Error::InvalidOmega { omega });
    }
    let th: [Thresholds; 3] = core::array::from_fn(|k| thresholds(k + 1, redundancy, options));
    let sigma0 = if options.sigma0_known {
        1.0
    } else {
        (omega / redundancy as f64).sqrt()
    };
    let ctx = Context {
        th,
        sigma0,
        omega,
        redundancy,
        known: options.sigma0_known,
    };
    (0..n)
        .map(|i| {
            if in_fit[i] {
                ctx.point(&residuals[i], &weights[i], &cofactors[i])
                    .map(Some)
            } else {
                Ok(None)
            }
        })
        .collect()
}

struct Context {
    th: [Thresholds; 3],
    sigma0: f64,
    omega: f64,
    redundancy: usize,
    known: bool,
}

impl Context {
    fn point(&self, e: &[f64; 3], p: &Cov3, q: &Cov3) -> Result<PointTest, Error> {
        let bad = Error::Numerical {
            what: "a point's weight, residual or cofactor is not usable for its tests",
        };
        let finite = e.iter().chain(p.iter().flatten()).chain(q.iter().flatten());
        if !finite.into_iter().all(|x| x.is_finite()) {
            return Err(bad);
        }
        let (e, p, q) = (Vector3::from(*e), mat(p), mat(q));
        let p = (p + p.transpose()) * 0.5;
        let q = (q + q.transpose()) * 0.5;
        let u_mat = p.cholesky().ok_or(bad.clone())?.l();
        let pe = p * e;
        let pqp = p * q * p;
        let qp = q * p;
        let r = self.redundancy as f64;
        let w_th = self.th[0];
        let w_critical = w_th.critical.sqrt();
        let mut w = [f64::NAN; 3];
        let mut standardized = [f64::NAN; 3];
        let mut mdb = [f64::INFINITY; 3];
        let mut controlled = [false; 3];
        for k in 0..3 {
            let d = pqp[(k, k)];
            if d.is_nan() || d <= REDUNDANCY_FLOOR * p[(k, k)] {
                continue;
            }
            controlled[k] = true;
            let wk = pe[k] / d.sqrt();
            w[k] = if self.known {
                wk
            } else {
                studentize(wk, self.omega, r)
            };
            standardized[k] = e[k] / (q[(k, k)].max(0.0).sqrt() * self.sigma0);
            mdb[k] = self.sigma0 * (w_th.lambda0 / d).sqrt();
        }
        // The 3-D test in whitened coordinates: u = Uᵀe, R = UᵀQU, T = uᵀR⁺u.
        let u = u_mat.transpose() * e;
        let rw = u_mat.transpose() * q * u_mat;
        let eig = SymmetricEigen::new((rw + rw.transpose()) * 0.5);
        let mut t = 0.0;
        let mut m = 0;
        for k in 0..3 {
            if eig.eigenvalues[k] > REDUNDANCY_FLOOR {
                t += eig.eigenvectors.column(k).dot(&u).powi(2) / eig.eigenvalues[k];
                m += 1;
            }
        }
        let (t3, t3_critical, p_value) = if m == 0 {
            (f64::NAN, f64::NAN, f64::NAN)
        } else {
            let c = self.th[m - 1].critical;
            let mf = m as f64;
            if self.known {
                (t, c, chi2_sf(t, mf))
            } else if self.redundancy > m {
                let s2 = (self.omega - t).max(0.0) / (r - mf);
                let f = t / (mf * s2);
                (f, c, f_sf(f, mf, r - mf))
            } else {
                (f64::NAN, f64::NAN, f64::NAN)
            }
        };
        let mdb3 = if m == 3 {
            let mu = SymmetricEigen::new((pqp + pqp.transpose()) * 0.5)
                .eigenvalues
                .min();
            self.sigma0 * (self.th[2].lambda0 / mu).sqrt()
        } else {
            f64::INFINITY
        };
        Ok(PointTest {
            w,
            w_critical,
            standardized,
            t3,
            t3_critical,
            t3_dof: m,
            p_value,
            rejected: t3 > t3_critical,
            mdb,
            mdb3,
            redundancy: [qp[(0, 0)], qp[(1, 1)], qp[(2, 2)]],
            controlled,
        })
    }
}

/// `w/σ̂_(i)` with the leave-one-out variance `(Ω − w²)/(r − 1)`; NaN when `r < 2`.
fn studentize(w: f64, omega: f64, r: f64) -> f64 {
    if r < 2.0 {
        return f64::NAN;
    }
    let s2 = (omega - w * w).max(0.0) / (r - 1.0);
    w / s2.sqrt()
}

/// The global and point tests of an adjustment.
///
/// # Errors
/// As [`global_test`] and [`point_tests`].
pub fn test_adjustment(
    adjustment: &Adjustment,
    options: &TestOptions,
) -> Result<(GlobalTest, Vec<Option<PointTest>>), Error> {
    let global = global_test(adjustment.omega, adjustment.redundancy, options)?;
    let tests = point_tests(
        &adjustment.residuals,
        &adjustment.weights,
        &adjustment.residual_cofactors,
        &adjustment.in_fit,
        adjustment.omega,
        adjustment.redundancy,
        options,
    )?;
    Ok((global, tests))
}

/// The point whose 3-D test is largest relative to its critical value, `t3/t3_critical`
/// (undefined tests are skipped; the first of equals wins).
pub fn largest(tests: &[Option<PointTest>]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, t) in tests.iter().enumerate() {
        let Some(t) = t else { continue };
        let ratio = t.t3 / t.t3_critical;
        if ratio.is_nan() {
            continue;
        }
        if best.is_none_or(|(_, b)| ratio > b) {
            best = Some((i, ratio));
        }
    }
    best.map(|(i, _)| i)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{rngs::StdRng, Rng, SeedableRng};
    use rand_distr::StandardNormal;

    /// The simplest adjustment with the same structure: `n` points measure one 3-D position `x`
    /// with covariances `C_i`, `x̂ = (ΣP)⁻¹ΣP·a`, `ê_i = x̂ − a_i`, `Q_ê_i = C_i − (ΣP)⁻¹`,
    /// `r = 3(n − 1)`. Returns residuals, weights, cofactors and Ω.
    pub(crate) struct MeanFit {
        pub e: Vec<[f64; 3]>,
        pub p: Vec<Cov3>,
        pub q: Vec<Cov3>,
        pub omega: f64,
        pub r: usize,
    }

    fn cov(m: &Matrix3<f64>) -> Cov3 {
        core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
    }

    pub(crate) fn mean_fit(a: &[[f64; 3]], c: &[Matrix3<f64>]) -> MeanFit {
        let p: Vec<Matrix3<f64>> = c.iter().map(|c| c.try_inverse().unwrap()).collect();
        let n_mat: Matrix3<f64> = p.iter().sum();
        let qx = n_mat.try_inverse().unwrap();
        let rhs: Vector3<f64> = p.iter().zip(a).map(|(p, a)| p * Vector3::from(*a)).sum();
        let x = qx * rhs;
        let e: Vec<Vector3<f64>> = a.iter().map(|a| x - Vector3::from(*a)).collect();
        let omega = e
            .iter()
            .zip(&p)
            .map(|(e, p)| (e.transpose() * p * e)[0])
            .sum();
        MeanFit {
            e: e.iter().map(|e| [e[0], e[1], e[2]]).collect(),
            p: p.iter().map(cov).collect(),
            q: c.iter().map(|c| cov(&(c - qx))).collect(),
            omega,
            r: 3 * (a.len() - 1),
        }
    }

    fn covariances(n: usize, rng: &mut StdRng) -> Vec<Matrix3<f64>> {
        (0..n)
            .map(|_| {
                let m = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                m * m.transpose() + Matrix3::identity() * 0.2
            })
            .collect()
    }

    fn draw(c: &[Matrix3<f64>], rng: &mut StdRng) -> Vec<[f64; 3]> {
        c.iter()
            .map(|c| {
                let l = c.cholesky().unwrap().l();
                let z = Vector3::from_fn(|_, _| rng.sample(StandardNormal));
                let v = l * z;
                [v[0], v[1], v[2]]
            })
            .collect()
    }

    fn tests_of(f: &MeanFit, o: &TestOptions) -> Vec<PointTest> {
        let in_fit = vec![true; f.e.len()];
        point_tests(&f.e, &f.p, &f.q, &in_fit, f.omega, f.r, o)
            .unwrap()
            .into_iter()
            .map(Option::unwrap)
            .collect()
    }

    #[test]
    fn global_test_against_the_chi2_table() {
        let o = TestOptions::default();
        let g = global_test(20.0, 10, &o).unwrap();
        assert!(!g.passed && g.tested);
        assert!((g.critical - 18.307).abs() < 5e-4);
        assert!((g.sigma0 - 2f64.sqrt()).abs() < 1e-15);
        assert!((g.p_value - chi2_sf(20.0, 10.0)).abs() < 1e-15);
        let u = global_test(
            20.0,
            10,
            &TestOptions {
                sigma0_known: false,
                ..o
            },
        )
        .unwrap();
        assert!(u.passed && !u.tested && u.critical.is_nan());
        assert_eq!(global_test(1.0, 0, &o), Err(Error::ZeroRedundancy));
        assert!(matches!(
            global_test(-1.0, 3, &o),
            Err(Error::InvalidOmega { .. })
        ));
        let bad = TestOptions { alpha0: 1.0, ..o };
        assert_eq!(
            global_test(1.0, 3, &bad),
            Err(Error::InvalidTestOption {
                option: "alpha0",
                value: 1.0
            })
        );
        let weak = TestOptions { beta: 0.0005, ..o };
        assert!(matches!(
            weak.validate(),
            Err(Error::PowerBelowLevel { .. })
        ));
    }

    #[test]
    fn w_is_the_standardized_residual_for_diagonal_weights() {
        let a = [
            [0.1, -0.2, 0.05],
            [0.0, 0.3, -0.1],
            [-0.2, 0.0, 0.2],
            [0.15, 0.1, 0.0],
        ];
        let c: Vec<Matrix3<f64>> = (0..4)
            .map(|i| Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 0.5 + i as f64)))
            .collect();
        let f = mean_fit(&a, &c);
        let t = tests_of(&f, &TestOptions::default());
        for (ti, (e, q)) in t.iter().zip(f.e.iter().zip(&f.q)) {
            for k in 0..3 {
                let s = e[k] / q[k][k].sqrt();
                assert!((ti.w[k] - s).abs() < 1e-12 * s.abs().max(1.0));
                assert!((ti.standardized[k] - s).abs() < 1e-12 * s.abs().max(1.0));
            }
            assert!(
                (ti.w_critical - 3.290_527).abs() < 1e-6,
                "{}",
                ti.w_critical
            );
        }
        let total: f64 = t.iter().flat_map(|t| t.redundancy).sum();
        assert!((total - f.r as f64).abs() < 1e-12);
    }

    #[test]
    fn the_3d_statistic_is_the_drop_in_omega_when_the_point_is_left_out() {
        // For the linear mean model, estimating a point's bias is leaving it out.
        let mut rng = StdRng::seed_from_u64(3);
        let c = covariances(6, &mut rng);
        let a = draw(&c, &mut rng);
        let f = mean_fit(&a, &c);
        let t = tests_of(&f, &TestOptions::default());
        let o = TestOptions {
            sigma0_known: false,
            ..TestOptions::default()
        };
        let ts = tests_of(&f, &o);
        for i in 0..6 {
            let (mut a2, mut c2) = (a.clone(), c.clone());
            a2.remove(i);
            c2.remove(i);
            let without = mean_fit(&a2, &c2).omega;
            let drop = f.omega - without;
            assert!((t[i].t3 - drop).abs() < 1e-10 * drop.max(1.0), "{i}");
            assert_eq!(t[i].t3_dof, 3);
            // σ0 estimated: F = T/3 over the leave-one-out variance Ω_(i)/(r − 3).
            let fstat = drop / 3.0 / (without / (f.r - 3) as f64);
            assert!((ts[i].t3 - fstat).abs() < 1e-9 * fstat, "{i}");
            assert!((ts[i].t3_critical - f_upper_quantile(0.001, 3.0, 12.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn a_bias_of_one_mdb_moves_the_statistic_by_exactly_lambda0() {
        let mut rng = StdRng::seed_from_u64(5);
        let c = covariances(5, &mut rng);
        let zero = vec![[0.0; 3]; 5];
        let f0 = mean_fit(&zero, &c);
        let o = TestOptions::default();
        let t0 = tests_of(&f0, &o);
        let l1 = non_centrality(0.001, 0.8, 1.0);
        let l3 = non_centrality(0.001, 0.8, 3.0);
        for k in 0..3 {
            // A bias of the MDB on coordinate k of point 2 (a_i = x + noise + ∇ ⇒ ê shifts by −∇).
            let mut a = zero.clone();
            a[2][k] = t0[2].mdb[k];
            let f = mean_fit(&a, &c);
            let w = tests_of(&f, &o)[2].w[k];
            assert!((w.abs() - l1.sqrt()).abs() < 1e-10, "{w}");
        }
        // Along the weakest direction, a bias of MDB3 gives T = λ0(3).
        let pqp = mat(&f0.p[2]) * mat(&f0.q[2]) * mat(&f0.p[2]);
        let eig = SymmetricEigen::new(pqp);
        let k = eig.eigenvalues.imin();
        let dir = eig.eigenvectors.column(k) * t0[2].mdb3;
        let mut a = zero.clone();
        a[2] = [dir[0], dir[1], dir[2]];
        let t = tests_of(&mean_fit(&a, &c), &o)[2];
        assert!((t.t3 - l3).abs() < 1e-9 * l3, "{} {l3}", t.t3);
        // Any other direction of the same length is detected better.
        let mut a = zero;
        a[2] = [t0[2].mdb3, 0.0, 0.0];
        assert!(tests_of(&mean_fit(&a, &c), &o)[2].t3 >= l3 * (1.0 - 1e-9));
    }

    #[test]
    fn an_uncontrolled_direction_is_flagged_not_divided_by_zero() {
        // Points 1 and 2 barely know z (variance 1e12), so the mean's z rests on point 0 alone
        // and point 0's z residual has no redundancy.
        let c = vec![
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0)),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1e12)),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1e12)),
        ];
        let a = [[0.1, 0.2, 0.3], [-0.1, 0.0, 0.5], [0.0, -0.2, -0.4]];
        let f = mean_fit(&a, &c);
        let t = tests_of(&f, &TestOptions::default());
        assert!(!t[0].controlled[2] && t[0].w[2].is_nan() && t[0].mdb[2].is_infinite());
        assert!(t[0].controlled[0] && t[0].w[0].is_finite());
        assert_eq!(t[0].t3_dof, 2);
        assert!(t[0].mdb3.is_infinite() && t[0].t3.is_finite());
        assert!((t[0].t3_critical - chi2_upper_quantile(0.001, 2.0)).abs() < 1e-12);
    }

    #[test]
    fn mismatched_inputs_and_out_of_fit_points() {
        let o = TestOptions::default();
        let one = [[0.0; 3]];
        let i3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(
            point_tests(&one, &[], &[i3], &[true], 1.0, 3, &o),
            Err(Error::TestInputMismatch {
                found: 0,
                points: 1
            })
        );
        let r = point_tests(&one, &[i3], &[i3], &[false], 1.0, 3, &o).unwrap();
        assert_eq!(r, vec![None]);
        assert_eq!(largest(&r), None);
        let neg = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(
            point_tests(&one, &[neg], &[i3], &[true], 1.0, 3, &o),
            Err(Error::Numerical { .. })
        ));
    }

    /// A Monte Carlo of the mean model (the adjustment's own Monte Carlo is in `snooping`):
    /// 4000 trials of 6 points, α0 = 5 % so that the false-alarm rate is measurable.
    #[test]
    fn monte_carlo_rates_of_the_point_tests() {
        let trials = 4000;
        let mut rng = StdRng::seed_from_u64(11);
        let c = covariances(6, &mut rng);
        let o = TestOptions {
            alpha0: 0.05,
            ..TestOptions::default()
        };
        let ou = TestOptions {
            sigma0_known: false,
            ..o
        };
        let (mut w_hits, mut t_hits, mut tu_hits, mut wu_hits) = (0, 0, 0, 0);
        let mut detect = 0;
        let zero = mean_fit(&[[0.0; 3]; 6], &c);
        let t0 = tests_of(&zero, &o)[1];
        let pqp = mat(&zero.p[1]) * mat(&zero.q[1]) * mat(&zero.p[1]);
        let eig = SymmetricEigen::new(pqp);
        let dir = eig.eigenvectors.column(eig.eigenvalues.imin()) * (1.5 * t0.mdb3);
        for _ in 0..trials {
            let mut a = draw(&c, &mut rng);
            let f = mean_fit(&a, &c);
            let t = tests_of(&f, &o);
            w_hits += (t[0].w[0].abs() > t[0].w_critical) as usize;
            t_hits += t[0].rejected as usize;
            let tu = tests_of(&f, &ou);
            tu_hits += tu[0].rejected as usize;
            wu_hits += (tu[0].w[1].abs() > tu[0].w_critical) as usize;
            for k in 0..3 {
                a[1][k] += dir[k];
            }
            detect += tests_of(&mean_fit(&a, &c), &o)[1].rejected as usize;
        }
        let n = trials as f64;
        let within = |hits: usize, p: f64, what: &str| {
            let rate = hits as f64 / n;
            let sd = (p * (1.0 - p) / n).sqrt();
            assert!(
                (rate - p).abs() < 4.0 * sd,
                "{what}: {rate} against {p} ± {sd}"
            );
        };
        within(w_hits, 0.05, "w false alarms");
        within(t_hits, 0.05, "3-D false alarms");
        within(tu_hits, 0.05, "3-D F false alarms");
        within(wu_hits, 0.05, "studentized w false alarms");
        // 1.5 × MDB3 along the weakest direction: λ = 2.25·λ0(3), power ncx2_sf(c, 3, 2.25λ0).
        let l0 = non_centrality(0.05, 0.8, 3.0);
        let power = crate::distributions::ncx2_sf(chi2_upper_quantile(0.05, 3.0), 3.0, 2.25 * l0);
        assert!(power > 0.98);
        within(detect, power, "detection at 1.5 MDB3");
    }
}
