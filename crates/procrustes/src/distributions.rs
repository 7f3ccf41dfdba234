//! The distributions the tests need, written out so that the crate pulls in no statistics crate:
//! the regularised incomplete gamma and beta functions, and from them χ², F, non-central χ² and
//! non-central F, with quantiles found by root-finding.
//!
//! * `P(a, x)`, `Q(a, x) = 1 − P`: the power series for `x < a + 1`, otherwise the continued
//!   fraction (modified Lentz), each to a relative step of `1e-16`.
//! * `I_x(a, b)`: the continued fraction, on `x` or (by symmetry) on `1 − x` where it converges
//!   faster; both `I` and `1 − I` are returned so that either tail keeps its digits.
//! * `χ²(k)`: `P(k/2, x/2)`; `F(d1, d2)`: `I_y(d1/2, d2/2)` with `y = d1·x/(d1·x + d2)`.
//! * Non-central χ²(k, λ) and F(d1, d2, λ): Poisson mixtures with weights `e^{−λ/2}(λ/2)^j/j!`,
//!   summed outwards from the Poisson mode until the weights fall below `1e-18` (robust for λ in
//!   the thousands; no recurrence across terms, so no cancellation).
//! * Quantiles and [`non_centrality`]: Brent's method on a bracket that is widened until it holds
//!   the root. Upper quantiles are solved on the survival function, so that small α keep their
//!   relative precision.
//!
//! Invalid arguments (a probability outside `(0, 1)`, a degree of freedom ≤ 0, non-finite
//! numbers) give NaN; nothing here panics.
//!
//! ```
//! use procrustes::distributions::{chi2_upper_quantile, f_upper_quantile, non_centrality};
//! assert!((chi2_upper_quantile(0.05, 1.0) - 3.841459).abs() < 1e-6);
//! assert!((f_upper_quantile(0.05, 3.0, 20.0) - 3.098391).abs() < 1e-6);
//! // Baarda's λ0 for α0 = 0.1 %, β = 80 %, one degree of freedom.
//! assert!((non_centrality(0.001, 0.80, 1.0) - 17.07).abs() < 0.01);
//! ```

const EPS: f64 = 1e-16;
const TINY: f64 = 1e-300;
const MAX_ITER: usize = 100_000;

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, 9 terms; reflection below ½).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = core::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let mut sum = G[0];
    for (i, g) in G.iter().enumerate().skip(1) {
        sum += g / (x + i as f64);
    }
    0.5 * (2.0 * core::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// `(P(a, x), Q(a, x))`, the regularised lower and upper incomplete gamma functions.
fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    if a.is_nan() || a <= 0.0 || x.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x.is_infinite() {
        return (1.0, 0.0);
    }
    let prefix = (a * x.ln() - x - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut ap, mut del, mut sum) = (a, 1.0 / a, 1.0 / a);
        for _ in 0..MAX_ITER {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * EPS {
                break;
            }
        }
        let p = (sum * prefix).min(1.0);
        (p, 1.0 - p)
    } else {
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..MAX_ITER {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < EPS {
                break;
            }
        }
        let q = (prefix * h).min(1.0);
        (1.0 - q, q)
    }
}

/// The regularised lower incomplete gamma function `P(a, x) = γ(a, x)/Γ(a)`.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    gamma_pq(a, x).0
}

/// The regularised upper incomplete gamma function `Q(a, x) = 1 − P(a, x)`, accurate in its tail.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    gamma_pq(a, x).1
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// `(I_x(a, b), 1 − I_x(a, b))` with `y = 1 − x` given separately, so that neither tail loses
/// digits to the subtraction.
fn beta_pair(a: f64, b: f64, x: f64, y: f64) -> (f64, f64) {
    if !(a > 0.0 && b > 0.0) || x.is_nan() || y.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if y <= 0.0 {
        return (1.0, 0.0);
    }
    let front = (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * y.ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        let i = (front * beta_cf(a, b, x) / a).min(1.0);
        (i, 1.0 - i)
    } else {
        let j = (front * beta_cf(b, a, y) / b).min(1.0);
        (1.0 - j, j)
    }
}

