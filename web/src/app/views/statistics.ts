// The statistics that decide: the verdict banner (which rule failed), the global test of the
// variance factor, the outlier tests' levels and critical values, the data-snooping trail, and
// the parameters' correlation matrix. Figures come from the rigorous adjustment; without stated
// uncertainties σ0 is estimated and the tests are the studentised (τ) variant.
import type { Rule } from '../../engine/verdict';
import { fixed, sigma } from '../../lib/format';
import { unitSlug } from '../../lib/units';
import type { MessageKey, T } from '../../i18n/i18n';
import { append, data, h } from '../dom';
import { errorText } from '../messages';
import type { Ctx, Section } from '../view';
import { packedAt, packedCount, type PackedStrings } from '../../lib/packed';

/** Point i's ID, or its 1-based number where the pairing has none. */
const nameOf = (ids: PackedStrings, i: number) => (i >= 0 && i < packedCount(ids) ? packedAt(ids, i) : String(i + 1));

const PARAMETER_LABELS = ['Tx', 'Ty', 'Tz', 'εX', 'εY', 'εZ', 'S'];
/** Rows whose value is a catalogue sentence, not a figure: interface text, not data. */
const PROSE = new Set<MessageKey>(['stats.model', 'stats.global', 'stats.levels']);

/** A p-value readable at any size: two significant digits, in exponent form below 10⁻⁴. */
function pValue(p: number): string {
  return p < 1e-4 ? p.toExponential(1) : sigma(p);
}

function ruleText(c: Ctx, r: Rule, ids: PackedStrings): string {
  const { t, state } = c;
  const unit = t(`units.${unitSlug(state.residualUnit)}`);
  const d = state.decimals;
  const point = r.point >= 0 ? nameOf(ids, r.point) : '';
  const params = { value: fixed(r.value, r.code === 'bar' ? 2 : d), limit: fixed(r.limit, r.code === 'bar' ? 2 : d), unit, point };
  if (r.code === 'global_test') return t(r.passed ? 'verdict.global_test.pass' : 'verdict.global_test.fail', { omega: fixed(r.value, 2), critical: fixed(r.limit, 2) });
  if (r.code === 'outliers') return t(r.passed ? 'verdict.outliers.pass' : 'verdict.outliers.fail', { count: r.value, point });
  if (r.code === 'snooped') return t('verdict.snooped.fail', { count: r.value, ids: (r.points ?? []).map((k) => nameOf(ids, k)).join(', ') });
  return t(`verdict.${r.code}.${r.passed ? 'pass' : 'fail'}` as MessageKey, params);
}

function verdictBanner(c: Ctx, ids: PackedStrings): HTMLElement | null {
  const v = c.result.verdict;
  if (!v) return null;
  const { t } = c;
  return h('div', { class: `verdict ${v.passed ? 'verdict-pass' : 'verdict-fail'}`, attrs: { 'data-testid': 'verdict', role: 'status' } },
    h('p', { class: 'verdict-head' }, t(v.passed ? 'verdict.pass' : 'verdict.fail')),
    h('ul', {}, v.rules.map((r) => h('li', { class: r.passed ? 'rule-pass' : 'rule-fail', attrs: { 'data-rule': r.code } }, ruleText(c, r, ids)))),
  );
}

function correlation(t: T, values: number[], free: boolean[]): HTMLElement {
  const idx = free.flatMap((f, k) => (f ? [k] : []));
  return h('table', { class: 'matrix correlation', attrs: { 'aria-label': t('stats.correlation'), 'data-testid': 'correlation' } },
    h('thead', {}, h('tr', {}, h('td', {}), idx.map((k) => h('th', { attrs: { scope: 'col' } }, data(PARAMETER_LABELS[k], 'axis'))))),
    h('tbody', {}, idx.map((r) => h('tr', {}, h('th', { attrs: { scope: 'row' } }, data(PARAMETER_LABELS[r], 'axis')), idx.map((k) => h('td', {}, data(fixed(values[7 * r + k], 3))))))),
  );
}

