// The residual table: one row per common point, sortable, with an "in fit" checkbox that refits.
// It stays when the fit fails (fewer than three ticked points), so every point can be ticked
// back in, with the reason beside it.
//
// Every row is reachable by scrolling, and only the rows in view (and a few either side) are in
// the DOM: the rows have one fixed height, a @tanstack/virtual-core Virtualizer says which are in
// view, and two spacer rows stand in for the others. The columns are the engine's typed arrays and
// the order comes sorted from the engine, so a redraw costs the same at 10⁶ points as at 9. The
// heading stays in view (sticky). Printing shows, in place of the window, a plain table of the
// first PRINT_ROWS rows in the table's order, built only when the page is printed.
import { Virtualizer, elementScroll, observeElementOffset, observeElementRect } from '@tanstack/virtual-core';
import { IN_FIT, OVER_TOLERANCE, REJECTED, emptyResiduals, sortOrder, type Residuals } from '../../engine/residuals';
import { fixed, signed } from '../../lib/format';
import { packedAt, type PackedStrings } from '../../lib/packed';
import type { Pairing } from '../../lib/pairing';
import { unitSlug } from '../../lib/units';
import type { MessageKey } from '../../i18n/i18n';
import { SORT_COLUMNS, type SortColumn } from '../../state/state';
import { append, data, h } from '../dom';
import { errorText } from '../messages';
import type { Actions, Ctx, Section } from '../view';

const COLUMNS = SORT_COLUMNS.map((column) => ({ column, key: `residuals.${column}` as const satisfies MessageKey }));

/** Height of a body row in px; styles.css (.residual-scroll tbody) gives the rows this height,
 * and the table measures the first row once mounted in case the page's fonts differ. */
export const ROW_HEIGHT = 28;
/** Rows drawn beyond each edge of the view. */
const OVERSCAN = 5;
/** The scroll box's height before it is measured (its max-height in styles.css, 30rem at 16 px). */
const VIEW_HEIGHT = 480;
/** Up to this many rows the table is drawn whole, without the virtualizer. */
const WHOLE_ROWS = 60;
/** Rows printed, in the table's order; the CSV export holds every point. */
export const PRINT_ROWS = 2000;

/** What one calculator's table keeps between redraws: a redraw (a point unticked) builds the
 * section anew, and the scroll position must survive it. */
interface Memory {
  /** The table the offset belongs to: count and sort; another table starts at the top. */
  key: string;
  offset: number;
  /** Unsubscribes the current virtualizer. */
  cleanup: (() => void) | null;
  /** Builds (or drops) the print table of the section now shown. */
  print: ((on: boolean) => void) | null;
}

const memories = new WeakMap<Actions, Memory>();

function memoryOf(act: Actions): Memory {
  let m = memories.get(act);
  if (!m) {
    const memory: Memory = { key: '', offset: 0, cleanup: null, print: null };
    m = memory;
    memories.set(act, m);
    // Once per calculator; they call whichever section is shown.
    window.addEventListener('beforeprint', () => memory.print?.(true));
    window.addEventListener('afterprint', () => memory.print?.(false));
    window.matchMedia?.('print').addEventListener?.('change', (e) => memory.print?.(e.matches));
  }
  return m;
}

/** Columns without figures for a pairing and the excluded IDs (no fit), built once per pair. */
const unfitted = new WeakMap<Pairing, { excluded: readonly string[]; r: Residuals }>();
function withoutFit(p: Pairing, excluded: readonly string[]): Residuals {
  const hit = unfitted.get(p);
  if (hit && hit.excluded === excluded) return hit.r;
  const set = new Set(excluded);
  const r = emptyResiduals(p.ids, (i) => !set.has(packedAt(p.ids, i)));
  unfitted.set(p, { excluded, r });
  return r;
}

/** The page-thread fallback, where the result came without the order. */
const orders = new WeakMap<Residuals, { key: string; order: Uint32Array }>();
function orderOf(r: Residuals, given: Uint32Array | null, column: SortColumn, descending: boolean): Uint32Array {
  if (given && given.length === r.count) return given;
  const key = `${column}:${descending}`;
  const hit = orders.get(r);
  if (hit?.key === key) return hit.order;
  const order = sortOrder(r, column, descending);
  orders.set(r, { key, order });
  return order;
}

/** The longest ID, in characters (capped), so that the ID column does not change width as rows
 * scroll in and out. */
const idWidths = new WeakMap<PackedStrings, number>();
function idWidth(ids: PackedStrings): number {
  let w = idWidths.get(ids);
  if (w === undefined) {
    w = 0;
    let prev = 0;
    for (let i = 0; i < ids.ends.length; i++) {
      w = Math.max(w, ids.ends[i] - prev);
      prev = ids.ends[i];
    }
    w = Math.min(w, 24);
    idWidths.set(ids, w);
  }
  return w;
}

