// The residual table: one row per common point, sortable, with an "in fit" checkbox that refits.
// It stays when the fit fails (fewer than three ticked points), so every point can be ticked
// back in, with the reason beside it.
import type { ResidualRow } from '../../engine/pipeline';
import { fixed, signed } from '../../lib/format';
import { unitSlug } from '../../lib/units';
import type { MessageKey } from '../../i18n/i18n';
import { SORT_COLUMNS, type SortColumn } from '../../state/state';
import { append, data, h } from '../dom';
import { errorText } from '../messages';
import type { Ctx, Section } from '../view';

const COLUMNS = SORT_COLUMNS.map((column) => ({ column, key: `residuals.${column}` as const satisfies MessageKey }));

const collator = new Intl.Collator(undefined, { numeric: true });

/** Rows drawn at most; the CSV and JSON exports always hold every point. */
export const MAX_ROWS = 2000;

/** Rows in the state's sort order: error columns by magnitude, NaN last either way. */
export function sortRows(rows: ResidualRow[], column: SortColumn, descending: boolean): ResidualRow[] {
  const key = (r: ResidualRow): number | string => {
    if (column === 'order') return r.order;
    if (column === 'id') return r.id;
    return Math.abs(r[column]);
  };
  const dir = descending ? -1 : 1;
  return [...rows].sort((p, q) => {
    const a = key(p);
    const b = key(q);
    if (typeof a === 'string' || typeof b === 'string') return dir * collator.compare(String(a), String(b)) || p.order - q.order;
    if (Number.isNaN(a) !== Number.isNaN(b)) return Number.isNaN(a) ? 1 : -1;
    return dir * (a - b) || p.order - q.order;
  });
}

function render(c: Ctx): HTMLElement {
  const { t, act, state, result } = c;
  const section = h('section', { class: 'residuals', attrs: { 'aria-labelledby': 'residuals-title' } }, h('h2', { id: 'residuals-title' }, t('residuals.title')));
  if (!result.pairing?.ok) return section;
  const pairing = result.pairing.value;
  const fit = result.fit;
  const excluded = new Set(state.excluded);
  // Without a fit the rows still list every point, so that points can be ticked back in.
  const rows: ResidualRow[] = fit?.ok
    ? fit.value.rows
    : pairing.pairs.map((p, i) => ({ order: i, id: p.id, inFit: !excluded.has(p.id), dx: NaN, dy: NaN, dz: NaN, d: NaN, loo: NaN, overTolerance: false, w: NaN, test: NaN, rejected: false, mdb: NaN }));
  const dec = state.decimals;
  const { column, descending } = state.sort;
  const head = h('tr', {},
    COLUMNS.map((col) =>
      h('th', { attrs: { scope: 'col', 'aria-sort': col.column === column ? (descending ? 'descending' : 'ascending') : 'none' } },
        h('button', {
          class: 'sort',
          attrs: { type: 'button', title: t('residuals.sortBy', { column: t(col.key) }), 'data-testid': `sort-${col.column}`, 'data-focus': `sort-${col.column}` },
          on: { click: () => act.sort(col.column) },
        }, t(col.key)),
      ),
    ),
    h('th', { attrs: { scope: 'col' } }, t('residuals.inFit')),
  );
  const body = sortRows(rows, column, descending).slice(0, MAX_ROWS).map((r) =>
    h('tr', { class: [r.inFit ? '' : 'excluded', r.overTolerance || r.rejected ? 'over' : ''].filter(Boolean).join(' '), attrs: { 'data-testid': 'residual-row', 'data-id': r.id } },
      h('td', {}, data(String(r.order + 1))),
      h('th', { attrs: { scope: 'row' } }, data(r.id, 'id')),
      [r.dx, r.dy, r.dz].map((v) => h('td', {}, data(signed(v, dec)))),
      h('td', {}, data(fixed(r.d, dec)), r.overTolerance ? h('span', { class: 'flag' }, t('residuals.overTolerance')) : null),
      h('td', {}, data(fixed(r.loo, dec))),
      h('td', {}, data(fixed(r.w, dec + 1))),
      h('td', { class: r.rejected ? 'rejected' : '' }, data(fixed(r.test, 2)), r.rejected ? h('span', { class: 'flag' }, t('residuals.rejected')) : null),
      h('td', {}, data(fixed(r.mdb, dec))),
      h('td', {},
        h('input', {
          attrs: { type: 'checkbox', 'aria-label': t('residuals.inFitLabel', { id: r.id }), 'data-testid': 'in-fit', 'data-focus': `in-fit:${r.id}` },
          props: { checked: r.inFit },
          on: { change: (e) => act.toggle(r.id, (e.target as HTMLInputElement).checked) },
        }),
        r.inFit ? null : h('span', { class: 'flag' }, t('residuals.excludedMark')),
      ),
    ),
  );
  append(section, [
    fit && !fit.ok ? h('p', { class: 'error', attrs: { 'data-testid': 'residuals-error' } }, errorText(t, fit.error)) : null,
    h('div', { class: 'scroll' },
      h('table', { attrs: { 'data-testid': 'residual-table' } },
        h('caption', {}, t('residuals.caption', { unit: t(`units.${unitSlug(state.residualUnit)}`) })),
        h('thead', {}, head),
        h('tbody', {}, body),
      ),
    ),
    rows.length > MAX_ROWS ? h('p', { class: 'hint' }, t('residuals.truncated', { shown: MAX_ROWS, count: rows.length })) : null,
    fit?.ok
      ? h('div', { class: 'row no-print' },
          h('button', { attrs: { type: 'button', 'data-testid': 'export-csv', 'data-focus': 'export-csv' }, on: { click: () => act.download('residuals') } }, t('residuals.exportCsv')),
          h('button', { attrs: { type: 'button', 'data-testid': 'export-json', 'data-focus': 'export-json' }, on: { click: () => act.download('result') } }, t('residuals.exportJson')),
        )
      : null,
  ]);
  return section;
}

export const residuals: Section = {
  deps: (c) => [c.lang, c.result.pairing, c.result.fit, c.state.sort, c.state.decimals, c.state.excluded, c.state.residualUnit],
  render,
};
