// The adjustment's options: parameters held at a value (with the levelled-tracker preset), the
// point the translation is about, the test levels, data snooping and the verdict's rules.
import { unitSlug } from '../../lib/units';
import type { MessageKey } from '../../i18n/i18n';
import { CENTRE_KINDS, PARAMETERS, type AppState, type CentreKind } from '../../state/state';
import { data, h, nextId } from '../dom';
import type { Ctx, Section } from '../view';

const LABEL: Record<(typeof PARAMETERS)[number], string> = { tx: 'tx', ty: 'ty', tz: 'tz', ex: 'εX', ey: 'εY', ez: 'εZ', s: 'S' };

function text(label: string, value: string, testId: string, set: (v: string) => void): HTMLElement {
  const id = nextId('adj');
  return h('div', { class: 'field' },
    h('label', { attrs: { for: id } }, label),
    h('input', { id, attrs: { type: 'text', inputmode: 'decimal', autocomplete: 'off', 'data-testid': testId, 'data-focus': testId }, props: { value }, on: { input: (e) => set((e.target as HTMLInputElement).value) } }),
  );
}

function lockRow(c: Ctx, k: number, edit: Edit): HTMLElement {
  const { t, state } = c;
  const p = PARAMETERS[k];
  const unit = p.startsWith('t') ? t(`units.${unitSlug(state.inputUnit)}`) : p === 's' ? t('adj.factor') : t('unit.deg');
  const set = (patch: Partial<AppState['locks']>) => edit({ locks: { ...edit.current().locks, ...patch } });
  const held = h('input', {
    attrs: { type: 'checkbox', 'aria-label': t('adj.hold', { parameter: LABEL[p] }), 'data-testid': `lock-${p}`, 'data-focus': `lock-${p}` },
    props: { checked: state.locks.held[k] },
    on: { change: (e) => set({ held: edit.current().locks.held.map((x, j) => (j === k ? (e.target as HTMLInputElement).checked : x)) }) },
  });
  const value = h('input', {
    attrs: { type: 'text', inputmode: 'decimal', autocomplete: 'off', placeholder: p === 's' ? '1' : '0', 'aria-label': t('adj.heldValue', { parameter: LABEL[p] }), 'data-testid': `lock-value-${p}`, 'data-focus': `lock-value-${p}` },
    props: { value: state.locks.values[k] },
    on: { input: (e) => set({ values: edit.current().locks.values.map((x, j) => (j === k ? (e.target as HTMLInputElement).value : x)) }) },
  });
  return h('tr', {}, h('th', { attrs: { scope: 'row' } }, data(LABEL[p], 'axis')), h('td', {}, held), h('td', {}, value), h('td', { class: 'unit' }, unit));
}

type Options = Pick<AppState, 'locks' | 'centre' | 'statistics' | 'verdict'>;
type Edit = ((patch: Partial<Options>) => void) & { current(): Options };

/** Edits of the section's options, each on top of the last: the section is not redrawn while its
 * fields are typed in, so `c.state` would be the state of the last redraw and an edit of one
 * field would undo a typed edit of another. Only this section edits these options; a replaced
 * state (revision) redraws it. */
function editor(c: Ctx): Edit {
  let cur: Options = { locks: c.state.locks, centre: c.state.centre, statistics: c.state.statistics, verdict: c.state.verdict };
  return Object.assign((patch: Partial<Options>) => {
    cur = { ...cur, ...patch };
    c.act.update(patch);
  }, { current: () => cur });
}

function render(c: Ctx): HTMLElement {
  const { t, state } = c;
  const edit = editor(c);
  const levelled = () => {
    const { locks } = edit.current();
    edit({ locks: { held: locks.held.map((x, k) => x || PARAMETERS[k] === 'ex' || PARAMETERS[k] === 'ey'), values: locks.values.map((v, k) => (PARAMETERS[k] === 'ex' || PARAMETERS[k] === 'ey' ? '' : v)) } });
  };
  const centreId = nextId('adj');
  const centre = h('select', {
    id: centreId,
    attrs: { 'data-testid': 'centre', 'data-focus': 'centre' },
    on: { change: () => edit({ centre: { ...edit.current().centre, kind: centre.value as CentreKind } }) },
  }, CENTRE_KINDS.map((k) => h('option', { attrs: { value: k } }, t(`adj.centre.${k}` as MessageKey))));
  centre.value = state.centre.kind;
  const stat = (key: keyof AppState['statistics'] & ('alpha' | 'alpha0' | 'beta'), label: MessageKey) =>
    text(t(label), state.statistics[key], `stat-${key}`, (v) => edit({ statistics: { ...edit.current().statistics, [key]: v } }));
  return h('section', { class: 'adjustment no-print', attrs: { 'aria-labelledby': 'adj-title', 'data-testid': 'adjustment' } },
    h('h2', { id: 'adj-title' }, t('adj.title')),
    h('div', { class: 'grid' },
      h('div', { class: 'block' },
        h('h3', {}, t('adj.locks')),
        h('table', { class: 'locks', attrs: { 'data-testid': 'locks' } },
          h('thead', {}, h('tr', {}, h('th', { attrs: { scope: 'col' } }, t('results.parameter')), h('th', { attrs: { scope: 'col' } }, t('adj.held')), h('th', { attrs: { scope: 'col' } }, t('adj.value')), h('td', {}))),
          h('tbody', {}, PARAMETERS.map((_, k) => lockRow(c, k, edit))),
        ),
        h('button', { class: 'no-print', attrs: { type: 'button', 'data-testid': 'levelled', 'data-focus': 'levelled' }, on: { click: levelled } }, t('adj.levelled')),
        h('p', { class: 'hint' }, t('adj.locksNote')),
      ),
      h('div', { class: 'block' },
        h('h3', {}, t('adj.centre')),
        h('div', { class: 'field' }, h('label', { attrs: { for: centreId } }, t('adj.centreLabel')), centre),
        state.centre.kind === 'point' ? text(t('adj.centrePoint'), state.centre.point, 'centre-point', (v) => edit({ centre: { ...edit.current().centre, point: v } })) : null,
        h('p', { class: 'hint' }, t('adj.centreNote')),
        h('h3', {}, t('adj.tests')),
        h('div', { class: 'fields' }, stat('alpha', 'adj.alpha'), stat('alpha0', 'adj.alpha0'), stat('beta', 'adj.beta')),
        h('label', { class: 'check' },
          h('input', { attrs: { type: 'checkbox', 'data-testid': 'snooping', 'data-focus': 'snooping' }, props: { checked: state.statistics.snooping }, on: { change: (e) => edit({ statistics: { ...edit.current().statistics, snooping: (e.target as HTMLInputElement).checked } }) } }),
          ' ', t('adj.snooping'),
        ),
        h('h3', {}, t('adj.verdict')),
        h('div', { class: 'fields' },
          text(t('adj.meanError', { unit: t(`units.${unitSlug(state.residualUnit)}`) }), state.verdict.meanError, 'verdict-mean', (v) => edit({ verdict: { ...edit.current().verdict, meanError: v } })),
          text(t('adj.barRatio'), state.verdict.barRatio, 'verdict-bar', (v) => edit({ verdict: { ...edit.current().verdict, barRatio: v } })),
        ),
        h('p', { class: 'hint' }, t('adj.verdictNote')),
      ),
    ),
  );
}

export const adjustment: Section = {
  deps: (c) => [c.lang, c.revision, c.state.inputUnit, c.state.residualUnit, c.state.centre.kind, c.state.locks.held.join()],
  render,
};