function render(c: Ctx): HTMLElement {
  const { t, result } = c;
  const section = h('section', { class: 'statistics', attrs: { 'aria-labelledby': 'stats-title', 'data-testid': 'statistics' } }, h('h2', { id: 'stats-title' }, t('stats.title')));
  const fit = result.fit?.ok ? result.fit.value : null;
  if (!fit || !result.pairing?.ok) return section;
  const ids = result.pairing.value.ids;
  const banner = verdictBanner(c, ids);
  if (banner) section.append(banner);
  if (result.rigorousError) section.append(h('p', { class: 'error', attrs: { 'data-testid': 'rigorous-error' } }, t('stats.unavailable', { message: errorText(t, result.rigorousError, ids) })));
  const rig = fit.rigorous;
  if (!rig) return section;
  const adj = rig.report;
  const g = adj.global;
  const lv = adj.testOptions;
  const pct = (x: number) => `${Number((x * 100).toPrecision(3))} %`;
  const unit = t(`units.${unitSlug(c.state.residualUnit)}`);
  // With unit weights (σ = 1 in the input unit) σ̂0 is a length; with stated σ, a ratio.
  const sigma0Text = (v: number) => (rig.known ? fixed(v, 3) : `${fixed(v * fit.residualFactor, c.state.decimals)} ${unit}`);
  const rows: [MessageKey, string][] = [
    ['stats.model', t(rig.known ? 'stats.known' : 'stats.estimated')],
    // With unit weights (σ = 1 in the input unit) σ̂0 is a length; with stated σ, a ratio.
    [rig.known ? 'stats.sigma0' : 'stats.sigma0Length', sigma0Text(adj.sigma0)],
    ['stats.redundancy', String(adj.redundancy)],
    ['stats.global', g.tested ? t('stats.globalLine', { omega: fixed(g.omega, 2), r: g.redundancy, critical: fixed(g.critical, 2), p: pValue(g.pValue), alpha: pct(lv.alpha) }) : t('stats.globalUntested')],
    ['stats.levels', t('stats.levelsLine', { alpha0: pct(lv.alpha0), beta: pct(lv.beta), w: fixed(adj.tests.wCritical, 2), t3: fixed(adj.tests.t3Critical, 2) })],
    ['stats.largest', adj.tests.largest >= 0 ? nameOf(ids, adj.tests.largest) : '—'],
    ['stats.iterations', String(adj.iterations)],
  ];
  append(section, [
    rig.assumedExact.length ? h('p', { class: 'warn' }, t('stats.assumedExact', { frames: rig.assumedExact.map((i) => 'AB'[i]).join(', ') })) : null,
    h('div', { class: 'scroll' }, h('table', { class: 'summary', attrs: { 'data-testid': 'stats-table' } }, h('tbody', {}, rows.map(([k, v]) => h('tr', {}, h('th', { attrs: { scope: 'row' } }, t(k)), h('td', {}, PROSE.has(k) ? v : data(v))))))),
    h('p', { class: 'hint' }, t(rig.known ? 'stats.noteKnown' : 'stats.noteEstimated')),
    adj.snooping.length
      ? h('div', { attrs: { 'data-testid': 'snooping' } },
          h('h3', {}, t('stats.snooping')),
          // Each round: the adjustment's σ̂0 and largest test; a rejected point is removed before the next.
          h('ol', {}, adj.snooping.map((s) => {
            const params = { id: nameOf(ids, s.point), statistic: fixed(s.statistic, 2), critical: fixed(s.critical, 2), sigma0: sigma0Text(s.sigma0) };
            return h('li', {}, t(s.removed ? 'stats.snoopStep' : 'stats.snoopEnd', params));
          })),
        )
      : null,
    h('h3', {}, t('stats.correlation')),
    h('div', { class: 'scroll' }, correlation(t, adj.correlation, adj.free)),
  ]);
  return section;
}

export const statistics: Section = {
  deps: (c) => [c.lang, c.result.fit, c.result.verdict, c.result.rigorousError, c.result.pairing, c.state.decimals, c.state.residualUnit],
  render,
};
