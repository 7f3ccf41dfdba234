// The pure-JS baseline of `npm run bench:web`: a one-pass Umeyama fit (raw moments about the
// first point, Horn's quaternion for R from a 4×4 Jacobi eigen-solve) and one residual pass with
// the statistics the calculator reports (Σ|e|² per axis, max |e| per axis, max |d|). Plain JS on
// Float64Arrays, no allocation in the loops: written to be as fast as JavaScript gets, so the
// ratio against it is honest.

/** Eigenvector of the largest eigenvalue of a symmetric 4×4 matrix (row-major, 16 numbers). */
function largestEigenvector(m) {
  const a = Float64Array.from(m);
  const v = new Float64Array(16);
  for (let i = 0; i < 4; i++) v[5 * i] = 1;
  for (let sweep = 0; sweep < 30; sweep++) {
    let off = 0;
    for (let p = 0; p < 4; p++) for (let q = p + 1; q < 4; q++) off += a[4 * p + q] * a[4 * p + q];
    if (off < 1e-300) break;
    for (let p = 0; p < 4; p++) {
      for (let q = p + 1; q < 4; q++) {
        const apq = a[4 * p + q];
        if (apq === 0) continue;
        const theta = (a[4 * q + q] - a[4 * p + p]) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < 4; k++) {
          const akp = a[4 * k + p], akq = a[4 * k + q];
          a[4 * k + p] = c * akp - s * akq;
          a[4 * k + q] = s * akp + c * akq;
        }
        for (let k = 0; k < 4; k++) {
          const apk = a[4 * p + k], aqk = a[4 * q + k];
          a[4 * p + k] = c * apk - s * aqk;
          a[4 * q + k] = s * apk + c * aqk;
        }
        for (let k = 0; k < 4; k++) {
          const vkp = v[4 * k + p], vkq = v[4 * k + q];
          v[4 * k + p] = c * vkp - s * vkq;
          v[4 * k + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  let best = 0;
  for (let i = 1; i < 4; i++) if (a[5 * i] > a[5 * best]) best = i;
  return [v[best], v[4 + best], v[8 + best], v[12 + best]];
}

/**
 * Fits a ≈ s·R·b + T over n points (x, y, z interleaved) and writes the residuals s·R·b + T − a
 * into `out` (3n numbers). Returns the transform and the statistics.
 */
export function jsFit(a, b, out) {
  const n = a.length / 3;
  const ox = a[0], oy = a[1], oz = a[2], px = b[0], py = b[1], pz = b[2];
  let sax = 0, say = 0, saz = 0, sbx = 0, sby = 0, sbz = 0, sbb = 0;
  let xx = 0, xy = 0, xz = 0, yx = 0, yy = 0, yz = 0, zx = 0, zy = 0, zz = 0;
  for (let i = 0; i < 3 * n; i += 3) {
    const ax = a[i] - ox, ay = a[i + 1] - oy, az = a[i + 2] - oz;
    const bx = b[i] - px, by = b[i + 1] - py, bz = b[i + 2] - pz;
    sax += ax; say += ay; saz += az;
    sbx += bx; sby += by; sbz += bz;
    sbb += bx * bx + by * by + bz * bz;
    xx += ax * bx; xy += ax * by; xz += ax * bz;
    yx += ay * bx; yy += ay * by; yz += ay * bz;
    zx += az * bx; zy += az * by; zz += az * bz;
  }
  const ma = [sax / n, say / n, saz / n], mb = [sbx / n, sby / n, sbz / n];
  // F = Σ (a − ā)(b − b̄)ᵀ; Horn's N for the rotation taking b onto a.
  const F = [
    xx - n * ma[0] * mb[0], xy - n * ma[0] * mb[1], xz - n * ma[0] * mb[2],
    yx - n * ma[1] * mb[0], yy - n * ma[1] * mb[1], yz - n * ma[1] * mb[2],
    zx - n * ma[2] * mb[0], zy - n * ma[2] * mb[1], zz - n * ma[2] * mb[2],
  ];
  const varB = sbb - n * (mb[0] * mb[0] + mb[1] * mb[1] + mb[2] * mb[2]);
  // S = Σ b aᵀ = Fᵀ in Horn's notation (b is the source).
  const Sxx = F[0], Sxy = F[3], Sxz = F[6], Syx = F[1], Syy = F[4], Syz = F[7], Szx = F[2], Szy = F[5], Szz = F[8];
  const N = [
    Sxx + Syy + Szz, Syz - Szy, Szx - Sxz, Sxy - Syx,
    Syz - Szy, Sxx - Syy - Szz, Sxy + Syx, Szx + Sxz,
    Szx - Sxz, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy,
    Sxy - Syx, Szx + Sxz, Syz + Szy, -Sxx - Syy + Szz,
  ];
  const [w, x, y, z] = largestEigenvector(N);
  const R = [
    w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z,
  ];
  let tr = 0;
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) tr += R[3 * i + j] * F[3 * i + j];
  const s = tr / varB;
  // Residuals in the shifted coordinates: e = s·R·(b − p) + t′ − (a − o).
  const r0 = s * R[0], r1 = s * R[1], r2 = s * R[2], r3 = s * R[3], r4 = s * R[4], r5 = s * R[5], r6 = s * R[6], r7 = s * R[7], r8 = s * R[8];
  const tx = ma[0] - (r0 * mb[0] + r1 * mb[1] + r2 * mb[2]);
  const ty = ma[1] - (r3 * mb[0] + r4 * mb[1] + r5 * mb[2]);
  const tz = ma[2] - (r6 * mb[0] + r7 * mb[1] + r8 * mb[2]);
  let ex2 = 0, ey2 = 0, ez2 = 0, mx = 0, my = 0, mz = 0, md = 0, worst = -1;
  for (let i = 0; i < 3 * n; i += 3) {
    const bx = b[i] - px, by = b[i + 1] - py, bz = b[i + 2] - pz;
    const ex = r0 * bx + r1 * by + r2 * bz + tx - (a[i] - ox);
    const ey = r3 * bx + r4 * by + r5 * bz + ty - (a[i + 1] - oy);
    const ez = r6 * bx + r7 * by + r8 * bz + tz - (a[i + 2] - oz);
    out[i] = ex; out[i + 1] = ey; out[i + 2] = ez;
    ex2 += ex * ex; ey2 += ey * ey; ez2 += ez * ez;
    const ax = Math.abs(ex), ay = Math.abs(ey), az = Math.abs(ez);
    if (ax > mx) mx = ax;
    if (ay > my) my = ay;
    if (az > mz) mz = az;
    const d = ex * ex + ey * ey + ez * ez;
    if (d > md) { md = d; worst = i / 3; }
  }
  return {
    scale: s, rotation: R, translation: [ox + tx - (r0 * px + r1 * py + r2 * pz), oy + ty - (r3 * px + r4 * py + r5 * pz), oz + tz - (r6 * px + r7 * py + r8 * pz)],
    meanError: Math.sqrt((ex2 + ey2 + ez2) / (3 * n)), rms: [Math.sqrt(ex2 / n), Math.sqrt(ey2 / n), Math.sqrt(ez2 / n)], maxAbs: [mx, my, mz], maxDistance: Math.sqrt(md), worstPoint: worst,
  };
}
