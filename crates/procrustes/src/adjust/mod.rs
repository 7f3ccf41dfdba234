//! The rigorous adjustment of a station move with errors in both frames: a Gauss–Helmert model
//! (weighted total least squares), with any of the 7 parameters held.
//!
//! # Model
//!
//! Common point `i` is measured as `aᵢ` in the reference frame A with covariance `C_Aᵢ` and as
//! `bᵢ` in B with `C_Bᵢ` (either may be 0, exact). The transform `B → A` is
//!
//! ```text
//! a = S·R·(b − c_B) + c_A + t,     R = Rx(εX)·Ry(εY)·Rz(εZ),     T = c_A + t − S·R·c_B
//! ```
//!
//! with parameters `x = (tx, ty, tz, εX, εY, εZ, S)` (length, degrees, factor) and a centre
//! ([`Centre`]) for the translation. Eliminating the corrections of both frames, the
//! adjustment minimises over the points in the fit
//!
//! ```text
//! Ω(x) = Σ eᵢᵀ·Cᵢ⁻¹·eᵢ,     eᵢ = S·R·bᵢ + T − aᵢ,     Cᵢ = C_Aᵢ + S²·R·C_Bᵢ·Rᵀ.
//! ```
//!
//! # Iteration
//!
//! Each step is the Gauss–Helmert step: with `λᵢ = Cᵢ⁻¹·eᵢ` and the adjusted B coordinates
//! `b̂ᵢ = bᵢ − S·C_Bᵢ·Rᵀ·λᵢ`, the Jacobian `Jᵢ = ∂eᵢ/∂x` is taken at `b̂ᵢ`, and
//! `(Σ Jᵢᵀ·Cᵢ⁻¹·Jᵢ)·dx = −Σ Jᵢᵀ·λᵢ`. Because `eᵢ` is linear in the observations, `Σ Jᵢᵀ·λᵢ`
//! at `b̂ᵢ` is exactly `½∇Ω`, including the change of the weights with S and R; taking `Jᵢ` at
//! the measured `bᵢ` instead (plain re-weighted Gauss–Newton) would stop short of the minimum
//! by O(σ_B²/spread²), exactly the size of the scale effect below. Held parameters are removed
//! from the normal equations (their rows and columns become the identity, their step is 0), so
//! they keep their value exactly and the redundancy is `r = 3·n_fit − free`.
//!
//! With all three angles free, the angle part of a step is a small rotation ω about A's axes,
//! `R ← exp([ω]×)·R`, and the Cardan angles are read from R; their cofactor is
//! `E⁻¹·Q_ωω·E⁻ᵀ` at the solution. So the iterations are the same at any orientation, gimbal
//! lock included (only the angles' cofactor is undefined exactly there, an
//! [`Error::Numerical`]). With an angle held the steps are in the Cardan angles themselves.
//!
//! The normal equations are formed for the parameters about the centroid of the points in the
//! fit, `z = G·x` (the translation there, the same angles and scale), where they are well
//! conditioned whatever the centre: with geocentric coordinates and the origin as centre, `t`
//! and the angles are correlated to 1 − 10⁻¹², which would cost 4 digits of `Q_xx` if the
//! equations were formed and inverted in `x`. With the translation free, `dx = G⁻¹·dz` and
//! `Q_xx = G⁻¹·Q_zz·G⁻ᵀ`; with part of it held the held constraint is mapped into z instead.
//!
//! The start is closed form (see the `start` module): the Procrustes fit weighted by
//! `3/tr(C_Aᵢ + C_Bᵢ)`, with held angles put in place after it, or a 2-D Procrustes start when
//! εX and εY are held.
//!
//! **Convergence test.** With `L` the largest of the coordinate magnitudes `|aᵢ|` and the levers
//! `S·|bᵢ − c_B|` of the points in the fit, and `ρ_B = max |bᵢ − c_B|`, a step has converged
//! when no parameter moves a point by more than `10⁻¹²·L`:
//!
//! ```text
//! |dtₖ| ≤ 10⁻¹²·L,   |dεₖ|·(π/180)·S·ρ_B ≤ 10⁻¹²·L,   |dS|·ρ_B ≤ 10⁻¹²·L.
//! ```
//!
//! That is about 10⁴ times the rounding of the coordinates themselves, and it implies that Ω is
//! stationary: `ΔΩ ≈ dxᵀ·N·dx` is then below 10⁻²⁴ of Ω's scale. (A relative test on ΔΩ itself
//! cannot be used: Ω's own rounding is about `n·ε·L/σ`, far above 10⁻¹⁵.) The result is taken at
//! the parameters after the first converged step, where the normal matrix is formed once more
//! for `Q_xx`. No convergence within [`AdjustOptions::max_iterations`] steps is
//! [`Error::NotConverged`], whose `change` is the last step in units of the tolerance. Steps
//! shrink by about `σ²/spread²` per iteration, so 2 to 4 steps are usual.
//!
//! # Precision
//!
//! `Q_xx = (Σ Jᵢᵀ·Cᵢ⁻¹·Jᵢ)⁻¹` at the solution is the cofactor of the parameters for σ0 = 1 (their
//! covariance when the given covariances are right, `σ̂0²·Q_xx` when only their ratios are). It is
//! conditional on the centre: with [`Centre::Centroid`] the centroids are taken as given points,
//! so `Q_tt` is the precision of the translation at that point. `Q_êᵢ = Cᵢ − Jᵢ·Q_xx·Jᵢᵀ` is the
//! cofactor of a residual in the fit, and its redundancy numbers `diag(Q_êᵢ·Cᵢ⁻¹)` sum to r.
//!
//! # Reductions
//!
//! - B exact and equal isotropic covariances in A: every `Cᵢ` is the same multiple of I, the
//!   weights do not depend on S or R, and the result is the closed-form [`fit`](crate::fit()).
//! - εX = εY = 0 held: `eᵢ = S·Rz·bᵢ + T − aᵢ` splits into the horizontal 2-D similarity and a
//!   height offset, coupled only through S. For isotropic weights εZ is the 2-D Procrustes angle
//!   `atan2(F_yx − F_xy, F_xx + F_yy)` (F the centred cross-covariance), which is independent of
//!   S, and `S = (F_xx + F_yy)·cos εZ + (F_yx − F_xy)·sin εZ + F_zz) / Σ|bᵢ − b̄|²` pools the
//!   horizontal and vertical spreads; with S held at 1 the height part is just `mean(a_z − b_z)`.
//!
//! # Scale with errors in both frames
//!
//! With isotropic `C_A = σ_A²·I` and `C_B = σ_B²·I`, every `Cᵢ = D(S)·I` with
//! `D = σ_A² + S²·σ_B²`, so `Ω = N/D` with N the sum of squared residuals. R and T are the
//! closed form's for any S, but `∂Ω/∂S = 0` now reads `2·tr_B·(S − S₀)·D = N·2S·σ_B²`, where
//! `S₀ = tr(Rᵀ·F)/tr_B` is the closed-form scale and `tr_B = Σ|bᵢ − b̄|²`:
//!
//! ```text
//! S = S₀ / (1 − σ_B²·Ω/tr_B),     so     S/S₀ − 1 ≈ σ_B²·Ω/tr_B ≈ σ_B²·r/tr_B > 0.
//! ```
//!
//! The scale rises by about `3σ_B²/ρ²` (ρ² the mean squared distance of B's points from their
//! centroid), whatever σ_A: it undoes the closed form's regression dilution, in which the noise
//! of B inflates `tr_B` by about `3(n − 1)·σ_B²`. For 10 µm in B over a 5 m spread that is
//! 1.2·10⁻¹¹, far below a tracker's scale; for 1 mm over 1 m it is 3 ppm.
//!
//! # Example
//!
//! ```
//! use procrustes::{adjust, AdjustOptions, Locks};
//! let b = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.1], [0.0, 8.0, -0.2], [5.0, 5.0, 3.0], [9.0, 7.0, 1.0]];
//! let a: Vec<[f64; 3]> = b.iter().map(|p| [p[0] + 1.0, p[1] - 2.0, p[2] + 0.5]).collect();
//! let cov = vec![[[1e-6, 0.0, 0.0], [0.0, 1e-6, 0.0], [0.0, 0.0, 4e-6]]; 5];
//! let options = AdjustOptions { cov_a: Some(&cov), cov_b: Some(&cov), locks: Locks::levelled(), ..Default::default() };
//! let adj = adjust(&a, &b, &options)?;
//! assert_eq!((adj.parameters[3], adj.parameters[4]), (0.0, 0.0));
//! assert!((adj.parameters[0] - 1.0).abs() < 1e-9 && (adj.parameters[6] - 1.0).abs() < 1e-12);
//! assert_eq!(adj.redundancy, 10);
//! # Ok::<(), procrustes::Error>(())
//! ```

