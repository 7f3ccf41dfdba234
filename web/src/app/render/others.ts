// "Transform other points": points measured in B, carried into A.
import { fixed } from '../../lib/format';
import { coordinateDecimals } from '../../lib/units';
import { t } from '../../i18n/i18n';
import type { MovedPoint, Outcome } from '../compute';
import { data, h, nextId } from '../dom';
import { errorText } from '../messages';
import type { AppState } from '../state';

export interface OthersView {
  element: HTMLElement;
  show(moved: Outcome<MovedPoint[]> | null): void;
}

export function others(state: AppState, onText: (text: string) => void, onDownload: () => void): OthersView {
  const id = nextId('others');
  const out = h('div', { attrs: { 'aria-live': 'polite' } });
  const element = h(
    'section',
    { class: 'others', attrs: { 'aria-labelledby': `${id}-title` } },
    h('h2', { id: `${id}-title` }, t('others.title')),
    h('label', { attrs: { for: id } }, t('others.input')),
    h('textarea', {
      id,
      attrs: { rows: 6, spellcheck: 'false', wrap: 'off', 'data-testid': 'others-input' },
      props: { value: state.otherPoints },
      on: { input: (e) => onText((e.target as HTMLTextAreaElement).value) },
    }),
    out,
  );
  const decimals = coordinateDecimals(state.inputUnit) + 1;
  return {
    element,
    show(moved) {
      out.replaceChildren();
      if (!moved) {
        out.append(h('p', { class: 'hint' }, t('others.none')));
        return;
      }
      if (!moved.ok) {
        out.append(h('p', { class: 'error', attrs: { role: 'alert' } }, errorText(moved.error)));
        return;
      }
      out.append(
        h('h3', {}, t('others.result')),
        h(
          'table',
          { attrs: { 'data-testid': 'others-table' } },
          h('thead', {}, h('tr', {}, h('th', { attrs: { scope: 'col' } }, t('residuals.id')), ['x', 'y', 'z'].map((a) => h('th', { attrs: { scope: 'col' } }, data(a, 'axis'))))),
          h('tbody', {}, moved.value.map((p) => h('tr', {}, h('th', { attrs: { scope: 'row' } }, data(p.id, 'id')), p.xyz.map((c) => h('td', {}, data(fixed(c, decimals))))))),
        ),
        h('button', { class: 'no-print', attrs: { type: 'button', 'data-testid': 'others-download' }, on: { click: onDownload } }, t('others.download')),
      );
    },
  };
}