/** One body row: point `i` of `r`, shown at position `p` of the order. */
function rowOf(c: Ctx, r: Residuals, i: number, p: number, print: boolean): HTMLTableRowElement {
  const { t, act } = c;
  const dec = c.state.decimals;
  const id = packedAt(r.ids, i);
  const f = r.flags[i];
  const used = (f & IN_FIT) !== 0;
  const over = (f & OVER_TOLERANCE) !== 0;
  const rejected = (f & REJECTED) !== 0;
  return h('tr', {
    class: [used ? '' : 'excluded', over || rejected ? 'over' : ''].filter(Boolean).join(' '),
    attrs: { 'data-testid': print ? 'residual-print-row' : 'residual-row', 'data-id': id, 'aria-rowindex': p + 2 },
  },
    h('td', {}, data(String(i + 1))),
    h('th', { attrs: { scope: 'row' } }, data(id, 'id')),
    [r.dx[i], r.dy[i], r.dz[i]].map((v) => h('td', {}, data(signed(v, dec)))),
    h('td', {}, data(fixed(r.d[i], dec)), over ? h('span', { class: 'flag' }, t('residuals.overTolerance')) : null),
    h('td', {}, data(fixed(r.loo[i], dec))),
    h('td', {}, data(fixed(r.w[i], dec + 1))),
    h('td', { class: rejected ? 'rejected' : '' }, data(fixed(r.test[i], 2)), rejected ? h('span', { class: 'flag' }, t('residuals.rejected')) : null),
    h('td', {}, data(fixed(r.mdb[i], dec))),
    h('td', {},
      print
        ? null
        : h('input', {
            attrs: { type: 'checkbox', 'aria-label': t('residuals.inFitLabel', { id }), 'data-testid': 'in-fit', 'data-focus': `in-fit:${id}` },
            props: { checked: used },
            on: { change: (e) => act.toggle(id, (e.target as HTMLInputElement).checked) },
          }),
      used ? null : h('span', { class: 'flag' }, t('residuals.excludedMark')),
    ),
  );
}

/** A spacer row standing in for the rows above or below the window. */
function spacer(): HTMLTableRowElement {
  const tr = h('tr', { class: 'spacer', attrs: { 'aria-hidden': 'true' } }, h('td', { attrs: { colspan: COLUMNS.length + 1 } }));
  tr.style.height = '0px';
  return tr;
}

/** The plain table printed in place of the window: the first PRINT_ROWS rows in order. */
function printTable(c: Ctx, r: Residuals, order: Uint32Array): HTMLElement {
  const { t } = c;
  const shown = Math.min(PRINT_ROWS, r.count);
  const rows: HTMLTableRowElement[] = [];
  for (let p = 0; p < shown; p++) rows.push(rowOf(c, r, order[p], p, true));
  return h('div', { class: 'residual-print', attrs: { 'data-testid': 'residual-print' } },
    h('table', {},
      h('caption', {}, t('residuals.caption', { unit: t(`units.${unitSlug(c.state.residualUnit)}`) })),
      h('thead', {}, h('tr', {}, COLUMNS.map((col) => h('th', { attrs: { scope: 'col' } }, t(col.key))), h('th', { attrs: { scope: 'col' } }, t('residuals.inFit')))),
      h('tbody', {}, rows),
    ),
    h('p', { class: 'hint' }, t('residuals.printNote', { shown, count: r.count })),
  );
}

