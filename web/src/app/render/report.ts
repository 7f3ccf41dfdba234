// The printed report's header: what a filed report must say about its data.
import { unitSlug } from '../../lib/units';
import { t } from '../../i18n/i18n';
import { data, h } from '../dom';
import type { AppState } from '../state';

export interface ReportMeta {
  date: Date;
  version: string;
  hash: string;
}

export function reportHeader(state: AppState, meta: ReportMeta, modelLabel: string): HTMLElement {
  const row = (key: Parameters<typeof t>[0], value: HTMLElement) => h('tr', {}, h('th', { attrs: { scope: 'row' } }, t(key)), h('td', {}, value));
  return h('section', { class: 'report-header print-only', attrs: { 'data-testid': 'report-header' } },
    h('h2', {}, t('report.title')),
    h('table', {}, h('tbody', {},
      row('report.date', data(meta.date.toISOString().slice(0, 16).replace('T', ' ') + ' UTC')),
      row('report.version', data(meta.version)),
      row('report.hash', data(meta.hash)),
      row('report.frames', h('span', {}, t('report.frameLine', { a: state.a.name, b: state.b.name }))),
      row('report.units', h('span', {}, t('report.unitLine', { input: t(`units.${unitSlug(state.inputUnit)}`), residual: t(`units.${unitSlug(state.residualUnit)}`) }))),
      row('report.model', h('span', {}, modelLabel)),
      row('report.direction', data('B → A: a = S·R·b + T')),
    )),
  );
}
