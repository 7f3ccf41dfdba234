// The scale-bar check: each bar position's length, raw and after each method, against nominal.
import { fixed, signed } from '../../lib/format';
import type { BarCheck, BarSummary } from '../../lib/scale-bars';
import { lengthFactor, unitSlug } from '../../lib/units';
import { t, type MessageKey } from '../../i18n/i18n';
import type { Outcome } from '../compute';
import { data, h, nextId } from '../dom';
import { errorText } from '../messages';
import type { AppState } from '../state';

export interface BarsView {
  element: HTMLElement;
  show(check: Outcome<BarCheck> | null): void;
}

type Patch = (p: Partial<AppState['bars']>) => void;

function input(label: string, value: string, testId: string, onValue: (v: string) => void, area = false): HTMLElement[] {
  const id = nextId('bars');
  const control = area
    ? h('textarea', { id, attrs: { rows: 6, spellcheck: 'false', wrap: 'off', 'data-testid': testId }, props: { value }, on: { input: (e) => onValue((e.target as HTMLTextAreaElement).value) } })
    : h('input', { id, attrs: { type: 'text', inputmode: 'decimal', 'data-testid': testId }, props: { value }, on: { input: (e) => onValue((e.target as HTMLInputElement).value) } });
  return [h('label', { attrs: { for: id } }, label), control];
}

export function barsView(state: AppState, patch: Patch): BarsView {
  const lenUnit = t(`units.${unitSlug(state.inputUnit)}`);
  const out = h('div', { attrs: { 'aria-live': 'polite' } });
  const element = h('section', { class: 'bars', attrs: { 'aria-labelledby': 'bars-title', 'data-testid': 'bars' } },
    h('h2', { id: 'bars-title' }, t('bars.title')),
    h('p', { class: 'hint' }, t('bars.intro')),
    h('div', { class: 'fields no-print' },
      h('div', { class: 'field' }, input(t('bars.nominal', { unit: lenUnit }), state.bars.nominal, 'bar-nominal', (v) => patch({ nominal: v }))),
      h('div', { class: 'field' }, input(t('bars.uncertainty', { unit: lenUnit }), state.bars.uncertainty, 'bar-uncertainty', (v) => patch({ uncertainty: v }))),
    ),
    h('div', { class: 'no-print' }, input(t('bars.input'), state.bars.text, 'bar-points', (v) => patch({ text: v }), true)),
    out,
  );
  const resUnit = t(`units.${unitSlug(state.residualUnit)}`);
  const f = lengthFactor(state.inputUnit, state.residualUnit);
  const cd = 4;
  return {
    element,
    show(check) {
      out.replaceChildren();
      if (!check) {
        out.append(h('p', { class: 'hint' }, t('bars.none')));
        return;
      }
      if (!check.ok) {
        out.append(h('p', { class: 'error', attrs: { role: 'alert' } }, errorText(check.error)));
        return;
      }
      const c = check.value;
      const columns: { label: HTMLElement; s: BarSummary }[] = [
        { label: h('span', {}, t('bars.raw')), s: c.raw },
        ...c.methods.map((m) => ({ label: m.kind === 'external' ? data(m.name, 'user') : h('span', {}, t(`method.${m.kind}`)), s: m })),
      ];
      const summaryRow = (key: MessageKey, pick: (s: BarSummary) => number) =>
        h('tr', { class: 'summary-row' }, h('th', { attrs: { scope: 'row' } }, t(key)), columns.map((col) => h('td', { attrs: { colspan: 2 } }, data(signed(pick(col.s) * f, state.decimals)))));
      out.append(
        h('p', {}, Number.isFinite(c.uncertainty)
          ? t('bars.nominalLine', { nominal: fixed(c.nominal, cd), uncertainty: fixed(c.uncertainty, cd), unit: lenUnit })
          : t('bars.nominalOnly', { nominal: fixed(c.nominal, cd), unit: lenUnit })),
        h('table', { attrs: { 'data-testid': 'bars-table' } },
          h('thead', {},
            h('tr', {}, h('th', { attrs: { scope: 'col', rowspan: 2 } }, t('bars.position')), columns.map((col) => h('th', { attrs: { scope: 'colgroup', colspan: 2 } }, col.label))),
            h('tr', {}, columns.map(() => [h('th', { attrs: { scope: 'col' } }, t('bars.length', { unit: lenUnit })), h('th', { attrs: { scope: 'col' } }, t('bars.error', { unit: resUnit }))])),
          ),
          h('tbody', {},
            c.bars.map((bar, i) => h('tr', { attrs: { 'data-testid': 'bar-row' } },
              h('th', { attrs: { scope: 'row' } }, data(bar.id, 'id')),
              columns.map((col) => [h('td', {}, data(fixed(col.s.lengths[i], cd + 1))), h('td', {}, data(signed(col.s.errors[i] * f, state.decimals)))]),
            )),
            summaryRow('bars.maxError', (s) => s.maxError),
            summaryRow('bars.minError', (s) => s.minError),
            summaryRow('bars.range', (s) => s.range),
          ),
        ),
      );
    },
  };
}