function render(c: Ctx): HTMLElement {
  const { t, act, state, result } = c;
  const section = h('section', { class: 'residuals', attrs: { 'aria-labelledby': 'residuals-title' } }, h('h2', { id: 'residuals-title' }, t('residuals.title')));
  const memory = memoryOf(act);
  memory.cleanup?.();
  memory.cleanup = null;
  memory.print = null;
  if (!result.pairing?.ok) return section;
  const fit = result.fit;
  // Without a fit the rows still list every point, so that points can be ticked back in.
  const r = fit?.ok ? fit.value.residuals : withoutFit(result.pairing.value, state.excluded);
  const { column, descending } = state.sort;
  const order = orderOf(r, result.order, column, descending);
  const n = r.count;

  const head = h('tr', { attrs: { 'aria-rowindex': 1 } },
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
  (head.children[1] as HTMLElement).style.minWidth = `${idWidth(r.ids) + 1}ch`;
  const body = h('tbody', {});
  const table = h('table', { attrs: { 'data-testid': 'residual-table', 'aria-rowcount': n + 1 } },
    h('caption', {}, t('residuals.caption', { unit: t(`units.${unitSlug(state.residualUnit)}`) })),
    h('thead', {}, head),
    body,
  );
  const scroller = h('div', { class: 'scroll residual-scroll', attrs: { 'data-testid': 'residual-scroll', tabindex: 0, 'data-focus': 'residual-scroll' } }, table);
  const key = `${n}:${r.ids.text.length}:${column}:${descending}`;
  if (memory.key !== key) [memory.key, memory.offset] = [key, 0];

  if (n <= WHOLE_ROWS) {
    for (let p = 0; p < n; p++) body.append(rowOf(c, r, order[p], p, false));
  } else {
    mountWindow(c, memory, scroller, body, r, order);
    // The print table is built only for printing, so that a redraw on screen stays cheap.
    let printed: HTMLElement | null = null;
    memory.print = (on) => {
      printed?.remove();
      printed = on && section.isConnected ? printTable(c, r, order) : null;
      section.classList.toggle('printing', printed !== null);
      if (printed) scroller.after(printed);
    };
    if (window.matchMedia?.('print').matches) queueMicrotask(() => memory.print?.(true));
  }

  append(section, [
    fit && !fit.ok ? h('p', { class: 'error', attrs: { 'data-testid': 'residuals-error' } }, errorText(t, fit.error)) : null,
    scroller,
    fit?.ok
      ? h('div', { class: 'row no-print' },
          h('button', { attrs: { type: 'button', 'data-testid': 'export-csv', 'data-focus': 'export-csv' }, on: { click: () => act.download('residuals') } }, t('residuals.exportCsv')),
          h('button', { attrs: { type: 'button', 'data-testid': 'export-json', 'data-focus': 'export-json' }, on: { click: () => act.download('result') } }, t('residuals.exportJson')),
        )
      : null,
  ]);
  return section;
}

/**
 * Draws the rows in view into `body` now (at the remembered offset, so that a redraw finds the
 * focused checkbox again), and keeps them current as the box scrolls once it is in the page.
 * Rows that stay in view are kept, not rebuilt, so focus inside them survives scrolling.
 */
function mountWindow(c: Ctx, memory: Memory, scroller: HTMLElement, body: HTMLElement, r: Residuals, order: Uint32Array): void {
  const top = spacer();
  const bottom = spacer();
  body.append(top, bottom);
  const shown = new Map<number, HTMLTableRowElement>();
  let rowHeight = ROW_HEIGHT;
  const paint = (v: Virtualizer<HTMLElement, HTMLTableRowElement>) => {
    const items = v.getVirtualItems();
    const first = items.length ? items[0].index : 0;
    const last = items.length ? items[items.length - 1].index : -1;
    for (const [p, tr] of shown) {
      if (p < first || p > last) {
        tr.remove();
        shown.delete(p);
      }
    }
    // From the last row up, each missing row goes in before the one below it.
    let below: Node = bottom;
    for (let p = last; p >= first; p--) {
      let tr = shown.get(p);
      if (!tr) {
        tr = rowOf(c, r, order[p], p, false);
        body.insertBefore(tr, below);
        shown.set(p, tr);
      }
      below = tr;
    }
    const margin = v.options.scrollMargin;
    const total = v.getTotalSize();
    top.style.height = `${items.length ? items[0].start - margin : 0}px`;
    bottom.style.height = `${items.length ? Math.max(0, total - (items[items.length - 1].end - margin)) : total}px`;
  };
  const v = new Virtualizer<HTMLElement, HTMLTableRowElement>({
    count: r.count,
    getScrollElement: () => (scroller.isConnected ? scroller : null),
    estimateSize: () => rowHeight,
    overscan: OVERSCAN,
    initialRect: { width: 0, height: VIEW_HEIGHT },
    initialOffset: memory.offset,
    scrollMargin: 0,
    observeElementRect,
    observeElementOffset,
    scrollToFn: elementScroll,
    onChange: (instance) => {
      if (!scroller.isConnected) return;
      memory.offset = scroller.scrollTop;
      paint(instance);
    },
  });
  paint(v);
  let live = true;
  memory.cleanup = () => {
    live = false;
    unmount?.();
  };
  let unmount: (() => void) | null = null;
  // Once the section is in the page (Sections inserts it after render returns): measure the
  // heading and a row, attach to the box, and go back to the remembered offset.
  queueMicrotask(() => {
    if (!live || !scroller.isConnected) return;
    const sample = body.querySelector<HTMLElement>('tr[data-testid="residual-row"]');
    if (sample && sample.offsetHeight > 0) rowHeight = sample.offsetHeight;
    const margin = body.getBoundingClientRect().top - scroller.getBoundingClientRect().top + scroller.scrollTop;
    v.setOptions({ ...v.options, scrollMargin: Math.max(0, Math.round(margin)) });
    v.measure();
    unmount = v._didMount();
    v._willUpdate();
    paint(v);
  });
}

export const residuals: Section = {
  deps: (c) => [c.lang, c.result.pairing, c.result.fit, c.result.order, c.state.sort, c.state.decimals, c.state.excluded, c.state.residualUnit],
  render,
};
