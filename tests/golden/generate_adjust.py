"""Generates the golden cases of the rigorous least-squares adjustment (tests/golden/adjust/).

An independent method, on purpose unlike the Rust solver's analytic Gauss-Helmert steps: the
objective

    J(x) = sum_i e_i^T (C_Ai + S^2 R C_Bi R^T)^-1 e_i,   e_i = S R (b_i - c_B) + c_A + t - a_i

is minimised directly by Newton's method over the free parameters x (of tx, ty, tz, eX, eY, eZ
in degrees, S), with its gradient and Hessian taken by central differences, all in 60-digit
mpmath arithmetic, from a start perturbed away from the truth. R = Rx(eX) Ry(eY) Rz(eZ), the
convention of crates/procrustes/src/rotation.rs. Inputs are doubles, converted to mpf exactly;
only the final figures are rounded to doubles. Nothing here shares code with the Rust solver.

At the minimum: Q_xx = (A^T P A)^-1 with A = de/dx (central differences) and P = blockdiag(C_i^-1);
per point Q_e = C_i - A_i Q_xx A_i^T, redundancy numbers diag(Q_e P_i), Baarda's w per coordinate
(sigma0 known = 1) w_k = (P e)_k / sqrt((P Q_e P)_kk), the 3-D outlier statistic
T = (P e)^T (P Q_e P)^-1 (P e), the global Omega = J_min with r = 3 n_fit - free.

Run from the repository root:  python3 tests/golden/generate_adjust.py
"""
import copy
import math
import os
import random
import sys

import mpmath
from mpmath import mp, mpf

sys.path.insert(0, os.path.dirname(__file__))
import jsonfmt  # noqa: E402
from highprec import horn_mp, to_float  # noqa: E402

mp.dps = 60
ARCSEC = math.pi / (180 * 3600)
NAMES = ['tx', 'ty', 'tz', 'eX', 'eY', 'eZ', 'S']
H_NEWTON = mpf('1e-15')  # difference step of J's gradient and Hessian (mm, degrees, 1)
H_JACOBIAN = mpf('1e-20')  # difference step of de/dx


