"""Horn's quaternion fit in 50-digit arithmetic (mpmath), the reference for the geodetic case.

Inputs are doubles, converted to mpf exactly; centroids, the cross-covariance, Horn's 4x4 matrix
and its eigenvector (mpmath.eigsy) are all computed at mp.dps = 50, so the returned S, R, T are
the exact least-squares solution of the double input to far beyond double precision. Only the
final figures are rounded to doubles.
"""
import mpmath
from mpmath import mp, mpf

mp.dps = 50


def horn_mp(a, b, w, model):
    """Weighted fit a = S R b + T; returns mpf S, R (rows), T."""
    w = [mpf(x) for x in w]
    a = [[mpf(c) for c in p] for p in a]
    b = [[mpf(c) for c in p] for p in b]
    sw = sum(w)
    ca = [sum(w[i] * a[i][k] for i in range(len(a))) / sw for k in range(3)]
    cb = [sum(w[i] * b[i][k] for i in range(len(b))) / sw for k in range(3)]
    s = [[mpf(0)] * 3 for _ in range(3)]  # S_xy = sum w b'_x a'_y
    for i in range(len(a)):
        if w[i] == 0:
            continue
        db = [b[i][k] - cb[k] for k in range(3)]
        da = [a[i][k] - ca[k] for k in range(3)]
        for r in range(3):
            for c in range(3):
                s[r][c] += w[i] * db[r] * da[c]
    (sxx, sxy, sxz), (syx, syy, syz), (szx, szy, szz) = s
    n = mpmath.matrix([[sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
                       [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
                       [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
                       [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz]])
    vals, vecs = mpmath.eigsy(n)
    k = max(range(4), key=lambda i: vals[i])
    q0, qx, qy, qz = (vecs[r, k] for r in range(4))
    qn = mpmath.sqrt(q0 * q0 + qx * qx + qy * qy + qz * qz)
    q0, qx, qy, qz = q0 / qn, qx / qn, qy / qn, qz / qn
    r = [[q0 * q0 + qx * qx - qy * qy - qz * qz, 2 * (qx * qy - q0 * qz), 2 * (qx * qz + q0 * qy)],
         [2 * (qy * qx + q0 * qz), q0 * q0 - qx * qx + qy * qy - qz * qz, 2 * (qy * qz - q0 * qx)],
         [2 * (qz * qx - q0 * qy), 2 * (qz * qy + q0 * qx), q0 * q0 - qx * qx - qy * qy + qz * qz]]

    def rot(v):
        return [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]

    if model['kind'] == 'similarity':
        num = den = mpf(0)
        for i in range(len(a)):
            da = [a[i][k] - ca[k] for k in range(3)]
            db = [b[i][k] - cb[k] for k in range(3)]
            rdb = rot(db)
            num += w[i] * sum(da[k] * rdb[k] for k in range(3))
            den += w[i] * sum(db[k] * db[k] for k in range(3))
        scale = num / den
    else:
        scale = mpf(model.get('scale', 1.0))
    rcb = rot(cb)
    t = [ca[k] - scale * rcb[k] for k in range(3)]
    return scale, r, t


def to_float(x):
    """Rounds nested mpf values to the nearest doubles."""
    if isinstance(x, list):
        return [to_float(v) for v in x]
    if isinstance(x, dict):
        return {k: to_float(v) for k, v in x.items()}
    if isinstance(x, mpf):
        return float(x)
    return x
