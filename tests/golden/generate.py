"""Generates the synthetic golden vectors with an independent method.

Pure Python, no numpy: Horn's (1987) closed-form quaternion solution (the largest eigenvector of
his 4x4 matrix, by Jacobi rotations) for the rotation, explicit refits for the leave-one-out
residuals, and a finite-difference Jacobian inverted by Gauss-Jordan elimination for the
parameter standard deviations. Nothing here shares code with the Rust or TypeScript solver.

Run from the repository root:  python3 tests/golden/generate.py
"""
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(__file__))
import jsonfmt  # noqa: E402
from highprec import horn_mp, to_float  # noqa: E402

ARCSEC = 180 * 3600 / math.pi


def sub(u, v): return [u[k] - v[k] for k in range(3)]
def add(u, v): return [u[k] + v[k] for k in range(3)]
def mul(s, u): return [s * x for x in u]
def dot(u, v): return sum(u[k] * v[k] for k in range(3))
def matvec(m, v): return [dot(m[r], v) for r in range(3)]
def matmul(p, q): return [[sum(p[r][k] * q[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
def norm(u): return math.sqrt(dot(u, u))


def rot_axis_angle(axis, deg):
    n = norm(axis)
    x, y, z = (c / n for c in axis)
    t = math.radians(deg)
    c, s, C = math.cos(t), math.sin(t), 1 - math.cos(t)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def cardan_matrix(ex, ey, ez):
    """R = Rx(ex) Ry(ey) Rz(ez), radians."""
    cx, sx, cy, sy, cz, sz = math.cos(ex), math.sin(ex), math.cos(ey), math.sin(ey), math.cos(ez), math.sin(ez)
    rx = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
    ry = [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    rz = [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]
    return matmul(matmul(rx, ry), rz)


def cardan_angles(r):
    return [math.atan2(-r[1][2], r[2][2]), math.asin(max(-1, min(1, r[0][2]))), math.atan2(-r[0][1], r[0][0])]


def jacobi_eigen(a):
    """Eigenvalues and eigenvectors (columns) of a symmetric matrix, cyclic Jacobi."""
    n = len(a)
    a = [row[:] for row in a]
    v = [[float(i == j) for j in range(n)] for i in range(n)]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-300:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if a[p][q] == 0:
                    continue
                theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = math.copysign(1, theta) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(n):
                    vkp, vkq = v[k][p], v[k][q]
                    v[k][p], v[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    return [a[i][i] for i in range(n)], v


def horn(a, b, w, model):
    """Weighted fit a = S R b + T by Horn's quaternion method."""
    sw = sum(w)
    ca = mul(1 / sw, [sum(w[i] * a[i][k] for i in range(len(a))) for k in range(3)])
    cb = mul(1 / sw, [sum(w[i] * b[i][k] for i in range(len(b))) for k in range(3)])
    s = [[0.0] * 3 for _ in range(3)]  # S_xy = sum w b'_x a'_y
    for i in range(len(a)):
        if w[i] == 0:
            continue
        db, da = sub(b[i], cb), sub(a[i], ca)
        for r in range(3):
            for c in range(3):
                s[r][c] += w[i] * db[r] * da[c]
    (sxx, sxy, sxz), (syx, syy, syz), (szx, szy, szz) = s
    n = [[sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
         [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
         [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
         [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz]]
    vals, vecs = jacobi_eigen(n)
    k = max(range(4), key=lambda i: vals[i])
    q0, qx, qy, qz = (vecs[r][k] for r in range(4))
    r = [[q0 * q0 + qx * qx - qy * qy - qz * qz, 2 * (qx * qy - q0 * qz), 2 * (qx * qz + q0 * qy)],
         [2 * (qy * qx + q0 * qz), q0 * q0 - qx * qx + qy * qy - qz * qz, 2 * (qy * qz - q0 * qx)],
         [2 * (qz * qx - q0 * qy), 2 * (qz * qy + q0 * qx), q0 * q0 - qx * qx - qy * qy + qz * qz]]
    if model['kind'] == 'similarity':
        num = sum(w[i] * dot(sub(a[i], ca), matvec(r, sub(b[i], cb))) for i in range(len(a)))
        den = sum(w[i] * dot(sub(b[i], cb), sub(b[i], cb)) for i in range(len(a)))
        scale = num / den
    else:
        scale = model.get('scale', 1.0)
    t = sub(ca, mul(scale, matvec(r, cb)))
    return scale, r, t


def gauss_jordan_inverse(m):
    n = len(m)
    a = [row[:] + [float(i == j) for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        piv = a[c][c]
        a[c] = [x / piv for x in a[c]]
        for r in range(n):
            if r != c:
                f = a[r][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    return [row[n:] for row in a]


def sigmas(a, b, w, model, scale, r, t, sigma0):
    """1-sigma of T, Cardan angles and S from a central-difference Jacobian.

    Parameters are taken about B's first used point b0 (T' = S R b0 + T) so that the normal
    matrix is well conditioned far from the origin; T's covariance follows by a numerical
    Jacobian of T(T', eps, S)."""
    i0 = next(i for i in range(len(w)) if w[i] > 0)
    b0 = b[i0]
    eps = cardan_angles(r)
    tp = add(matvec(r, mul(scale, b0)), t)
    fit_scale = model['kind'] == 'similarity'
    p0 = tp + eps + ([scale] if fit_scale else [])

    def unpack(p):
        return p[:3], cardan_matrix(*p[3:6]), (p[6] if fit_scale else scale)

    def residuals(p):
        tq, rq, sq = unpack(p)
        return [add(mul(sq, matvec(rq, sub(b[i], b0))), sub(tq, a[i])) for i in range(len(a))]

    def translation(p):
        tq, rq, sq = unpack(p)
        return sub(tq, mul(sq, matvec(rq, b0)))

    m = len(p0)
    h = [1e-3] * 3 + [1e-7] * 3 + ([1e-7] if fit_scale else [])
    cols, tcols = [], []
    for j in range(m):
        pp, pm = p0[:], p0[:]
        pp[j] += h[j]
        pm[j] -= h[j]
        ep, em = residuals(pp), residuals(pm)
        cols.append([[(ep[i][k] - em[i][k]) / (2 * h[j]) for k in range(3)] for i in range(len(a))])
        tp_, tm_ = translation(pp), translation(pm)
        tcols.append([(tp_[k] - tm_[k]) / (2 * h[j]) for k in range(3)])
    nmat = [[sum(w[i] * dot(cols[p][i], cols[q][i]) for i in range(len(a))) for q in range(m)] for p in range(m)]
    cov = [[sigma0 ** 2 * x for x in row] for row in gauss_jordan_inverse(nmat)]
    g = [[tcols[j][k] for j in range(m)] for k in range(3)]
    cov_t = [[sum(g[r][p] * cov[p][q] * g[c][q] for p in range(m) for q in range(m)) for c in range(3)] for r in range(3)]
    return {
        'translation': [math.sqrt(cov_t[k][k]) for k in range(3)],
        'cardan_arcsec': [math.sqrt(cov[3 + k][3 + k]) * ARCSEC for k in range(3)],
        'scale_ppm': math.sqrt(cov[6][6]) * 1e6 if fit_scale else None,
    }


def stats(e, include):
    idx = [i for i in range(len(e)) if include[i]]
    n = len(idx)
    d = [norm(e[i]) for i in idx]
    return {
        'count': n,
        'mean_error': math.sqrt(sum(dot(e[i], e[i]) for i in idx) / (3 * n)),
        'rms': [math.sqrt(sum(e[i][k] ** 2 for i in idx) / n) for k in range(3)],
        'max_abs': [max(abs(e[i][k]) for i in idx) for k in range(3)],
        'max_distance': max(d),
    }


def solve_case(case, solver=None):
    """Every expected figure of a case. `solver` defaults to the double-precision Horn fit; the
    50-digit one (highprec.horn_mp) returns mpf values, and the arithmetic below then stays in
    mpf until the figures are rounded to doubles at the end."""
    solver = solver or horn
    a, b, model = case['a'], case['b'], case['model']
    w = case['weights'] or [1.0] * len(a)
    scale, r, t = solver(a, b, w, model)
    moved = [add(mul(scale, matvec(r, p)), t) for p in b]
    e = [sub(moved[i], a[i]) for i in range(len(a))]
    used = [x > 0 for x in w]
    n_used = sum(used)
    p = 7 if model['kind'] == 'similarity' else 6
    redundancy = 3 * n_used - p
    sigma0 = math.sqrt(sum(w[i] * dot(e[i], e[i]) for i in range(len(a))) / redundancy)
    loo = []
    for i in range(len(a)):
        if not used[i]:
            loo.append(norm(e[i]))
            continue
        wi = w[:]
        wi[i] = 0.0
        si, ri, ti = solver(a, b, wi, model)
        loo.append(norm(sub(add(mul(si, matvec(ri, b[i])), ti), a[i])))
    return to_float({
        'scale': scale,
        'rotation': r,
        'translation': t,
        'cardan_deg': [math.degrees(x) for x in cardan_angles(r)],
        'transformed': moved,
        'residuals': e,
        'used': stats(e, used),
        'all': stats(e, [True] * len(a)),
        'redundancy': redundancy,
        'sigma0': sigma0,
        'leave_one_out': loo,
        'sigma': sigmas(a, b, w, model, *to_float([scale, r, t, sigma0])),
    })


def make(name, description, truth, n, rng, *, spread, offset=(0, 0, 0), noise=0.0, model=None,
         weights=None, bump=None, mirror=False, units='mm', warnings=(), tol, solver=None,
         source='tests/golden/generate.py: Horn quaternion method in pure Python'):
    scale, rot, trans = truth
    b = [[offset[k] + rng.uniform(-spread[k], spread[k]) for k in range(3)] for _ in range(n)]
    a = [add(mul(scale, matvec(rot, p)), trans) for p in b]
    if mirror:
        a = [[p[0], p[1], -p[2]] for p in a]
    a = [[c + rng.gauss(0, noise) for c in p] for p in a]
    if bump:
        i, v = bump
        a[i] = add(a[i], v)
    case = {
        'schema': 'procrustes-golden/1',
        'name': name,
        'description': description,
        'source': source,
        'units': units,
        'ids': [f'P{i + 1}' for i in range(n)],
        'a': a,
        'b': b,
        'weights': weights,
        'model': model or {'kind': 'similarity'},
        'truth': {'scale': scale, 'rotation': rot, 'translation': trans},
        'expected_warnings': list(warnings),
        'tolerance': tol,
    }
    case['expected'] = solve_case(case, solver)
    return case


def main():
    rng = random.Random(20141)
    here = os.path.dirname(os.path.abspath(__file__))
    cases = [
        make('exact-near-180', 'Exact similarity, 179.99° about an oblique axis, scale 0.5 (flagged as a possible unit mix-up); residuals must be at rounding level.',
             (0.5, rot_axis_angle([1, -2, 0.5], 179.99), [1.2e4, -3.1e3, 770.0]), 12, rng,
             spread=(3000, 2000, 800), warnings=['large_scale'], tol={'length': 1e-9, 'rotation': 1e-12, 'scale': 1e-13, 'sigma_relative': 0, 'sigma_absolute': 1e-6}),
        make('noisy-weighted', 'Tracker-like noise (20 µm), unequal weights, two points out of the fit, point 7 bumped by 0.2 mm.',
             (1.0 + 17e-6, rot_axis_angle([0.1, 0.2, 1], 63.0), [-1405.3, 1205.1, -4.4]), 15, rng,
             spread=(4000, 4000, 600), noise=0.02,
             weights=[1, 2, 0.5, 1, 1, 0, 1.5, 1, 1, 2, 1, 0, 1, 0.75, 1], bump=(6, [0.2, -0.1, 0.05]),
             tol={'length': 1e-8, 'rotation': 1e-11, 'scale': 1e-12, 'sigma_relative': 1e-5, 'sigma_absolute': 0}),
        make('geocentric', 'A 20 m network at geocentric offsets (metres), 10 µm noise: centring must lose nothing.',
             (1.0 - 4e-6, rot_axis_angle([0.3, -0.8, 0.5], 12.5), [35.1, -12.7, 8.2]), 10, rng,
             spread=(10, 10, 3), offset=(4.1e6, 0.9e6, 4.8e6), noise=1e-5, units='m',
             tol={'length': 1e-8, 'rotation': 1e-10, 'scale': 1e-11, 'sigma_relative': 1e-4, 'sigma_absolute': 0}),
        make('rigid-noisy', 'The 6-parameter rigid (centre) method on noisy data with a true scale of 30 ppm.',
             (1.0 + 30e-6, rot_axis_angle([-1, 0.2, 0.9], 140.0), [250.0, 80.0, -30.0]), 8, rng,
             spread=(2500, 1500, 1000), noise=0.03, model={'kind': 'rigid'},
             tol={'length': 1e-8, 'rotation': 1e-11, 'scale': 0, 'sigma_relative': 1e-5, 'sigma_absolute': 0}),
        make('fixed-scale-ppm', 'Scale fixed at +35 ppm from temperature compensation, noisy data.',
             (1.0 + 35e-6, rot_axis_angle([0, 0, 1], -95.0), [10.0, 20.0, 30.0]), 7, rng,
             spread=(2000, 2000, 500), noise=0.015, model={'kind': 'fixed_scale', 'scale': 1.0 + 35e-6},
             tol={'length': 1e-8, 'rotation': 1e-11, 'scale': 0, 'sigma_relative': 1e-5, 'sigma_absolute': 0}),
        make('mirrored', 'Frame A is a mirror image (z negated): the fit must stay a proper rotation and warn.',
             (1.0, rot_axis_angle([1, 1, 1], 30.0), [0.0, 0.0, 0.0]), 9, rng,
             spread=(1000, 1000, 1000), noise=0.01, mirror=True, warnings=['reflection', 'large_scale'],
             tol={'length': 1e-7, 'rotation': 1e-10, 'scale': 1e-11, 'sigma_relative': 1e-4, 'sigma_absolute': 0}),
        make('unit-mix-up', 'B in metres, A in millimetres: an exact scale of 1000 that must be flagged.',
             (1000.0, rot_axis_angle([0.2, 0.1, 1], 5.0), [100.0, 200.0, 300.0]), 6, rng,
             spread=(3, 3, 1), warnings=['large_scale'],
             tol={'length': 1e-9, 'rotation': 1e-12, 'scale': 1e-10, 'sigma_relative': 0, 'sigma_absolute': 1e-6}),
        make('geodetic', 'A 100 km network in geocentric metres (about 6400 km from the origin), 5 mm noise. '
             'The expected figures are the exact least-squares solution of the double input: Horn\'s method in '
             '50-digit mpmath arithmetic (tests/golden/highprec.py), rounded to doubles only at the end.',
             (1.0 + 1.2e-6, rot_axis_angle([0.3, -0.5, 0.8], 7.0), [120.5, -85.2, 310.7]), 20, rng,
             spread=(5e4, 5e4, 2e4), offset=(4.18e6, 0.81e6, 4.73e6), noise=5e-3, units='m',
             solver=horn_mp, source='tests/golden/highprec.py: Horn quaternion method in 50-digit mpmath',
             tol={'length': 2e-9, 'rotation': 1e-13, 'scale': 1e-14, 'sigma_relative': 1e-4, 'sigma_absolute': 0}),
    ]
    for c in cases:
        jsonfmt.write(os.path.join(here, f"{c['name']}.json"), c)
        print(c['name'], 'M =', c['expected']['used']['mean_error'])


if __name__ == '__main__':
    main()
