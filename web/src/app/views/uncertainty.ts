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

/** An edit of the uncertainty, with the panel's controls (for the example to fill in). */
type Edit = ((patch: Partial<FrameUncertainty>) => void) & { controls: Map<string, HTMLInputElement | HTMLSelectElement> };

/** Edits of frame i's uncertainty, each on top of the last: the panel is not redrawn while its
 * fields are typed in, so `c.state` would be the state of the last redraw and typing in one field
 * would undo a typed edit of another. Only this panel edits it; a replaced state redraws it. */
function editor(c: Ctx, i: number): Edit {
  let cur = c.state.frames[i].uncertainty;
  return Object.assign((patch: Partial<FrameUncertainty>) => {
    cur = { ...cur, ...patch };
    c.act.frame(i, { uncertainty: cur });
  }, { controls: new Map<string, HTMLInputElement | HTMLSelectElement>() });
}

function field(c: Ctx, i: number, edit: Edit, label: string, key: keyof FrameUncertainty, inputmode = 'decimal'): HTMLElement {
  const u = c.state.frames[i].uncertainty;
  const id = nextId('unc');
  const testId = `unc-${key}-${frameLetter(i).toLowerCase()}`;
  const input = h('input', {
    id,
    attrs: { type: 'text', inputmode, autocomplete: 'off', 'data-testid': testId, 'data-focus': testId },
    props: { value: String(u[key]) },
    on: { input: (e) => edit({ [key]: (e.target as HTMLInputElement).value }) },
  });
  edit.controls.set(key, input);
  return h('div', { class: 'field' }, h('label', { attrs: { for: id } }, label), input);
}

function select<V extends string>(c: Ctx, i: number, edit: Edit, label: string, key: keyof FrameUncertainty, values: readonly V[], name: (v: V) => string): HTMLElement {
  const id = nextId('unc');
  const testId = `unc-${key}-${frameLetter(i).toLowerCase()}`;
  const el = h('select', {
    id,
    attrs: { 'data-testid': testId, 'data-focus': testId },
    on: { change: () => edit({ [key]: el.value }) },
  }, values.map((v) => h('option', { attrs: { value: v } }, name(v))));
  el.value = String(c.state.frames[i].uncertainty[key]);
  edit.controls.set(key, el);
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
  const edit = editor(c, i);
  const body: HTMLElement[] = [select(c, i, edit, t('unc.kind'), 'kind', UNCERTAINTY_KINDS, (k) => t(`unc.kind.${k}` as MessageKey))];
  if (u.kind === 'isotropic') {
    body.push(h('div', { class: 'fields' },
      field(c, i, edit, t('unc.sigma'), 'sigma'),
      select(c, i, edit, t('unc.unit'), 'unit', RESIDUAL_UNITS, (v) => t(`units.${unitSlug(v)}`)),
    ));
  }
  if (u.kind === 'instrument') {
    body.push(
      h('div', { class: 'fields' },
        field(c, i, edit, t('unc.distanceA'), 'distanceA'),
        field(c, i, edit, t('unc.distanceB'), 'distanceB'),
        field(c, i, edit, t('unc.angleH'), 'angleH'),
        field(c, i, edit, t('unc.angleV'), 'angleV'),
        select(c, i, edit, t('unc.angleUnit'), 'angleUnit', ANGLE_UNITS, (v) => t(`unc.angle.${v === 'µrad' ? 'urad' : v}` as MessageKey)),
        field(c, i, edit, t('unc.position', { unit: t(`units.${unitSlug(c.state.inputUnit)}`) }), 'position', 'text'),
      ),
      // An edit, so nothing typed elsewhere since the last redraw is replaced (c.state is that
      // redraw's); the panel is not redrawn by it, so the fields are given the example's texts.
      h('button', { attrs: { type: 'button', 'data-testid': `unc-example-${frameLetter(i).toLowerCase()}`, 'data-focus': `unc-example-${i}` }, on: { click: () => {
        edit(TRACKER_EXAMPLE);
        for (const [key, control] of edit.controls) if (key in TRACKER_EXAMPLE) control.value = String(TRACKER_EXAMPLE[key as keyof FrameUncertainty]);
      } } }, t('unc.example')),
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