# ---- 3x3 algebra on lists of mpf ------------------------------------------------------------
def mm(p, q): return [[sum(p[r][k] * q[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
def mt(p): return [[p[c][r] for c in range(3)] for r in range(3)]
def mv(m, v): return [sum(m[r][k] * v[k] for k in range(3)) for r in range(3)]
def madd(p, q): return [[p[r][c] + q[r][c] for c in range(3)] for r in range(3)]
def msub(p, q): return [[p[r][c] - q[r][c] for c in range(3)] for r in range(3)]
def dot(u, v): return sum(u[k] * v[k] for k in range(3))


def minv(m):
    (a, b, c), (d, e, f), (g, h, i) = m
    co = [[e * i - f * h, c * h - b * i, b * f - c * e],
          [f * g - d * i, a * i - c * g, c * d - a * f],
          [d * h - e * g, b * g - a * h, a * e - b * d]]
    det = a * co[0][0] + b * co[1][0] + c * co[2][0]
    return [[x / det for x in row] for row in co]


def cardan(ex, ey, ez):
    """R = Rx(ex) Ry(ey) Rz(ez), angles in degrees (mpf)."""
    cx, sx = mpmath.cos(mpmath.radians(ex)), mpmath.sin(mpmath.radians(ex))
    cy, sy = mpmath.cos(mpmath.radians(ey)), mpmath.sin(mpmath.radians(ey))
    cz, sz = mpmath.cos(mpmath.radians(ez)), mpmath.sin(mpmath.radians(ez))
    rx = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
    ry = [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    rz = [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]
    return mm(mm(rx, ry), rz)


def cardan_angles(r):
    """Degrees, the decomposition of rotation.rs (no gimbal lock in these cases)."""
    return [mpmath.degrees(mpmath.atan2(-r[1][2], r[2][2])), mpmath.degrees(mpmath.asin(r[0][2])),
            mpmath.degrees(mpmath.atan2(-r[0][1], r[0][0]))]


# ---- the problem ----------------------------------------------------------------------------
class Problem:
    def __init__(self, case):
        self.a = [[mpf(c) for c in p] for p in case['a']]
        self.b = [[mpf(c) for c in p] for p in case['b']]
        self.ca = [[[mpf(x) for x in row] for row in m] for m in case['cov_a']]
        self.cb = [[[mpf(x) for x in row] for row in m] for m in case['cov_b']]
        n = len(self.a)
        self.fit = case['in_fit'] or [True] * n
        self.locks = [None if v is None else mpf(v) for v in case['locks']]
        self.free = [v is None for v in self.locks]
        self.b_exact = all(x == 0 for m in self.cb for row in m for x in row)
        centre = case['centre']
        idx = [i for i in range(n) if self.fit[i]]
        if centre['kind'] == 'origin':
            self.cA, self.cB = [mpf(0)] * 3, [mpf(0)] * 3
        elif centre['kind'] == 'centroid':
            self.cA = [sum(self.a[i][k] for i in idx) / len(idx) for k in range(3)]
            self.cB = [sum(self.b[i][k] for i in idx) / len(idx) for k in range(3)]
        else:
            self.cA, self.cB = self.a[centre['index']][:], self.b[centre['index']][:]

    def full(self, x):
        it = iter(x)
        return [next(it) if f else v for f, v in zip(self.free, self.locks)]

    def parts(self, p, r=None):
        """S, R, T of the full parameter vector p (R from its angles unless given)."""
        r, s = r or cardan(p[3], p[4], p[5]), p[6]
        rc = mv(r, self.cB)
        return s, r, [self.cA[k] + p[k] - s * rc[k] for k in range(3)]

    def e(self, p, r=None):
        s, r, t = self.parts(p, r)
        moved = [mv(r, bi) for bi in self.b]
        return [[s * moved[i][k] + t[k] - self.a[i][k] for k in range(3)] for i in range(len(self.a))]

    def covs(self, p, r=None):
        s, r = p[6], r or cardan(p[3], p[4], p[5])
        if self.b_exact:
            return [m for m in self.ca]
        rt = mt(r)
        return [madd(self.ca[i], [[s * s * x for x in row] for row in mm(mm(r, self.cb[i]), rt)])
                for i in range(len(self.a))]

    def objective(self, x, rotation=None):
        """J at the free parameters x; `rotation` maps p to R instead of the Cardan angles."""
        p = self.full(x)
        r = rotation(p) if rotation else None
        e, c = self.e(p, r), self.covs(p, r)
        return sum(dot(e[i], mv(minv(c[i]), e[i])) for i in range(len(e)) if self.fit[i])


def newton(prob, x0, log, rotation=None):
    """Minimises J by Newton's method with central-difference gradient and Hessian."""
    x, n, h = list(x0), len(x0), H_NEWTON
    objective = (lambda y: prob.objective(y, rotation))
    jx = objective(x)
    for it in range(1, 60):
        def f(*steps):
            y = list(x)
            for j, d in steps:
                y[j] += d
            return objective(y)
        fp = [f((j, h)) for j in range(n)]
        fm = [f((j, -h)) for j in range(n)]
        g = [(fp[j] - fm[j]) / (2 * h) for j in range(n)]
        hm = mpmath.matrix(n, n)
        for j in range(n):
            hm[j, j] = (fp[j] - 2 * jx + fm[j]) / (h * h)
            for k in range(j + 1, n):
                hm[j, k] = hm[k, j] = (f((j, h), (k, h)) - f((j, h), (k, -h))
                                       - f((j, -h), (k, h)) + f((j, -h), (k, -h))) / (4 * h * h)
        step = mpmath.lu_solve(hm, mpmath.matrix([-v for v in g]))
        lam = mpf(1)
        while True:  # step halving guards the first steps from a far start; it never bites later
            y = [x[j] + lam * step[j] for j in range(n)]
            jy = objective(y)
            if jy <= jx or lam < mpf('1e-6'):
                break
            lam /= 2
        size = max(abs(lam * step[j]) for j in range(n))
        x, jx = y, jy
        log.append((it, float(jx), float(size)))
        if size < mpf('1e-32'):
            return x, it, g
    raise RuntimeError('Newton did not converge')


def quaternion_matrix(v):
    """R of the unit quaternion (sqrt(1 - |v|^2), v)."""
    x, y, z = v
    w = mpmath.sqrt(1 - x * x - y * y - z * z)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def quaternion_check(prob, start, ex):
    """Re-minimises J with the rotation as a quaternion's vector part in place of the Cardan
    angles (slots 3..5), from the same perturbed start; S, R, T must agree."""
    r0 = cardan(*[mpf(v) for v in start[3:6]])
    w = mpmath.sqrt(1 + r0[0][0] + r0[1][1] + r0[2][2]) / 2
    v0 = [(r0[2][1] - r0[1][2]) / (4 * w), (r0[0][2] - r0[2][0]) / (4 * w), (r0[1][0] - r0[0][1]) / (4 * w)]
    x0 = [mpf(v) for v in start[:3]] + v0 + [mpf(start[6])]
    x0 = [v for j, v in enumerate(x0) if prob.free[j]]
    x, _, _ = newton(prob, x0, [], rotation=lambda p: quaternion_matrix(p[3:6]))
    p = prob.full(x)
    s, r, t = prob.parts(p, quaternion_matrix(p[3:6]))
    d = max([abs(s - ex['scale'])] + [abs(r[i][j] - ex['rotation'][i][j]) for i in range(3) for j in range(3)]
            + [abs(t[k] - ex['translation'][k]) / 1e4 for k in range(3)])
    assert d < mpf('1e-25'), d
    return float(d)


def analyse(prob, x, at_adjusted=True):
    """The figures at the minimum x. The design matrix A = de/dx is taken at the adjusted B
    coordinates b_i + v_Bi, v_Bi = -S C_Bi R^T P_i e_i (the linearisation point of a converged
    Gauss-Helmert adjustment; observed for a point out of the fit), or at the observed ones if
    not `at_adjusted`; the two differ by
    |v_B| / lever, about 1e-6 relative in Q_xx."""
    p = prob.full(x)
    e, c = prob.e(p), prob.covs(p)
    pw = [minv(ci) for ci in c]
    free = [j for j in range(7) if prob.free[j]]
    m, n = len(free), len(e)
    lin = copy.copy(prob)
    if at_adjusted:
        s, r, _ = prob.parts(p)
        rt = mt(r)
        lin.b = [[prob.b[i][k] - s * mv(prob.cb[i], mv(rt, mv(pw[i], e[i])))[k] for k in range(3)]
                 if prob.fit[i] else prob.b[i] for i in range(n)]  # a point out of the fit is not adjusted
    cols = []
    for j in free:
        pp, pm = list(p), list(p)
        pp[j] += H_JACOBIAN
        pm[j] -= H_JACOBIAN
        ep, em = lin.e(pp), lin.e(pm)
        cols.append([[(ep[i][k] - em[i][k]) / (2 * H_JACOBIAN) for k in range(3)] for i in range(n)])
    jac = [[[cols[q][i][k] for q in range(m)] for k in range(3)] for i in range(n)]
    nm = mpmath.matrix(m, m)
    for i in range(n):
        if not prob.fit[i]:
            continue
        for q in range(m):
            for s in range(m):
                nm[q, s] += sum(jac[i][k][q] * pw[i][k][l] * jac[i][l][s] for k in range(3) for l in range(3))
    qxx = nm ** -1
    cof = [[mpf(0)] * 7 for _ in range(7)]
    for q in range(m):
        for s in range(m):
            cof[free[q]][free[s]] = qxx[q, s]
    omega = prob.objective(x)
    n_fit = sum(prob.fit)
    red = 3 * n_fit - m
    out = {'redundancy_numbers': [], 'w': [], 'test_3d': [], 'residual_cofactors': []}
    for i in range(n):
        ji = jac[i]
        jqj = [[sum(ji[r][q] * qxx[q, s] * ji[cc][s] for q in range(m) for s in range(m)) for cc in range(3)]
               for r in range(3)]
        if not prob.fit[i]:  # a predicted residual: cofactor C + A Q A^T, no tests
            out['residual_cofactors'].append(madd(c[i], jqj))
            for k in ('redundancy_numbers', 'w', 'test_3d'):
                out[k].append(None)
            continue
        qe = msub(c[i], jqj)
        qep = mm(qe, pw[i])
        pqp = mm(pw[i], qep)
        pe = mv(pw[i], e[i])
        out['residual_cofactors'].append(qe)
        out['redundancy_numbers'].append([qep[k][k] for k in range(3)])
        out['w'].append([pe[k] / mpmath.sqrt(pqp[k][k]) for k in range(3)])
        out['test_3d'].append(dot(pe, mv(minv(pqp), pe)))
    s, r, t = prob.parts(p)
    rsum = sum(sum(v) for v in out['redundancy_numbers'] if v is not None)
    assert abs(rsum - red) < mpf('1e-25'), (rsum, red)  # sum of redundancy numbers = r
    return {
        'parameters': p,
        'free': prob.free,
        'scale': s,
        'rotation': r,
        'translation': t,
        'cardan_deg': cardan_angles(r),
        'omega': omega,
        'redundancy': red,
        'sigma0': mpmath.sqrt(omega / red),
        'cofactor': cof,
        'residuals': e,
        'weights': pw,
        **out,
    }


# ---- instrument model and data --------------------------------------------------------------
def tracker_cov(p, sd0=0.010, sd_ppm=2.0, sa=1.0):
    """Cartesian covariance of a point measured by a tracker at the frame's origin: distance
    sigma sd0 + sd_ppm * 1e-6 * r (mm), horizontal and vertical angle sigma sa arcsec."""
    x, y, z = p
    rh = math.hypot(x, y)
    r = math.sqrt(x * x + y * y + z * z)
    az, el = math.atan2(y, x), math.atan2(z, rh)
    ca, sa_, ce, se = math.cos(az), math.sin(az), math.cos(el), math.sin(el)
    # columns: d/dr, d/daz, d/del of r (ce ca, ce sa, se)
    jm = [[ce * ca, -r * ce * sa_, -r * se * ca],
          [ce * sa_, r * ce * ca, -r * se * sa_],
          [se, 0.0, r * ce]]
    sig = [sd0 + sd_ppm * 1e-6 * r, sa * ARCSEC, sa * ARCSEC]
    cov = [[sum(jm[i][k] * sig[k] ** 2 * jm[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    return cov, jm, sig


def draw(p, cov_info, rng):
    _, jm, sig = cov_info
    g = [rng.gauss(0, 1) * s for s in sig]
    return [p[i] + sum(jm[i][k] * g[k] for k in range(3)) for i in range(3)]


def f_cardan(ex, ey, ez):
    return [[float(v) for v in row] for row in cardan(mpf(ex), mpf(ey), mpf(ez))]


def make_points(rng, n, station_b):
    """Points in A round the A tracker (origin), 1.5 m clear of both stations, about 10 m across."""
    pts = []
    while len(pts) < n:
        p = [rng.uniform(-5000, 5000), rng.uniform(-5000, 5000), rng.uniform(-1500, 2500)]
        if math.dist(p, [0, 0, 0]) > 1500 and math.dist(p, station_b) > 1500:
            pts.append(p)
    return pts


ZERO = [[0.0] * 3 for _ in range(3)]


def build(name, description, rng, *, truth, n=12, cov_a='tracker', cov_b='tracker', locks=(None,) * 7,
          centre=None, in_fit=None, bump=None, iso_a=None, tol):
    s, ang, t = truth
    r = f_cardan(*ang)
    a_true = make_points(rng, n, t)
    # b = R^T (a - T) / S
    b_true = [[sum(r[k][j] * (p[k] - t[k]) for k in range(3)) / s for j in range(3)] for p in a_true]
    a, b, ca, cb = [], [], [], []
    for i in range(n):
        if cov_a == 'tracker':
            info = tracker_cov(a_true[i])
            ca.append(info[0])
            a.append(draw(a_true[i], info, rng))
        elif cov_a == 'isotropic':
            ca.append([[iso_a ** 2 if j == k else 0.0 for k in range(3)] for j in range(3)])
            a.append([c + rng.gauss(0, iso_a) for c in a_true[i]])
        else:
            ca.append(ZERO)
            a.append(a_true[i])
        if cov_b == 'tracker':
            info = tracker_cov(b_true[i])
            cb.append(info[0])
            b.append(draw(b_true[i], info, rng))
        else:
            cb.append(ZERO)
            b.append(b_true[i])
    if bump:
        i, v = bump
        a[i] = [a[i][k] + v[k] for k in range(3)]
    case = {
        'schema': 'procrustes-adjust-golden/1',
        'name': name,
        'description': description,
        'source': 'tests/golden/generate_adjust.py: Newton minimisation of J with central-difference '
                  'gradient and Hessian, 60-digit mpmath',
        'units': 'mm',
        'parameters': 'tx, ty, tz (mm), eX, eY, eZ (degrees), S; a = S R (b - c_B) + c_A + t, '
                      'R = Rx(eX) Ry(eY) Rz(eZ); the cofactor is in the same units, with the design matrix '
                      'de/dx at the adjusted B coordinates (cofactor_at_observed_b: at the observed ones)',
        'instrument': ('tracker at the origin of each frame: distance sigma 10 um + 2 um/m, both angles '
                       'sigma 1 arcsec, propagated spherical to Cartesian; noise drawn from the same '
                       'linearised model (seeded random.Random)'),
        'ids': [f'P{i + 1}' for i in range(n)],
        'a': a,
        'b': b,
        'cov_a': ca,
        'cov_b': cb,
        'in_fit': in_fit,
        'locks': list(locks),
        'centre': centre or {'kind': 'centroid'},
        'truth': {'scale': s, 'cardan_deg': list(ang), 'translation': t, 'bump': bump},
        'tolerance': tol,
    }
    prob = Problem(case)
    # start: the truth perturbed by about 1 mm, 0.01 degree and 10 ppm, then the locks
    start = [t[0] + 0.8, t[1] - 1.1, t[2] + 0.6, ang[0] + 0.01, ang[1] - 0.008, ang[2] + 0.012, s + 1e-5]
    if case['centre']['kind'] != 'origin':  # t is about the centre: start from its true value
        rc = [sum(r[k][j] * float(prob.cB[j]) for j in range(3)) for k in range(3)]
        t0 = [t[k] - float(prob.cA[k]) + s * rc[k] for k in range(3)]
        start[:3] = [t0[0] + 0.8, t0[1] - 1.1, t0[2] + 0.6]
    x0 = [mpf(v) for j, v in enumerate(start) if prob.free[j]]
    log = []
    x, iterations, grad = newton(prob, x0, log)
    ex = analyse(prob, x)
    ex['cofactor_at_observed_b'] = analyse(prob, x, at_adjusted=False)['cofactor']
    rotation_free = all(prob.free[3:6])
    case['solver'] = {
        'quaternion_check': (quaternion_check(prob, start, ex) if rotation_free else
                             'not run: angles are locked, so the Cardan parametrisation is the model'),
        'newton_iterations': iterations,
        'last_step': log[-1][2],
        'gradient_at_solution': float(max(abs(g) for g in grad)) if grad else 0.0,
        'digits': mp.dps,
    }
    case['expected'] = ex
    return case, prob


def main():
    rng = random.Random(20251216)
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'adjust')
    os.makedirs(here, exist_ok=True)
    # The reference is exact to ~1e-25 (Newton's last steps are ~1e-46, the quaternion re-fit
    # agrees to 1e-29), so the tolerances are those of a double-precision solver, with margin
    # for another libm or wasm: coordinates of ~5e3 mm carry ~1e-12 mm of rounding. They are
    # tight enough to tell the minimum of J from the fixed point of a Gauss-Helmert iteration
    # that linearises at the observed instead of the adjusted B coordinates (up to 3e-7 mm,
    # 3e-9 deg, 2e-10 in S here), and the cofactor at the adjusted B coordinates from the one at
    # the observed (1e-6 relative).
    tol = {'translation': 1e-10, 'angle_deg': 1e-12, 'scale': 1e-14, 'residual': 5e-11,
           'omega_relative': 1e-10, 'cofactor_relative': 1e-12, 'redundancy_number': 1e-12,
           'w': 1e-8, 'test_3d_relative': 1e-8}
    cases = []

    c, _ = build('anisotropic-both',
                 'Tracker covariances in both frames (anisotropic: distance 10 um + 2 um/m, angles 1 arcsec), '
                 '12 points over about 10 m, noise drawn from those covariances; all 7 parameters free, '
                 'centroid centre.', rng,
                 truth=(1 + 12e-6, (0.8, -1.3, 37.5), [4000.0, -2500.0, 150.0]), tol=tol)
    cases.append(c)
    c, _ = build('a-exact',
                 'Frame A exact (C_A = 0, e.g. nominal CAD coordinates), frame B tracker covariances; all '
                 '7 parameters free, centre at the origin.', rng,
                 truth=(1 - 8e-6, (-0.4, 0.6, -121.0), [-3000.0, 1800.0, -220.0]), cov_a='exact',
                 centre={'kind': 'origin'}, tol=tol)
    cases.append(c)
    c, lev = build('locked-levelled',
                   'Levelled instruments: eX = eY = 0 locked, tx, ty, tz, eZ, S free, centre at the origin; '
                   'tracker covariances in both frames.', rng,
                   truth=(1 + 5e-6, (0.0, 0.0, 64.0), [2500.0, 3100.0, -80.0]),
                   locks=(None, None, None, 0.0, 0.0, None, None), centre={'kind': 'origin'}, tol=tol)
    cases.append(c)
    c, _ = build('locked-rotation-only',
                 'Rotation only about point P5: t = 0 and S = 1 locked, centre point P5 (index 4), so '
                 'a = R (b - b_5) + a_5. P5\'s own residual is zero by construction; its redundancy '
                 'numbers come out as 1 from Q_e = C - A Q A^T (A_5 = 0).', rng,
                 truth=(1.0, (0.3, -0.2, 12.0), [1500.0, -900.0, 40.0]),
                 locks=(0.0, 0.0, 0.0, None, None, None, 1.0), centre={'kind': 'point', 'index': 4}, tol=tol)
    cases.append(c)
    c, _ = build('locked-translation-only',
                 'Translation only: eX, eY, eZ locked at the true angles and S at 1; tx, ty, tz free, '
                 'centre at the origin.', rng,
                 truth=(1.0, (0.05, -0.12, 171.25), [-1200.0, -4100.0, 300.0]),
                 locks=(None, None, None, 0.05, -0.12, 171.25, 1.0), centre={'kind': 'origin'}, tol=tol)
    cases.append(c)
    in_fit = [True] * 12
    in_fit[8] = False
    c, _ = build('locked-fixed-scale',
                 'Fixed scale: S locked at 1 + 20 ppm (temperature compensation), translation and '
                 'rotation free, centroid centre over the points in the fit; P9 is out of the fit (its '
                 'residual is predicted, with cofactor C + A Q A^T; its tests are null).', rng,
                 truth=(1 + 20e-6, (-1.1, 0.9, -47.0), [3300.0, 2900.0, 120.0]),
                 locks=(None,) * 6 + (1 + 20e-6,), in_fit=in_fit, tol=tol)
    cases.append(c)
    bump_dir = [2 / 3, -1 / 3, 2 / 3]
    c, _ = build('planted-bias',
                 'Point P7 displaced by 0.3 mm in A along (2, -1, 2)/3 after the noise; tracker '
                 'covariances in both frames, all parameters free, centroid centre. P7 must have the '
                 'largest |w| and the largest 3-D statistic.', rng,
                 truth=(1 + 3e-6, (1.7, 0.4, 95.0), [-2000.0, -2200.0, 60.0]),
                 bump=(6, [0.3 * v for v in bump_dir]), tol=tol)
    ex = c['expected']
    worst_w = max(range(12), key=lambda i: max(abs(v) for v in ex['w'][i]))
    worst_t = max(range(12), key=lambda i: ex['test_3d'][i])
    assert worst_w == 6 and worst_t == 6, (worst_w, worst_t)
    c['expected']['largest'] = {'point': 6, 'w': max(ex['w'][6], key=abs), 'test_3d': ex['test_3d'][6]}
    cases.append(c)
    c, prob = build('isotropic-a-b-exact',
                    'B exact, equal isotropic sigma 0.02 mm in A: J is the plain sum of squares / sigma^2, '
                    'so the adjustment must equal the closed-form similarity fit (checked here against '
                    'Horn\'s method in mpmath to 1e-30).', rng,
                    truth=(1 - 15e-6, (-2.2, 1.4, 150.0), [800.0, -600.0, 25.0]),
                    cov_a='isotropic', cov_b='exact', iso_a=0.02, tol=tol)
    s, r, t = horn_mp(c['a'], c['b'], [1.0] * 12, {'kind': 'similarity'})
    ex = c['expected']
    assert abs(s - ex['scale']) < mpf('1e-30')
    assert max(abs(r[i][j] - ex['rotation'][i][j]) for i in range(3) for j in range(3)) < mpf('1e-30')
    assert max(abs(t[k] - ex['translation'][k]) for k in range(3)) < mpf('1e-25')
    c['expected']['closed_form'] = {'scale': s, 'rotation': r, 'translation': t}
    cases.append(c)

    for c in cases:
        c['expected'] = to_float(c['expected'])
        jsonfmt.write(os.path.join(here, f"{c['name']}.json"), c)
        e = c['expected']
        print(f"{c['name']}: Newton {c['solver']['newton_iterations']} steps, last {c['solver']['last_step']:.1e}, "
              f"Omega {e['omega']:.4f}, r {e['redundancy']}, sigma0 {e['sigma0']:.4f}, "
              f"max T {max(v for v in e['test_3d'] if v is not None):.2f}")


if __name__ == '__main__':
    main()
