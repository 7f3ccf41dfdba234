#!/usr/bin/env node
// Fits B → A (a = S·R·b + T) from two point files and prints the result as JSON. Lengths are in
// the files' unit. Build first (npm run build), then:
//   node examples/fit-csv.mjs A.csv B.csv [similarity|rigid]
import { readFileSync } from 'node:fs';
import { coordinates, fit, pairPoints, parsePoints, ProcrustesError } from '../web/dist/lib/procrustes.js';

const [fileA, fileB, kind = 'similarity'] = process.argv.slice(2);
if (!fileA || !fileB || !['similarity', 'rigid'].includes(kind)) {
  console.error('usage: node examples/fit-csv.mjs A.csv B.csv [similarity|rigid]');
  process.exit(2);
}

try {
  const a = parsePoints(readFileSync(fileA, 'utf8'));
  const b = parsePoints(readFileSync(fileB, 'utf8'));
  const pairing = pairPoints(a, b);
  const r = fit(
    coordinates(a, pairing.pairs.map((p) => p.a)),
    coordinates(b, pairing.pairs.map((p) => p.b)),
    { model: { kind } },
  );
  const t = r.transform;
  const residuals = Object.fromEntries(
    pairing.pairs.map((p, i) => {
      const [dx, dy, dz] = r.residuals.subarray(3 * i, 3 * i + 3);
      const loo = r.leaveOneOut?.[i] ?? null;
      return [p.id, { dx, dy, dz, d: r.distances[i], inFit: r.inFit[i], leaveOneOut: Number.isFinite(loo) ? loo : null }];
    }),
  );
  const result = {
    model: r.model.kind,
    parameters: { scale: t.scale, scalePpm: t.scalePpm, translation: t.translation, cardanDegrees: t.cardanDegrees, rotation: t.rotation, quaternion: t.quaternion },
    sigma: r.sigma,
    statistics: { ...r.used, redundancy: r.redundancy, sigma0: r.sigma0 },
    onlyA: pairing.onlyA,
    onlyB: pairing.onlyB.map((p) => p.id),
    warnings: r.warnings,
    residuals,
  };
  console.log(JSON.stringify(result, null, 2));
} catch (e) {
  if (!(e instanceof ProcrustesError)) throw e;
  console.error(`error (${e.code}): ${e.message}`);
  process.exit(1);
}
