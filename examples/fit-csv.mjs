#!/usr/bin/env node
// Fits B → A (a = S·R·b + T) from two point files and prints the result as JSON. Lengths are in
// the files' unit. It uses the built package (web/dist/lib), so build first (npm run build), then:
//   node examples/fit-csv.mjs A.csv B.csv [similarity|rigid] [--fixed-scale S] [--exclude ID,ID...]
// Exit codes: 0 done, 1 the input cannot be fitted (the message says why), 2 wrong arguments.
import { readFileSync } from 'node:fs';
import { coordinates, decodeFile, fit, pairPoints, parseNumber, parsePoints, ProcrustesError, unpack, warningMessage } from '../web/dist/lib/procrustes.js';

const USAGE = 'usage: node examples/fit-csv.mjs A.csv B.csv [similarity|rigid] [--fixed-scale S] [--exclude ID,ID...]';

/** Prints one line and exits; no stack trace for input the user can fix. */
function fail(message, code) {
  console.error(message);
  process.exit(code);
}

function readArgs(argv) {
  const files = [];
  let kind = 'similarity';
  let fixedScale;
  let exclude = [];
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const value = () => (i + 1 < argv.length ? argv[++i] : fail(`error: ${arg} needs a value\n${USAGE}`, 2));
    if (arg === '--fixed-scale') {
      const text = value();
      try {
        fixedScale = parseNumber(text);
      } catch (e) {
        if (!(e instanceof ProcrustesError)) throw e;
        fail(`error (${e.code}): --fixed-scale: ${e.message}`, 2);
      }
    } else if (arg === '--exclude') {
      exclude = value().split(',').map((id) => id.trim()).filter((id) => id !== '');
    } else if (arg === 'similarity' || arg === 'rigid') {
      kind = arg;
    } else if (arg.startsWith('--')) {
      fail(`error: unknown option ${arg}\n${USAGE}`, 2);
    } else {
      files.push(arg);
    }
  }
  if (files.length !== 2) fail(USAGE, 2);
  const model = fixedScale === undefined ? { kind } : { kind: 'fixed_scale', scale: fixedScale };
  return { files, model, exclude };
}

function readPoints(path) {
  let bytes;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    fail(`error: cannot read ${path}: ${e.code === 'ENOENT' ? 'no such file' : (e.code ?? e.message)}`, 1);
  }
  try {
    return parsePoints(decodeFile(bytes));
  } catch (e) {
    if (!(e instanceof ProcrustesError)) throw e;
    fail(`error (${e.code}): ${path}: ${e.message}`, 1);
  }
}

const { files, model, exclude } = readArgs(process.argv.slice(2));
const [a, b] = files.map(readPoints);

try {
  const pairing = pairPoints(a, b);
  const ids = unpack(pairing.ids);
  const unknown = exclude.filter((id) => !ids.includes(id));
  if (unknown.length > 0) fail(`error: --exclude: no common point has the ID ${unknown.join(', ')}`, 2);
  const weights = ids.map((id) => (exclude.includes(id) ? 0 : 1));
  const r = fit(
    coordinates(a, pairing.a),
    coordinates(b, pairing.b),
    { model, weights },
  );
  const t = r.transform;
  const residuals = Object.fromEntries(
    ids.map((id, i) => {
      const [dx, dy, dz] = r.residuals.subarray(3 * i, 3 * i + 3);
      const loo = r.leaveOneOut?.[i] ?? null;
      return [id, { dx, dy, dz, d: r.distances[i], inFit: r.inFit[i], leaveOneOut: Number.isFinite(loo) ? loo : null }];
    }),
  );
  const note = (n) => ({ ...n, message: warningMessage(n.code, n.details) });
  const worst = (s) => ({ ...s, worstPoint: s.worstPoint >= 0 ? ids[s.worstPoint] : null });
  const result = {
    model: r.model.kind,
    ...(r.model.kind === 'fixed_scale' ? { fixedScale: r.model.scale } : {}),
    parameters: { scale: t.scale, scalePpm: t.scalePpm, translation: t.translation, cardanDegrees: t.cardanDegrees, rotation: t.rotation, quaternion: t.quaternion },
    sigma: r.sigma,
    statistics: { ...worst(r.used), redundancy: r.redundancy, sigma0: r.sigma0 },
    excluded: exclude,
    onlyA: unpack(pairing.onlyA),
    onlyB: unpack(pairing.onlyB.ids),
    notes: { a: a.notes.map(note), b: b.notes.map(note) },
    warnings: r.warnings,
    residuals,
  };
  console.log(JSON.stringify(result, null, 2));
} catch (e) {
  if (!(e instanceof ProcrustesError)) throw e;
  fail(`error (${e.code}): ${e.message}`, 1);
}
