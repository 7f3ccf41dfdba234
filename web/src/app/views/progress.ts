// The computation under way, once it runs long enough to notice: its step, a progress bar and
// Cancel. After a Cancel, the button that calculates again.
import { h } from '../dom';
import type { Ctx, Section } from '../view';

function render(c: Ctx): HTMLElement {
  const { t, act, progress } = c;
  const el = h('div', { class: 'progress no-print', attrs: { 'data-testid': 'progress', 'aria-live': 'polite' } });
  if (progress) {
    const stage = t(`progress.${progress.stage}`);
    const bar = h('progress', { attrs: { 'aria-label': stage } });
    // No figure yet: the bar runs without a value (indeterminate).
    if (progress.total > 0 && progress.done > 0) {
      bar.setAttribute('max', String(progress.total));
      bar.setAttribute('value', String(progress.done));
    }
    el.append(
      h('span', { attrs: { 'data-testid': 'progress-stage' } }, t('progress.label', { stage })),
      bar,
      h('button', { attrs: { type: 'button', 'data-testid': 'progress-cancel', 'data-focus': 'progress-cancel' }, on: { click: act.cancel } }, t('progress.cancel')),
    );
  } else if (c.result.fit && !c.result.fit.ok && c.result.fit.error.code === 'cancelled') {
    el.append(h('button', { attrs: { type: 'button', 'data-testid': 'recompute', 'data-focus': 'recompute' }, on: { click: act.recompute } }, t('progress.recompute')));
  }
  return el;
}

export const progress: Section = {
  deps: (c) => [c.lang, c.progress?.stage, c.progress?.done, c.progress?.total, c.progress === null, c.result.fit],
  render,
};
