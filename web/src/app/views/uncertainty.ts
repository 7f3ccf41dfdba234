// A frame's measurement uncertainty: none (σ columns in the list are used where there are any),
// exact (nominal or CAD values), one isotropic σ, or an instrument model (distance σ = a + b·L,
// angle σ, the instrument's position). Figures are 1σ; spec sheets often quote MPE or 2σ.
import { RESIDUAL_UNITS, unitSlug } from '../../lib/units';
import type { MessageKey } from '../../i18n/i18n';
import { ANGLE_UNITS, UNCERTAINTY_KINDS, frameLetter, type FrameUncertainty } from '../../state/state';
import { h, nextId } from '../dom';
import type { Ctx, Section } from '../view';

/** An editable example for a laser tracker, not a vendor's claim: 1σ figures of the order a
 * current tracker's interferometer/ADM and encoders give over a hall. */
export const TRACKER_EXAMPLE: Partial<FrameUncertainty> = { kind: 'instrument', distanceA: '8', distanceB: '0.4', angleH: '1.0', angleV: '1.0', angleUnit: 'arcsec', position: '' };

function field(c: Ctx, i: number, label: string, key: keyof FrameUncertainty, inputmode = 'decimal'): HTMLElement {
  const u = c.state.frames[i].uncertainty;
  const id = nextId('unc');
  const testId = `unc-${key}-${frameLetter(i).toLowerCase()}`;
  return h('div', { class: 'field' },
    h('label', { attrs: { for: id } }, label),
    h('input', {
      id,
      attrs: { type: 'text', inputmode, autocomplete: 'off', 'data-testid': testId, 'data-focus': testId },
      props: { value: String(u[key]) },
      on: { input: (e) => c.act.frame(i, { uncertainty: { ...c.state.frames[i].uncertainty, [key]: (e.target as HTMLInputElement).value } }) },
    }),
  );
}

function select<V extends string>(c: Ctx, i: number, label: string, key: keyof FrameUncertainty, values: readonly V[], name: (v: V) => string): HTMLElement {
  const id = nextId('unc');
  const testId = `unc-${key}-${frameLetter(i).toLowerCase()}`;
  const el = h('select', {
    id,
    attrs: { 'data-testid': testId, 'data-focus': testId },
    on: { change: () => c.act.frame(i, { uncertainty: { ...c.state.frames[i].uncertainty, [key]: el.value } }) },
  }, values.map((v) => h('option', { attrs: { value: v } }, name(v))));
  el.value = String(c.state.frames[i].uncertainty[key]);
  return h('div', { class: 'field' }, h('label', { attrs: { for: id } }, label), el);
}

/** Whether frame i's list has σ columns. */
function hasSigma(c: Ctx, i: number): boolean {
  const list = c.result.frames[i];
  return list?.ok === true && list.value.hasSigma;
}

function render(c: Ctx, i: number): HTMLElement {
  const { t } = c;
  const u = c.state.frames[i].uncertainty;
  const sigmaColumns = hasSigma(c, i);
  const body: HTMLElement[] = [select(c, i, t('unc.kind'), 'kind', UNCERTAINTY_KINDS, (k) => t(`unc.kind.${k}` as MessageKey))];
  if (u.kind === 'isotropic') {
    body.push(h('div', { class: 'fields' },
      field(c, i, t('unc.sigma'), 'sigma'),
      select(c, i, t('unc.unit'), 'unit', RESIDUAL_UNITS, (v) => t(`units.${unitSlug(v)}`)),
    ));
  }
  if (u.kind === 'instrument') {
    body.push(
      h('div', { class: 'fields' },
        field(c, i, t('unc.distanceA'), 'distanceA'),
        field(c, i, t('unc.distanceB'), 'distanceB'),
        field(c, i, t('unc.angleH'), 'angleH'),
        field(c, i, t('unc.angleV'), 'angleV'),
        select(c, i, t('unc.angleUnit'), 'angleUnit', ANGLE_UNITS, (v) => t(`unc.angle.${v === 'µrad' ? 'urad' : v}` as MessageKey)),
        field(c, i, t('unc.position', { unit: t(`units.${unitSlug(c.state.inputUnit)}`) }), 'position', 'text'),
      ),
      // Replaces the fields' texts, so the panel is redrawn with them (an edit would not be).
      h('button', { attrs: { type: 'button', 'data-testid': `unc-example-${frameLetter(i).toLowerCase()}`, 'data-focus': `unc-example-${i}` }, on: { click: () => c.act.replace({ ...c.state, frames: c.state.frames.map((f, k) => (k === i ? { ...f, uncertainty: { ...f.uncertainty, ...TRACKER_EXAMPLE } } : f)) }) } }, t('unc.example')),
    );
  }
  body.push(
    h('p', { class: 'hint' }, t(u.kind === 'none' ? (sigmaColumns ? 'unc.columns' : 'unc.noneHint') : u.kind === 'exact' ? 'unc.exactHint' : 'unc.oneSigma')),
  );
  return h('details', { class: 'uncertainty no-print', attrs: { 'data-testid': `uncertainty-${frameLetter(i).toLowerCase()}`, ...(u.kind !== 'none' || sigmaColumns ? { open: true } : {}) } },
    h('summary', {}, t('unc.title')),
    body,
  );
}

/** The uncertainty panel of frame `i`. */
export function uncertaintyPanel(i: number): Section {
  return {
    deps: (c) => [c.lang, c.revision, c.state.frames[i].uncertainty.kind, c.state.inputUnit, hasSigma(c, i)],
    render: (c) => render(c, i),
  };
}
