// Units, decimals, model and tolerance.
import { LENGTH_UNITS, RESIDUAL_UNITS, unitSlug } from '../../lib/units';
import { t, type MessageKey } from '../../i18n/i18n';
import { h, nextId } from '../dom';
import type { AppState, ModelKind, ScaleUnit } from '../state';

type Patch = (p: Partial<AppState>) => void;

function field(label: string, control: HTMLElement): HTMLElement {
  const id = control.id || nextId('opt');
  control.id = id;
  return h('div', { class: 'field' }, h('label', { attrs: { for: id } }, label), control);
}

function select<T extends string>(value: T, options: { value: T; label: string }[], onChange: (v: T) => void, testId: string): HTMLSelectElement {
  const el = h(
    'select',
    { attrs: { 'data-testid': testId }, on: { change: () => onChange(el.value as T) } },
    options.map((o) => h('option', { attrs: { value: o.value, selected: o.value === value } }, o.label)),
  );
  el.value = value;
  return el;
}

export function options(state: AppState, patch: Patch): HTMLElement {
  const models: ModelKind[] = ['similarity', 'rigid', 'fixed_scale'];
  const scaleUnits: ScaleUnit[] = ['ppm', 'factor'];
  const fixedScale = h('div', { class: 'fixed-scale', attrs: { hidden: state.model !== 'fixed_scale' } },
    field(
      t('options.fixedScale'),
      h('input', {
        attrs: { type: 'text', inputmode: 'decimal', 'data-testid': 'fixed-scale' },
        props: { value: state.fixedScale },
        on: { input: (e) => patch({ fixedScale: (e.target as HTMLInputElement).value }) },
      }),
    ),
    field(
      t('options.fixedScaleUnit'),
      select(state.fixedScaleUnit, scaleUnits.map((u) => ({ value: u, label: t(`options.scale.${u}`) })), (v) => patch({ fixedScaleUnit: v }), 'fixed-scale-unit'),
    ),
  );
  const model = select(
    state.model,
    models.map((m) => ({ value: m, label: t(`options.model.${m}` as MessageKey) })),
    (v) => {
      fixedScale.hidden = v !== 'fixed_scale';
      patch({ model: v });
    },
    'model',
  );
  const number = (value: number, min: number, max: number, step: string, testId: string, onValue: (v: number) => void) =>
    h('input', {
      attrs: { type: 'number', min, max, step, 'data-testid': testId },
      props: { value: String(value) },
      on: {
        input: (e) => {
          const v = Number((e.target as HTMLInputElement).value);
          if (Number.isFinite(v) && v >= min && v <= max) onValue(v);
        },
      },
    });
  return h(
    'section',
    { class: 'options', attrs: { 'aria-labelledby': 'options-title' } },
    h('h2', { id: 'options-title' }, t('options.title')),
    h(
      'div',
      { class: 'fields' },
      field(t('options.inputUnit'), select(state.inputUnit, LENGTH_UNITS.map((u) => ({ value: u, label: t(`units.${unitSlug(u)}`) })), (v) => patch({ inputUnit: v }), 'input-unit')),
      field(t('options.residualUnit'), select(state.residualUnit, RESIDUAL_UNITS.map((u) => ({ value: u, label: t(`units.${unitSlug(u)}`) })), (v) => patch({ residualUnit: v }), 'residual-unit')),
      field(t('options.decimals'), number(state.decimals, 0, 8, '1', 'decimals', (v) => patch({ decimals: Math.round(v) }))),
      field(t('options.model'), model),
      fixedScale,
      field(t('options.tolerance', { unit: t(`units.${unitSlug(state.residualUnit)}`) }), number(state.tolerance, 0, 1e9, 'any', 'tolerance', (v) => patch({ tolerance: v }))),
    ),
  );
}
