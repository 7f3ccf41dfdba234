// "Transform other points": points measured in B, carried into A.
import { fixed } from '../../lib/format';
import { packedAt } from '../../lib/packed';
import { coordinateDecimals, lengthFactor, unitSlug } from '../../lib/units';
import { append, data, h, nextId } from '../dom';
import { errorText } from '../messages';
import { group, type Ctx, type Section } from '../view';

function input(c: Ctx): HTMLElement {
  const id = nextId('others');
  return h('div', { class: 'no-print' },
    h('label', { attrs: { for: id } }, c.t('others.input')),
    h('textarea', {
      id,
      attrs: { rows: 6, spellcheck: 'false', wrap: 'off', 'data-testid': 'others-input', 'data-focus': 'others-input' },
      props: { value: c.state.otherPoints },
      on: { input: (e) => c.act.update({ otherPoints: (e.target as HTMLTextAreaElement).value }) },
    }),
  );
}

function output(c: Ctx): HTMLElement {
  const { t, result } = c;
  const el = h('div', { attrs: { 'data-testid': 'others-output' } });
  const moved = result.others;
  if (!moved) {
    el.append(h('p', { class: 'hint no-print' }, t(c.state.otherPoints.trim() && !result.fit?.ok ? 'others.noFit' : 'others.none')));
    return el;
  }
  if (!moved.ok) {
    el.append(h('p', { class: 'error' }, errorText(t, moved.error)));
    return el;
  }
  const decimals = coordinateDecimals(c.state.inputUnit) + 1;
  const m = moved.value;
  const withSigma = m.count > 0 && Number.isFinite(m.sigma[0]);
  const shown = Math.min(m.count, MAX_SHOWN);
  const cells = (a: Float64Array, i: number) => [a[3 * i], a[3 * i + 1], a[3 * i + 2]];
  const f = lengthFactor(c.state.inputUnit, c.state.residualUnit);
  append(el, [
    h('h3', {}, t('others.result')),
    h('div', { class: 'scroll' },
      h('table', { attrs: { 'data-testid': 'others-table' } },
        h('thead', {}, h('tr', {},
          h('th', { attrs: { scope: 'col' } }, t('residuals.id')),
          ['x', 'y', 'z'].map((a) => h('th', { attrs: { scope: 'col' } }, data(a, 'axis'))),
          withSigma ? ['x', 'y', 'z'].map((a) => h('th', { attrs: { scope: 'col' } }, t('others.sigma', { axis: a, unit: t(`units.${unitSlug(c.state.residualUnit)}`) }))) : null,
        )),
        h('tbody', {}, Array.from({ length: shown }, (_, i) => h('tr', {},
          h('th', { attrs: { scope: 'row' } }, data(packedAt(m.ids, i), 'id')),
          cells(m.xyz, i).map((v) => h('td', {}, data(fixed(v, decimals)))),
          withSigma ? cells(m.sigma, i).map((v) => h('td', {}, data(fixed(v * f, c.state.decimals)))) : null,
        ))),
      ),
    ),
    shown < m.count ? h('p', { class: 'hint' }, t('others.truncated', { shown, count: m.count })) : null,
    h('button', { class: 'no-print', attrs: { type: 'button', 'data-testid': 'others-download', 'data-focus': 'others-download' }, on: { click: () => c.act.download('others') } }, t('others.download')),
  ]);
  return el;
}

/** Rows drawn at most; the download holds every point. */
const MAX_SHOWN = 2000;

export const others: Section = group(
  (c) => [c.lang],
  (c) => h('section', { class: 'others', attrs: { 'aria-labelledby': 'others-title' } }, h('h2', { id: 'others-title' }, c.t('others.title'))),
  [
    { deps: (c) => [c.lang, c.revision], render: input },
    { deps: (c) => [c.lang, c.result.others, c.result.fit?.ok, c.state.inputUnit, c.state.residualUnit, c.state.decimals], render: output },
  ],
);
