// The transform's parameters with their σ, its matrices, the summary statistics and the warnings.
import { fixed, full, sigma } from '../../lib/format';
import type { Pairing } from '../../lib/pairing';
import type { Statistics, TransformReport } from '../../lib/types';
import { coordinateDecimals, unitSlug } from '../../lib/units';
import { t, type MessageKey } from '../../i18n/i18n';
import type { Solved } from '../compute';
import { data, h } from '../dom';
import { warningText } from '../messages';
import type { AppState } from '../state';

/** Copies text, falling back to a selection where the Clipboard API is not allowed. */
export async function copyText(text: string): Promise<void> {
  try {
    await navigator.clipboard.writeText(text);
  } catch {
    const area = h('textarea', { class: 'visually-hidden', props: { value: text } });
    document.body.appendChild(area);
    area.select();
    document.execCommand('copy');
    area.remove();
  }
}

function copyButton(label: string, text: () => string, testId: string): HTMLElement {
  const note = h('span', { class: 'hint', attrs: { 'aria-live': 'polite' } });
  const button = h('button', {
    attrs: { type: 'button', 'data-testid': testId },
    on: { click: () => void copyText(text()).then(() => note.replaceChildren(t('results.copied'))) },
  }, label);
  return h('span', { class: 'copy no-print' }, button, note);
}

function matrixTable(values: number[], columns: number, decimals: number, label: string, testId: string): HTMLElement {
  const rows = [];
  for (let r = 0; r < values.length / columns; r++) {
    rows.push(h('tr', {}, values.slice(r * columns, r * columns + columns).map((v) => h('td', {}, data(fixed(v, decimals))))));
  }
  return h('table', { class: 'matrix', attrs: { 'aria-label': label, 'data-testid': testId } }, h('tbody', {}, rows));
}

/** A matrix as tab-separated rows with every digit, for pasting into other tools. */
export function matrixText(values: number[], columns: number): string {
  const rows = [];
  for (let r = 0; r < values.length / columns; r++) rows.push(values.slice(r * columns, r * columns + columns).map(full).join('\t'));
  return rows.join('\n');
}

function parameterRow(key: MessageKey, value: string, sd: string, unit: string, testId: string): HTMLElement {
  return h(
    'tr',
    { attrs: { 'data-testid': testId } },
    h('th', { attrs: { scope: 'row' } }, t(key)),
    h('td', {}, data(value)),
    h('td', {}, data(sd)),
    h('td', {}, unit ? h('span', {}, unit) : null),
  );
}

function inverseParameters(tr: TransformReport, cd: number, unit: string): HTMLElement {
  const e = tr.cardanDegrees;
  return h(
    'table',
    { class: 'parameters', attrs: { 'data-testid': 'inverse-parameters' } },
    h(
      'tbody',
      {},
      parameterRow('results.scale', fixed(tr.scale, 12), '', '', 'inv-scale'),
      (['results.tx', 'results.ty', 'results.tz'] as const).map((k, i) => parameterRow(k, fixed(tr.translation[i], cd), '', unit, `inv-t${'xyz'[i]}`)),
      (['results.ex', 'results.ey', 'results.ez'] as const).map((k, i) => parameterRow(k, fixed(e[i], 8), '', t('unit.deg'), `inv-e${'xyz'[i]}`)),
    ),
  );
}

function transformBlock(tr: TransformReport, titleKey: MessageKey, testId: string, extra?: HTMLElement): HTMLElement {
  return h(
    'div',
    { class: 'block' },
    h('h3', {}, t(titleKey)),
    extra,
    matrixTable(tr.homogeneous, 4, 10, t(titleKey), testId),
    copyButton(t('results.copy'), () => matrixText(tr.homogeneous, 4), `copy-${testId}`),
  );
}

function stat(key: MessageKey, value: HTMLElement, testId: string, params?: Record<string, string | number>): HTMLElement {
  return h('tr', { attrs: { 'data-testid': testId } }, h('th', { attrs: { scope: 'row' } }, t(key, params)), h('td', {}, value));
}

export function summaryTable(s: Statistics, factor: number, decimals: number, unit: string, extra: HTMLElement[] = []): HTMLElement {
  const triple = (v: number[]) => data(v.map((x) => fixed(x * factor, decimals)).join(' / '));
  return h(
    'table',
    { class: 'summary' },
    h(
      'tbody',
      {},
      stat('results.meanError', data(`${fixed(s.meanError * factor, decimals)} ${unit}`), 'stat-m'),
      stat('results.rms', triple(s.rms), 'stat-rms'),
      stat('results.maxAxis', triple(s.maxAbs), 'stat-max'),
      stat('results.maxD', data(fixed(s.maxDistance * factor, decimals)), 'stat-maxd'),
      extra,
    ),
  );
}

