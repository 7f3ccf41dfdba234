// The pass/fail verdict of a station move: the user's rules (max |d|, M, the scale-bar error over
// its stated uncertainty) and, where the adjustment tests them, the global test and the outlier
// tests. Each rule says its figure and its limit, so the banner can name the one that failed.
import type { BarCheck } from '../lib/scale-bars';
import { numberField } from './field';
import type { Solved } from './pipeline';

export const RULES = ['max_d', 'mean_error', 'bar', 'global_test', 'outliers', 'snooped'] as const;
export type RuleCode = (typeof RULES)[number];

export interface Rule {
  code: RuleCode;
  passed: boolean;
  /** The figure tested (residual unit for lengths; a ratio for the bar; Ω for the global test;
   * the number of rejected points for the outliers). */
  value: number;
  limit: number;
  /** The point concerned (worst |d|, largest test), or −1. */
  point: number;
  /** For `snooped`: every point removed, in order. */
  points?: number[];
}

export interface Verdict {
  passed: boolean;
  rules: Rule[];
}

/** A positive limit typed in a field, or null (empty or not a positive number: no rule). */
function limit(text: string): number | null {
  const f = numberField(text, (v) => v > 0, '> 0');
  return f.ok ? f.value : null;
}

/** The verdict on a fit, or null when no rule applies. `tolerance` and `meanError` are in the
 * residual unit (0 / empty when off). */
export function verdictOf(s: Solved, tolerance: number, meanError: string, barRatio: string, bars: BarCheck | null): Verdict | null {
  const rules: Rule[] = [];
  const r = s.report;
  const f = s.residualFactor;
  if (tolerance > 0) rules.push({ code: 'max_d', passed: r.used.maxDistance * f <= tolerance, value: r.used.maxDistance * f, limit: tolerance, point: s.worst });
  const m = limit(meanError);
  if (m !== null) rules.push({ code: 'mean_error', passed: r.used.meanError * f <= m, value: r.used.meanError * f, limit: m, point: -1 });
  const ratio = limit(barRatio);
  const method = bars?.methods.find((x) => x.kind !== 'external' && x.kind === r.model.kind) ?? bars?.methods[0];
  if (ratio !== null && method && Number.isFinite(method.uncertaintyRatio)) {
    rules.push({ code: 'bar', passed: method.uncertaintyRatio <= ratio, value: method.uncertaintyRatio, limit: ratio, point: -1 });
  }
  const adj = s.rigorous?.report;
  if (adj?.global.tested) rules.push({ code: 'global_test', passed: adj.global.passed, value: adj.global.omega, limit: adj.global.critical, point: -1 });
  if (adj) {
    const rejected = adj.tests.rejected.filter(Boolean).length;
    rules.push({ code: 'outliers', passed: rejected === 0, value: rejected, limit: 0, point: adj.tests.largest });
    // Points data snooping took out are named in the verdict, so a PASS never hides them; the
    // user decides whether the station move stands without them.
    const removed = adj.snooping.filter((x) => x.removed);
    if (removed.length) rules.push({ code: 'snooped', passed: false, value: removed.length, limit: 0, point: removed[0].point, points: removed.map((x) => x.point) });
  }
  return rules.length ? { passed: rules.every((x) => x.passed), rules } : null;
}
