// The method comparison: one table of figures for every method, and one chart per method on a
// shared scale, as the paper argues with Figs 2-4.
import { FIGURES, figure, type Comparison, type MethodResult } from '../../lib/compare';
import { fixed } from '../../lib/format';
import type { Pairing } from '../../lib/pairing';
import { unitSlug } from '../../lib/units';
import { t } from '../../i18n/i18n';
import { data, h, nextId } from '../dom';
import { errorText } from '../messages';
import type { AppState, ExternalResult } from '../state';
import { chartRange, errorChart, type ChartData, type ChartHandle } from './chart';


export function methodLabel(m: MethodResult): HTMLElement {
  return m.kind === 'external' ? data(m.name, 'user') : h('span', {}, t(`method.${m.kind}`));
}

export interface CompareActions {
  set(externals: ExternalResult[]): void;
}

/** Editors for the external results. Rendered once, like the point panes. */
export function externalEditors(state: AppState, act: CompareActions): HTMLElement {
  const list = h('div', { class: 'externals' });
  const draw = () => {
    list.replaceChildren(
      ...state.externals.map((e, i) => {
        const nameId = nextId('ext-name');
        const textId = nextId('ext-points');
        const change = (patch: Partial<ExternalResult>) => {
          state.externals[i] = { ...state.externals[i], ...patch };
          act.set(state.externals);
        };
        return h('div', { class: 'external', attrs: { 'data-testid': 'external' } },
          h('label', { attrs: { for: nameId } }, t('compare.externalName')),
          h('input', { id: nameId, attrs: { type: 'text' }, props: { value: e.name }, on: { input: (ev) => change({ name: (ev.target as HTMLInputElement).value }) } }),
          h('label', { attrs: { for: textId } }, t('compare.externalPoints')),
          h('textarea', { id: textId, attrs: { rows: 5, spellcheck: 'false', wrap: 'off', 'data-testid': 'external-points' }, props: { value: e.text }, on: { input: (ev) => change({ text: (ev.target as HTMLTextAreaElement).value }) } }),
          h('button', { attrs: { type: 'button' }, on: { click: () => { state.externals.splice(i, 1); act.set(state.externals); draw(); } } }, t('compare.remove')),
        );
      }),
      h('button', {
        attrs: { type: 'button', 'data-testid': 'add-external' },
        on: { click: () => { state.externals.push({ name: t('compare.externalDefault', { n: state.externals.length + 1 }), text: '' }); act.set(state.externals); draw(); } },
      }, t('compare.add')),
    );
  };
  draw();
  return list;
}

export interface ComparisonView {
  element: HTMLElement;
  charts: ChartHandle[];
}

export function comparisonView(state: AppState, c: Comparison, pairing: Pairing, factor: number): ComparisonView {
  const unit = t(`units.${unitSlug(state.residualUnit)}`);
  const dec = state.decimals;
  const head = h('tr', {},
    h('th', { attrs: { scope: 'col' } }, t('compare.method')),
    FIGURES.map((f) => h('th', { attrs: { scope: 'col' } }, t(`compare.${f}`))),
    h('th', { attrs: { scope: 'col' } }, t('compare.n')),
  );
  const rows = c.methods.map((m, i) =>
    h('tr', { attrs: { 'data-testid': 'compare-row', 'data-kind': m.kind } },
      h('th', { attrs: { scope: 'row' } }, methodLabel(m)),
      FIGURES.map((f) => {
        const best = c.best[f].includes(i);
        return h('td', { class: best ? 'best' : '', attrs: { 'data-figure': f } },
          data(m.stats ? fixed(figure(m.stats, f) * factor, dec) : '—'),
          best ? h('span', { class: 'star', attrs: { title: t('compare.best') } }, h('span', { attrs: { 'aria-hidden': 'true', 'data-raw': true } }, '★'), h('span', { class: 'visually-hidden' }, t('compare.best'))) : null,
        );
      }),
      h('td', {}, data(m.stats ? String(m.stats.count) : '—')),
    ),
  );
  const notes = c.methods.flatMap((m) => [
    m.error ? h('li', { class: 'error' }, t('compare.failed', { name: m.name || t(`method.${m.kind as 'similarity'}`), message: errorText(m.error) })) : null,
    m.missing.length ? h('li', {}, t('compare.missing', { name: m.name, ids: m.missing.join(', ') })) : null,
  ]);
  const ids = pairing.pairs.map((p) => p.id);
  const sets: ChartData[] = c.methods.map((m) => {
    const col = (k: number) => Float64Array.from(ids, (_, i) => m.residuals[3 * i + k] * factor);
    return { ids, dx: col(0), dy: col(1), dz: col(2) };
  });
  const range = chartRange(sets, state.tolerance);
  const charts = c.methods.map((m, i) =>
    errorChart(sets[i], { title: methodLabel(m), unit, tolerance: state.tolerance, decimals: dec, range }, `compare-chart-${i}`),
  );
  const element = h('div', { attrs: { 'data-testid': 'comparison' } },
    h('table', { attrs: { 'data-testid': 'compare-table' } }, h('caption', {}, t('compare.caption', { unit })), h('thead', {}, head), h('tbody', {}, rows)),
    notes.some(Boolean) ? h('ul', { class: 'notes' }, notes) : null,
    h('h3', {}, t('compare.charts')),
    h('div', { class: 'chart-grid' }, charts.map((ch) => ch.element)),
  );
  return { element, charts };
}
