// The residual table: one row per common point, sortable, with an "in fit" checkbox that refits.
import { fixed, signed } from '../../lib/format';
import { unitSlug } from '../../lib/units';
import { t, type MessageKey } from '../../i18n/i18n';
import type { ResidualRow } from '../compute';
import { data, h } from '../dom';
import type { AppState, SortColumn } from '../state';

const COLUMNS: { column: SortColumn; key: MessageKey; numeric: boolean }[] = [
  { column: 'order', key: 'residuals.order', numeric: true },
  { column: 'id', key: 'residuals.id', numeric: false },
  { column: 'dx', key: 'residuals.dx', numeric: true },
  { column: 'dy', key: 'residuals.dy', numeric: true },
  { column: 'dz', key: 'residuals.dz', numeric: true },
  { column: 'd', key: 'residuals.d', numeric: true },
  { column: 'loo', key: 'residuals.loo', numeric: true },
];

const collator = new Intl.Collator(undefined, { numeric: true });

/** Rows drawn at most; the CSV and JSON exports always hold every point. */
export const MAX_ROWS = 2000;

/** Rows in the state's sort order; NaN sorts last either way. */
export function sortRows(rows: ResidualRow[], column: SortColumn, descending: boolean): ResidualRow[] {
  const key = (r: ResidualRow) => (column === 'order' ? r.order : column === 'id' ? r.id : r[column]);
  const dir = descending ? -1 : 1;
  return [...rows].sort((p, q) => {
    const a = key(p);
    const b = key(q);
    if (typeof a === 'string' || typeof b === 'string') return dir * collator.compare(String(a), String(b)) || p.order - q.order;
    if (Number.isNaN(a) !== Number.isNaN(b)) return Number.isNaN(a) ? 1 : -1;
    return dir * ((a as number) - (b as number)) || p.order - q.order;
  });
}

export interface ResidualActions {
  sort(column: SortColumn): void;
  toggle(id: string, inFit: boolean): void;
  exportCsv(): void;
  exportJson(): void;
}

export function residualTable(state: AppState, rows: ResidualRow[], act: ResidualActions): HTMLElement {
  const dec = state.decimals;
  const { column, descending } = state.sort;
  const head = h(
    'tr',
    {},
    COLUMNS.map((c) =>
      h(
        'th',
        { attrs: { scope: 'col', 'aria-sort': c.column === column ? (descending ? 'descending' : 'ascending') : 'none' } },
        h('button', {
          class: 'sort',
          attrs: { type: 'button', title: t('residuals.sortBy', { column: t(c.key) }), 'data-testid': `sort-${c.column}` },
          on: { click: () => act.sort(c.column) },
        }, t(c.key)),
      ),
    ),
    h('th', { attrs: { scope: 'col' } }, t('residuals.inFit')),
  );
  const sorted = sortRows(rows, column, descending);
  const body = sorted.slice(0, MAX_ROWS).map((r) =>
    h(
      'tr',
      {
        class: [r.inFit ? '' : 'excluded', r.overTolerance ? 'over' : ''].filter(Boolean).join(' '),
        attrs: { 'data-testid': 'residual-row', 'data-id': r.id },
      },
      h('td', {}, data(String(r.order + 1))),
      h('th', { attrs: { scope: 'row' } }, data(r.id, 'id')),
      [r.dx, r.dy, r.dz].map((v) => h('td', {}, data(signed(v, dec)))),
      h('td', {}, data(fixed(r.d, dec)), r.overTolerance ? h('span', { class: 'flag' }, t('residuals.overTolerance')) : null),
      h('td', {}, data(fixed(r.loo, dec))),
      h('td', {},
        h('input', {
          attrs: { type: 'checkbox', 'aria-label': t('residuals.inFitLabel', { id: r.id }), 'data-testid': 'in-fit' },
          props: { checked: r.inFit },
          on: { change: (e) => act.toggle(r.id, (e.target as HTMLInputElement).checked) },
        }),
        r.inFit ? null : h('span', { class: 'flag' }, t('residuals.excludedMark')),
      ),
    ),
  );
  return h(
    'section',
    { class: 'residuals', attrs: { 'aria-labelledby': 'residuals-title' } },
    h('h2', { id: 'residuals-title' }, t('residuals.title')),
    h('table', { attrs: { 'data-testid': 'residual-table' } },
      h('caption', {}, t('residuals.caption', { unit: t(`units.${unitSlug(state.residualUnit)}`) })),
      h('thead', {}, head),
      h('tbody', {}, body),
    ),
    rows.length > MAX_ROWS ? h('p', { class: 'hint' }, t('residuals.truncated', { shown: MAX_ROWS, count: rows.length })) : null,
    h('div', { class: 'row no-print' },
      h('button', { attrs: { type: 'button', 'data-testid': 'export-csv' }, on: { click: act.exportCsv } }, t('residuals.exportCsv')),
      h('button', { attrs: { type: 'button', 'data-testid': 'export-json' }, on: { click: act.exportJson } }, t('residuals.exportJson')),
    ),
  );
}