/// The regularised incomplete beta function `I_x(a, b)`.
pub fn beta_reg(a: f64, b: f64, x: f64) -> f64 {
    beta_pair(a, b, x, 1.0 - x).0
}

fn valid_dof(k: f64) -> bool {
    k > 0.0 && k.is_finite()
}

/// `P(X ≤ x)` for `X ~ χ²(k)`; `k` need not be an integer.
pub fn chi2_cdf(x: f64, k: f64) -> f64 {
    if !valid_dof(k) {
        return f64::NAN;
    }
    gamma_p(k / 2.0, x / 2.0)
}

/// `P(X > x)` for `X ~ χ²(k)`.
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    if !valid_dof(k) {
        return f64::NAN;
    }
    gamma_q(k / 2.0, x / 2.0)
}

/// `P(X ≤ x)` for `X ~ F(d1, d2)`.
pub fn f_cdf(x: f64, d1: f64, d2: f64) -> f64 {
    f_pair(x, d1, d2).0
}

/// `P(X > x)` for `X ~ F(d1, d2)`.
pub fn f_sf(x: f64, d1: f64, d2: f64) -> f64 {
    f_pair(x, d1, d2).1
}

fn f_pair(x: f64, d1: f64, d2: f64) -> (f64, f64) {
    if !valid_dof(d1) || !valid_dof(d2) || x.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x.is_infinite() {
        return (1.0, 0.0);
    }
    let (u, v) = (d1 * x, d2);
    beta_pair(d1 / 2.0, d2 / 2.0, u / (u + v), v / (u + v))
}

/// The Poisson weights `e^{−μ}μ^j/j!` that carry at least `1e-18` of the mass, with their `j`,
/// from the mode outwards. Calls `term(j)` for each and returns `Σ weight·term(j)`.
fn poisson_mixture(mu: f64, mut term: impl FnMut(f64) -> f64) -> f64 {
    if mu.is_nan() || mu < 0.0 || mu.is_infinite() {
        return f64::NAN;
    }
    if mu == 0.0 {
        return term(0.0);
    }
    let weight = |j: f64| (j * mu.ln() - mu - ln_gamma(j + 1.0)).exp();
    let mode = mu.floor();
    let mut sum = 0.0;
    let mut j = mode;
    loop {
        let w = weight(j);
        sum += w * term(j);
        if w < 1e-18 && j > mu {
            break;
        }
        j += 1.0;
    }
    let mut j = mode - 1.0;
    while j >= 0.0 {
        let w = weight(j);
        sum += w * term(j);
        if w < 1e-18 {
            break;
        }
        j -= 1.0;
    }
    sum.clamp(0.0, 1.0)
}

/// `P(X ≤ x)` for `X ~ χ′²(k, λ)`, non-central with non-centrality `λ ≥ 0`.
pub fn ncx2_cdf(x: f64, k: f64, lambda: f64) -> f64 {
    if !valid_dof(k) || x.is_nan() {
        return f64::NAN;
    }
    poisson_mixture(lambda / 2.0, |j| gamma_p(k / 2.0 + j, x / 2.0))
}

/// `P(X > x)` for `X ~ χ′²(k, λ)`: the power of a χ² test with critical value `x`.
pub fn ncx2_sf(x: f64, k: f64, lambda: f64) -> f64 {
    if !valid_dof(k) || x.is_nan() {
        return f64::NAN;
    }
    poisson_mixture(lambda / 2.0, |j| gamma_q(k / 2.0 + j, x / 2.0))
}