export function results(state: AppState, solved: Solved, pairing: Pairing): HTMLElement {
  const r = solved.report;
  const tr = r.transform;
  const inputUnit = t(`units.${unitSlug(state.inputUnit)}`);
  const resUnit = t(`units.${unitSlug(state.residualUnit)}`);
  const cd = coordinateDecimals(state.inputUnit) + 1;
  const fitsScale = r.model.kind === 'similarity';
  const fixedNote = t('results.fixed');
  const parameters = h(
    'table',
    { class: 'parameters', attrs: { 'data-testid': 'parameters' } },
    h('thead', {}, h('tr', {}, h('th', { attrs: { scope: 'col' } }, t('results.parameter')), h('th', { attrs: { scope: 'col' } }, t('results.value')), h('th', { attrs: { scope: 'col' } }, t('results.sigma')), h('td', {}))),
    h(
      'tbody',
      {},
      parameterRow('results.scale', fixed(tr.scale, 12), fitsScale ? sigma(r.sigma.scalePpm * 1e-6) : fixedNote, '', 'param-scale'),
      parameterRow('results.scalePpm', fixed(tr.scalePpm, 4), fitsScale ? sigma(r.sigma.scalePpm) : fixedNote, t('unit.ppm'), 'param-ppm'),
      (['results.tx', 'results.ty', 'results.tz'] as const).map((k, i) =>
        parameterRow(k, fixed(tr.translation[i], cd), sigma(r.sigma.translation[i]), inputUnit, `param-t${'xyz'[i]}`),
      ),
      (['results.ex', 'results.ey', 'results.ez'] as const).map((k, i) =>
        parameterRow(k, fixed(tr.cardanDegrees[i], 8), sigma(r.sigma.cardanArcsec[i]), t('results.angleUnits'), `param-e${'xyz'[i]}`),
      ),
    ),
  );
  const q = tr.quaternion;
  const aa = tr.axisAngle;
  const warnings = r.warnings.length
    ? h('div', { class: 'warnings', attrs: { role: 'status' } }, h('h3', {}, t('results.warnings')), h('ul', { attrs: { 'data-testid': 'warnings' } }, r.warnings.map((w) => h('li', {}, warningText(w, pairing.pairs.map((p) => p.id))))))
    : null;
  return h(
    'section',
    { class: 'results', attrs: { 'aria-labelledby': 'results-title' } },
    h('h2', { id: 'results-title' }, t('results.title')),
    warnings,
    h('div', { class: 'grid' },
      h('div', { class: 'block' }, h('h3', {}, t('results.parameters')), parameters, h('p', { class: 'hint' }, t('results.cardanNote'))),
      h('div', { class: 'block' },
        h('h3', {}, t('results.summary')),
        summaryTable(r.used, solved.residualFactor, state.decimals, resUnit, [
          stat('results.used', data(`${r.used.count} / ${r.all.count}`), 'stat-n'),
          stat('results.redundancy', data(String(r.redundancy)), 'stat-r', { p: r.parameterCount }),
          stat('results.sigma0', data(`${fixed(r.sigma0 * solved.residualFactor, state.decimals)} ${resUnit}`), 'stat-sigma0'),
        ]),
      ),
      h('div', { class: 'block' },
        h('h3', {}, t('results.rotation')),
        matrixTable(tr.rotation, 3, 10, t('results.rotation'), 'rotation'),
        h('p', { class: 'hint' }, t('results.sigmaOf')),
        matrixTable(r.sigma.rotationMatrix, 3, 10, t('results.sigmaOf'), 'rotation-sigma'),
        h('h3', {}, t('results.quaternion')),
        data(q.map((x) => fixed(x, 12)).join(', ')),
        h('p', { class: 'hint' }, t('results.sigmaOf')),
        data(r.sigma.quaternion.map((x) => sigma(x)).join(', ')),
        h('h3', {}, t('results.axisAngle')),
        data(`${aa.axis.map((x) => fixed(x, 9)).join(', ')}; ${fixed(aa.angle, 8)}°`),
      ),
    ),
    h('div', { class: 'grid wide' },
      transformBlock(tr, 'results.homogeneous', 'homogeneous'),
      transformBlock(r.inverse, 'results.inverse', 'inverse', inverseParameters(r.inverse, cd, inputUnit)),
    ),
  );
}