mod covariance;
mod normals;
mod options;
mod problem;
mod result;
mod start;

pub use options::{AdjustOptions, Centre, Cov3, Locks, PARAMETER_COUNT, PARAMETER_NAMES};
pub use result::{transform_point, transform_points, Adjustment};

use normals::{accumulate, solve, RAD_PER_DEG};
use problem::{problem, Problem};
use result::{finish, Vec7};

use crate::similarity::{MAX_SCALE, MIN_SCALE};
use crate::Error;

/// A step below this, relative to the coordinates' size, has converged (see the module docs).
pub const CONVERGENCE_TOLERANCE: f64 = 1e-12;

/// Adjusts `B → A` rigorously with errors in both frames; see the [module docs](self).
///
/// # Errors
/// - [`Error::LengthMismatch`], [`Error::CovarianceCountMismatch`],
///   [`Error::InFitCountMismatch`] for lists of different sizes;
/// - [`Error::NonFinite`], [`Error::NonFiniteCovariance`], [`Error::AsymmetricCovariance`],
///   [`Error::NegativeCovariance`], [`Error::InvalidLock`], [`Error::CentreOutOfRange`] naming
///   the input;
/// - [`Error::TooFewPoints`], [`Error::AllWeightsZero`], [`Error::NoRedundancy`] when the
///   points in the fit do not outnumber the free parameters, and the closed-form start's errors
///   (fewer than 3 points, collinear points) when it is needed;
/// - [`Error::SingularCovariance`] for a point in the fit that is exact in both frames;
/// - [`Error::NotConverged`], and [`Error::Numerical`] when the free parameters are not
///   determined.
pub fn adjust(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    options: &AdjustOptions<'_>,
) -> Result<Adjustment, Error> {
    let p = problem(a, b, options)?;
    let mut state = start::start(&p, &options.locks)?;
    let levers = Levers::new(&p, state.x[6]);
    let mut iterations = 0;
    let mut converged = false;
    loop {
        let normals = accumulate(&p, &state)?;
        let solved = solve(&normals, &p.free)?;
        if converged {
            return finish(&p, &state, &solved, iterations);
        }
        let step = solved.dx;
        let change = levers.change(&step);
        if iterations == options.max_iterations {
            return Err(Error::NotConverged { iterations, change });
        }
        state = p.advance(&state, &step);
        iterations += 1;
        if !(MIN_SCALE..=MAX_SCALE).contains(&state.x[6]) {
            // Diverging: the data do not fit a similarity from this start.
            return Err(Error::NotConverged { iterations, change });
        }
        converged = change <= 1.0;
    }
}

/// What moves a point how far: the scales of the convergence test.
struct Levers {
    /// `10⁻¹²·L`.
    tolerance: f64,
    /// Distance a point moves per unit of each parameter.
    per_unit: [f64; PARAMETER_COUNT],
}

impl Levers {
    fn new(p: &Problem<'_>, scale: f64) -> Levers {
        let (mut coords, mut lever) = (0.0_f64, 0.0_f64);
        for i in p.fitted() {
            coords = coords.max(nalgebra::Vector3::from(p.a[i]).norm());
            lever = lever.max(p.lever(i).norm());
        }
        let size = coords.max(lever * scale).max(f64::MIN_POSITIVE);
        let turn = lever * scale * RAD_PER_DEG;
        Levers {
            tolerance: CONVERGENCE_TOLERANCE * size,
            per_unit: [1.0, 1.0, 1.0, turn, turn, turn, lever],
        }
    }

    /// The largest move of a point the step makes, in units of the tolerance.
    fn change(&self, step: &Vec7) -> f64 {
        (0..PARAMETER_COUNT)
            .map(|k| step[k].abs() * self.per_unit[k])
            .fold(0.0, f64::max)
            / self.tolerance
    }
}