/// `P(X > x)` for `X ~ F′(d1, d2, λ)`, non-central in the numerator: the power of an F test.
pub fn ncf_sf(x: f64, d1: f64, d2: f64, lambda: f64) -> f64 {
    if !valid_dof(d1) || !valid_dof(d2) || x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    let (u, v) = (d1 * x, d2);
    let (y, z) = (u / (u + v), v / (u + v));
    poisson_mixture(lambda / 2.0, |j| beta_pair(d1 / 2.0 + j, d2 / 2.0, y, z).1)
}

/// Brent's root finder on `[lo, hi]`, where `f(lo)` and `f(hi)` differ in sign.
fn brent(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let (mut fa, mut fb) = (f(a), f(b));
    if fa.is_nan() || fb.is_nan() || fa * fb > 0.0 {
        return f64::NAN;
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..500 {
        if fb * fc > 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 1e-300;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    b
}

/// The root of a function decreasing in `x ≥ 0` that is positive at 0: doubles `hi` from
/// `start` until the sign changes.
fn decreasing_root(f: impl Fn(f64) -> f64, start: f64) -> f64 {
    let mut hi = start.max(1.0);
    for _ in 0..2000 {
        let v = f(hi);
        if v.is_nan() {
            return f64::NAN;
        }
        if v <= 0.0 {
            return brent(&f, 0.0, hi);
        }
        hi *= 2.0;
        if !hi.is_finite() {
            break;
        }
    }
    f64::NAN
}

fn probability(p: f64) -> bool {
    p > 0.0 && p < 1.0
}

/// The `x` with `P(χ²(k) > x) = alpha`: the critical value of a χ² test at level `alpha`.
pub fn chi2_upper_quantile(alpha: f64, k: f64) -> f64 {
    if !probability(alpha) || !valid_dof(k) {
        return f64::NAN;
    }
    decreasing_root(|x| chi2_sf(x, k) - alpha, k)
}

/// The `x` with `P(χ²(k) ≤ x) = p`.
pub fn chi2_quantile(p: f64, k: f64) -> f64 {
    if !probability(p) || !valid_dof(k) {
        return f64::NAN;
    }
    if p > 0.5 {
        return chi2_upper_quantile(1.0 - p, k);
    }
    decreasing_root(|x| p - chi2_cdf(x, k), k)
}

/// The `x` with `P(F(d1, d2) > x) = alpha`.
pub fn f_upper_quantile(alpha: f64, d1: f64, d2: f64) -> f64 {
    if !probability(alpha) || !valid_dof(d1) || !valid_dof(d2) {
        return f64::NAN;
    }
    decreasing_root(|x| f_sf(x, d1, d2) - alpha, 1.0)
}

/// The `x` with `P(F(d1, d2) ≤ x) = p`.
pub fn f_quantile(p: f64, d1: f64, d2: f64) -> f64 {
    if !probability(p) || !valid_dof(d1) || !valid_dof(d2) {
        return f64::NAN;
    }
    if p > 0.5 {
        return f_upper_quantile(1.0 - p, d1, d2);
    }
    decreasing_root(|x| p - f_cdf(x, d1, d2), 1.0)
}

/// Baarda's non-centrality `λ0`: the `λ` for which a χ²(`dof`) test at level `alpha0` rejects
/// with probability `beta`, `P(χ′²(dof, λ0) > χ²_{1−α0}(dof)) = β`. Solved numerically.
///
/// NaN unless `0 < alpha0 < beta < 1` and `dof > 0`.
pub fn non_centrality(alpha0: f64, beta: f64, dof: f64) -> f64 {
    if !probability(alpha0) || !probability(beta) || beta <= alpha0 || !valid_dof(dof) {
        return f64::NAN;
    }
    let critical = chi2_upper_quantile(alpha0, dof);
    increasing_power(|l| ncx2_sf(critical, dof, l), beta, critical)
}

/// The non-centrality `λ` for which an F(`d1`, `d2`) test at level `alpha0` rejects with
/// probability `beta`: the F analogue of [`non_centrality`], for tests whose σ0 is estimated
/// from `d2` degrees of freedom. It tends to [`non_centrality`]`(alpha0, beta, d1)` as `d2 → ∞`.
pub fn non_centrality_f(alpha0: f64, beta: f64, d1: f64, d2: f64) -> f64 {
    if !probability(alpha0) || !probability(beta) || beta <= alpha0 || !valid_dof(d1) {
        return f64::NAN;
    }
    let critical = f_upper_quantile(alpha0, d1, d2);
    increasing_power(|l| ncf_sf(critical, d1, d2, l), beta, d1 * critical)
}

fn increasing_power(power: impl Fn(f64) -> f64, beta: f64, start: f64) -> f64 {
    decreasing_root(|l| beta - power(l), start)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{rngs::StdRng, Rng, SeedableRng};
    use rand_distr::{ChiSquared, Distribution, StandardNormal};

    fn close(x: f64, want: f64, rel: f64) {
        assert!(
            (x - want).abs() <= rel * want.abs().max(1e-300),
            "{x} is not {want} to {rel:e}"
        );
    }

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        let mut fact = 1.0f64;
        for n in 1..30 {
            close(ln_gamma(n as f64 + 1.0), (fact * n as f64).ln(), 1e-14);
            fact *= n as f64;
        }
        close(ln_gamma(0.5), core::f64::consts::PI.sqrt().ln(), 1e-14);
        // Γ(0.1) = 9.513507698668731836... (DLMF table 5.4).
        close(ln_gamma(0.1), 9.513_507_698_668_732_f64.ln(), 1e-14);
    }

    #[test]
    fn chi2_with_two_degrees_of_freedom_is_exponential() {
        for &x in &[1e-6, 0.01, 0.5, 1.0, 2.0, 5.0, 10.0, 40.0, 200.0] {
            close(chi2_cdf(x, 2.0), -(-x / 2.0f64).exp_m1(), 1e-14);
            close(chi2_sf(x, 2.0), (-x / 2.0f64).exp(), 1e-13);
        }
    }

    #[test]
    fn even_chi2_is_a_poisson_sum() {
        // Q(m, x) = e^{−x} Σ_{i<m} x^i/i! for integer m.
        for &m in &[2usize, 5, 10, 50] {
            for &x in &[0.5, 3.0, 9.5, 30.0, 80.0] {
                let mut term = 1.0;
                let mut sum = 0.0;
                for i in 0..m {
                    if i > 0 {
                        term *= x / i as f64;
                    }
                    sum += term;
                }
                let q = (-x).exp() * sum;
                close(gamma_q(m as f64, x), q, 1e-13);
            }
        }
    }

    #[test]
    fn chi2_and_f_quantiles_match_published_tables() {
        // NIST/SEMATECH e-Handbook 1.3.6.7.4 (upper critical values of χ²), and of F (1.3.6.7.3).
        // Tolerances: half a unit of the table's last digit.
        let table =
            |x: f64, want: f64, half_unit: f64| assert!((x - want).abs() <= half_unit, "{x}");
        table(chi2_upper_quantile(0.05, 1.0), 3.841_459, 5e-7);
        table(chi2_upper_quantile(0.001, 3.0), 16.266_24, 5e-6);
        table(chi2_upper_quantile(0.05, 10.0), 18.307, 5e-4);
        table(chi2_upper_quantile(0.01, 100.0), 135.807, 5e-4);
        table(chi2_quantile(0.05, 10.0), 3.940, 5e-4);
        table(f_upper_quantile(0.05, 3.0, 20.0), 3.098_391, 5e-7);
        table(f_upper_quantile(0.01, 5.0, 10.0), 5.636, 5e-4);
        table(f_quantile(0.95, 3.0, 20.0), 3.098_391, 5e-7);
        // Quantiles invert the distribution functions.
        for &k in &[1.0, 1.5, 3.0, 7.0, 250.0] {
            for &a in &[1e-9, 1e-3, 0.05, 0.5, 0.9] {
                close(chi2_sf(chi2_upper_quantile(a, k), k), a, 1e-11);
                close(chi2_cdf(chi2_quantile(a, k), k), a, 1e-11);
                close(f_sf(f_upper_quantile(a, k, 12.0), k, 12.0), a, 1e-11);
            }
        }
    }

    #[test]
    fn f_closed_forms() {
        // F(2, d2): P(X > x) = (1 + 2x/d2)^{−d2/2}; F(d1, d2) = 1/F(d2, d1).
        for &d2 in &[1.0, 4.0, 17.0, 300.0] {
            for &x in &[0.01, 0.7, 3.0, 30.0] {
                close(
                    f_sf(x, 2.0, d2),
                    (1.0 + 2.0 * x / d2).powf(-d2 / 2.0),
                    1e-12,
                );
                close(f_cdf(x, 3.0, d2), f_sf(1.0 / x, d2, 3.0), 1e-12);
            }
        }
        // t(ν)² = F(1, ν): t_{0.975}(10) = 2.228139 (NIST table).
        close(f_upper_quantile(0.05, 1.0, 10.0).sqrt(), 2.228_139, 1e-6);
    }

    /// `P(|Z + δ| > c)` by Simpson's rule over the normal density: an independent route to the
    /// non-central χ²(1).
    fn power_1d(c: f64, delta: f64) -> f64 {
        let phi = |t: f64| (-0.5 * t * t).exp() / (2.0 * core::f64::consts::PI).sqrt();
        let tail = |from: f64, shift: f64| {
            let n = 20_000;
            let h = 40.0 / n as f64;
            let mut s = phi(from - shift) + phi(from + 40.0 - shift);
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                s += w * phi(from + i as f64 * h - shift);
            }
            s * h / 3.0
        };
        tail(c, delta) + tail(c, -delta)
    }

    #[test]
    fn non_central_chi2_with_one_degree_of_freedom_is_a_shifted_normal() {
        for &(c, lambda) in &[(3.841_459, 4.0), (10.83, 17.07), (2.0, 0.5), (25.0, 100.0)] {
            close(
                ncx2_sf(c, 1.0, lambda),
                power_1d(c.sqrt(), lambda.sqrt()),
                1e-10,
            );
            let cdf = 1.0 - power_1d(c.sqrt(), lambda.sqrt());
            assert!((ncx2_cdf(c, 1.0, lambda) - cdf).abs() < 1e-12);
        }
        close(ncx2_sf(5.0, 3.0, 0.0), chi2_sf(5.0, 3.0), 1e-15);
    }

    #[test]
    fn non_central_chi2_mean_and_large_lambda() {
        // E[X] = k + λ and P(X ≤ k + λ) ≈ ½ + O(1/√λ) for large λ; the mixture stays normalised.
        for &lambda in &[50.0, 400.0, 1000.0] {
            let k = 3.0;
            let total = ncx2_cdf(1e6, k, lambda);
            close(total, 1.0, 1e-13);
            let mid = ncx2_cdf(k + lambda, k, lambda);
            assert!((mid - 0.5).abs() < 0.05, "{lambda}: {mid}");
            let sum = ncx2_cdf(k + lambda, k, lambda) + ncx2_sf(k + lambda, k, lambda);
            close(sum, 1.0, 1e-13);
            // Normal approximation: mean k + λ, variance 2(k + 2λ); 4σ above the mean.
            let x = k + lambda + 4.0 * (2.0 * (k + 2.0 * lambda)).sqrt();
            let p = ncx2_sf(x, k, lambda);
            assert!(p > 1e-6 && p < 1e-3, "{lambda}: {p}");
        }
    }

    #[test]
    fn baarda_lambda0() {
        // Baarda (1968), "A testing procedure for use in geodetic networks": α0 = 0.1 %, β0 = 80 %
        // gives λ0 = 17.07 for one degree of freedom. Derivation: the w-test rejects when
        // |w| > z_{1−α0/2} = 3.290527; with w ~ N(δ, 1) the power is Φ(δ − 3.290527) +
        // Φ(−δ − 3.290527) = 0.80, so δ ≈ 3.290527 + z_{0.80} = 3.290527 + 0.841621 = 4.132148
        // (the second term is 6e-14) and λ0 = δ² = 17.0746.
        close(
            non_centrality(0.001, 0.80, 1.0),
            4.132_148_f64.powi(2),
            1e-6,
        );
        // Non-integer dof, and the F analogue tends to the χ² one.
        let l3 = non_centrality(0.001, 0.80, 3.0);
        close(
            ncx2_sf(chi2_upper_quantile(0.001, 3.0), 3.0, l3),
            0.80,
            1e-10,
        );
        close(non_centrality_f(0.001, 0.80, 3.0, 1e7), l3, 1e-4);
        assert!(non_centrality_f(0.001, 0.80, 3.0, 10.0) > l3);
        assert!(non_centrality(0.001, 0.8, 1.5) > 17.07);
        assert!(non_centrality(0.8, 0.001, 1.0).is_nan());
        assert!(non_centrality(0.0, 0.8, 1.0).is_nan());
    }

    #[test]
    fn invalid_arguments_give_nan() {
        assert!(chi2_cdf(1.0, 0.0).is_nan());
        assert!(chi2_upper_quantile(1.0, 3.0).is_nan());
        assert!(f_sf(1.0, -1.0, 3.0).is_nan());
        assert!(chi2_cdf(f64::NAN, 3.0).is_nan());
        assert_eq!(chi2_cdf(-1.0, 3.0), 0.0);
        assert_eq!(chi2_sf(f64::INFINITY, 3.0), 0.0);
    }

    #[test]
    fn monte_carlo_agrees() {
        // 200 000 draws: binomial σ of a rate p is √(p(1−p)/n); 4.5σ bounds.
        let n = 200_000;
        let mut rng = StdRng::seed_from_u64(7);
        let chi3 = ChiSquared::new(3.0).unwrap_or_else(|_| unreachable!());
        let c = chi2_upper_quantile(0.05, 3.0);
        let hits = (0..n).filter(|_| chi3.sample(&mut rng) > c).count();
        let rate = hits as f64 / n as f64;
        assert!(
            (rate - 0.05).abs() < 4.5 * (0.05 * 0.95 / n as f64).sqrt(),
            "{rate}"
        );
        // Non-central χ²(3, λ0): a bias of length √λ0 along one axis of three unit normals.
        let l0 = non_centrality(0.001, 0.80, 3.0);
        let c = chi2_upper_quantile(0.001, 3.0);
        let hits = (0..n)
            .filter(|_| {
                let z: [f64; 3] = [0, 1, 2].map(|_| rng.sample(StandardNormal));
                (z[0] + l0.sqrt()).powi(2) + z[1] * z[1] + z[2] * z[2] > c
            })
            .count();
        let rate = hits as f64 / n as f64;
        assert!(
            (rate - 0.80).abs() < 4.5 * (0.8 * 0.2 / n as f64).sqrt(),
            "{rate}"
        );
        // F(3, 8) against its definition (χ²(3)/3)/(χ²(8)/8).
        let chi8 = ChiSquared::new(8.0).unwrap_or_else(|_| unreachable!());
        let c = f_upper_quantile(0.05, 3.0, 8.0);
        let hits = (0..n)
            .filter(|_| (chi3.sample(&mut rng) / 3.0) / (chi8.sample(&mut rng) / 8.0) > c)
            .count();
        let rate = hits as f64 / n as f64;
        assert!(
            (rate - 0.05).abs() < 4.5 * (0.05 * 0.95 / n as f64).sqrt(),
            "{rate}"
        );
    }
}
