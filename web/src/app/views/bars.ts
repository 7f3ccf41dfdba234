// The scale-bar check: each bar position's length, raw and after each method, against nominal,
// and the largest error against the nominal length's stated uncertainty.
import { fixed, signed } from '../../lib/format';
import type { BarCheck, BarSummary } from '../../lib/scale-bars';
import { lengthFactor, unitSlug } from '../../lib/units';
import type { MessageKey } from '../../i18n/i18n';
import { data, h, nextId } from '../dom';
import { errorText } from '../messages';
import { group, type Ctx, type Section } from '../view';

type BarsField = keyof Ctx['state']['bars'];

function input(c: Ctx, label: string, key: BarsField, error: string | null, area = false): HTMLElement {
  const id = nextId('bars');
  const testId = { text: 'bar-points', nominal: 'bar-nominal', uncertainty: 'bar-uncertainty' }[key];
  const onValue = (v: string) => c.act.update({ bars: { ...c.state.bars, [key]: v } });
  const attrs = { 'data-testid': testId, 'data-focus': testId, ...(error ? { 'aria-invalid': 'true', 'aria-describedby': `${id}-error` } : {}) };
  const control = area
    ? h('textarea', { id, attrs: { rows: 6, spellcheck: 'false', wrap: 'off', ...attrs }, props: { value: c.state.bars[key] }, on: { input: (e) => onValue((e.target as HTMLTextAreaElement).value) } })
    : h('input', { id, attrs: { type: 'text', inputmode: 'decimal', ...attrs }, props: { value: c.state.bars[key] }, on: { input: (e) => onValue((e.target as HTMLInputElement).value) } });
  return h('div', { class: area ? '' : 'field' },
    h('label', { attrs: { for: id } }, label),
    control,
    error ? h('p', { id: `${id}-error`, class: 'field-error', attrs: { 'data-testid': `${testId}-error` } }, error) : null,
  );
}

function inputs(c: Ctx): HTMLElement {
  const { t, result } = c;
  const lenUnit = t(`units.${unitSlug(c.state.inputUnit)}`);
  const err = (f: typeof result.fields.barNominal) => (f ? errorText(t, f) : null);
  return h('div', { class: 'no-print' },
    h('div', { class: 'fields' },
      input(c, t('bars.nominal', { unit: lenUnit }), 'nominal', err(result.fields.barNominal)),
      input(c, t('bars.uncertainty', { unit: lenUnit }), 'uncertainty', err(result.fields.barUncertainty)),
    ),
    input(c, t('bars.input'), 'text', null, true),
  );
}

function table(c: Ctx, check: BarCheck): HTMLElement[] {
  const { t, state } = c;
  const lenUnit = t(`units.${unitSlug(state.inputUnit)}`);
  const resUnit = t(`units.${unitSlug(state.residualUnit)}`);
  const f = lengthFactor(state.inputUnit, state.residualUnit);
  const dec = state.decimals;
  const cd = 4;
  const columns: { label: HTMLElement; s: BarSummary; reason: string | null }[] = [
    { label: h('span', {}, t('bars.raw')), s: check.raw, reason: null },
    ...check.methods.map((m) => ({
      label: m.kind === 'external' ? data(m.name, 'user') : h('span', {}, t(`method.${m.kind}`)),
      s: m,
      reason: m.reason ? t('compare.failed', { name: m.name || t(`method.${m.kind as 'similarity'}`), message: errorText(t, m.reason) }) : null,
    })),
  ];
  const u = check.uncertainty;
  const summaryRow = (key: MessageKey, cell: (s: BarSummary) => string) =>
    h('tr', { class: 'summary-row' }, h('th', { attrs: { scope: 'row' } }, t(key)), columns.map((col) => h('td', { attrs: { colspan: 2 } }, data(cell(col.s)))));
  const reasons = columns.flatMap((col) => (col.reason ? [h('li', {}, col.reason)] : []));
  return [
    h('p', {}, Number.isFinite(u)
      ? t('bars.nominalLine', { nominal: fixed(check.nominal, cd), uncertainty: fixed(u, cd), unit: lenUnit })
      : t('bars.nominalOnly', { nominal: fixed(check.nominal, cd), unit: lenUnit })),
    h('div', { class: 'scroll' },
      h('table', { attrs: { 'data-testid': 'bars-table' } },
        h('thead', {},
          h('tr', {}, h('th', { attrs: { scope: 'col', rowspan: 2 } }, t('bars.position')), columns.map((col) => h('th', { attrs: { scope: 'colgroup', colspan: 2 } }, col.label))),
          h('tr', {}, columns.map(() => [h('th', { attrs: { scope: 'col' } }, t('bars.length', { unit: lenUnit })), h('th', { attrs: { scope: 'col' } }, t('bars.error', { unit: resUnit }))])),
        ),
        h('tbody', {},
          check.bars.map((bar, i) => h('tr', { attrs: { 'data-testid': 'bar-row' } },
            h('th', { attrs: { scope: 'row' } }, data(bar.id, 'id')),
            columns.map((col) => [h('td', {}, data(fixed(col.s.lengths[i], cd + 1))), h('td', {}, data(signed(col.s.errors[i] * f, dec)))]),
          )),
          summaryRow('bars.maxError', (s) => signed(s.maxError * f, dec)),
          summaryRow('bars.minError', (s) => signed(s.minError * f, dec)),
          summaryRow('bars.range', (s) => fixed(s.range * f, dec)),
          summaryRow('bars.maxAbsError', (s) => fixed(s.maxAbsError * f, dec)),
          Number.isFinite(u) && u > 0 ? summaryRow('bars.ratio', (s) => fixed(s.uncertaintyRatio, 2)) : null,
        ),
      ),
    ),
    reasons.length ? h('ul', { class: 'notes', attrs: { 'data-testid': 'bars-notes' } }, reasons) : null,
  ].filter((x) => x !== null) as HTMLElement[];
}

function output(c: Ctx): HTMLElement {
  const { t, result } = c;
  const el = h('div', { attrs: { 'data-testid': 'bars-output' } });
  const check = result.bars;
  if (!check) el.append(h('p', { class: 'hint no-print' }, t(c.state.bars.text.trim() && !result.fit?.ok ? 'bars.noFit' : 'bars.none')));
  else if (!check.ok) el.append(h('p', { class: 'error' }, errorText(t, check.error)));
  else el.append(...table(c, check.value));
  return el;
}

export const bars: Section = group(
  (c) => [c.lang],
  (c) => h('section', { class: 'bars', attrs: { 'aria-labelledby': 'bars-title', 'data-testid': 'bars' } }, h('h2', { id: 'bars-title' }, c.t('bars.title')), h('p', { class: 'hint' }, c.t('bars.intro'))),
  [
    { deps: (c) => [c.lang, c.revision, c.state.inputUnit, JSON.stringify(c.result.fields.barNominal), JSON.stringify(c.result.fields.barUncertainty)], render: inputs },
    { deps: (c) => [c.lang, c.result.bars, c.result.fit, c.state.decimals, c.state.inputUnit, c.state.residualUnit], render: output },
  ],
);
