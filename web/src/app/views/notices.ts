// Banners above the calculator: what happened to the user's work (storage, other tabs, links,
// files that were refused) and the actions that resolve it. Nothing here is ever silent.
import type { MessageKey } from '../../i18n/i18n';
import { h } from '../dom';
import { errorText } from '../messages';
import type { Ctx, Notice, Section } from '../view';

const time = (iso: string) => (iso ? iso.slice(0, 16).replace('T', ' ') + ' UTC' : '—');

function banner(c: Ctx, n: Notice): HTMLElement | null {
  const { t, act } = c;
  const button = (key: MessageKey, testId: string, onClick: () => void) =>
    h('button', { attrs: { type: 'button', 'data-testid': testId, 'data-focus': testId }, on: { click: onClick } }, t(key));
  const dismiss = button('notice.dismiss', 'notice-dismiss', () => act.dismiss(n));
  const box = (kind: string, alert: boolean, text: string, ...buttons: HTMLElement[]) =>
    h('div', { class: `notice notice-${alert ? 'error' : 'info'}`, attrs: { role: alert ? 'alert' : 'status', 'data-testid': `notice-${kind}` } },
      h('p', {}, text),
      buttons.length ? h('div', { class: 'row no-print' }, buttons) : null,
    );
  switch (n.kind) {
    case 'persist': {
      const s = n.status;
      if (s.kind === 'unavailable') return box('unavailable', false, t('notice.unavailable'));
      if (s.kind === 'failed' && s.chars !== undefined)
        return box('save-failed', true, t('notice.tooLarge', { size: (s.chars / 1e6).toFixed(1) }), button('toolbar.save', 'notice-save-session', act.saveSession));
      if (s.kind === 'failed') return box('save-failed', true, t('notice.saveFailed', { time: time(s.at) }));
      if (s.kind === 'detached' && s.reason === 'other-tab')
        return box('other-tab', true, t('notice.otherTab'), button('notice.loadStored', 'load-stored', act.returnToMain), button('notice.makeMain', 'make-main', act.makeMain));
      if (s.kind === 'detached')
        return box('link', false, t('notice.link'), button('notice.backToStored', 'back-to-stored', act.returnToMain), button('notice.keepLink', 'keep-link', act.makeMain));
      return null;
    }
    case 'stale':
      return box('stale', true, t('notice.stale', { saved: time(n.savedAt), failed: time(n.failedAt) }), dismiss);
    case 'unreadable':
      return box('unreadable', true, t('notice.unreadable', { message: errorText(t, { code: n.code, details: {} }) }), dismiss);
    case 'adopted':
      return box('adopted', false, t('notice.adopted'), dismiss);
    case 'link-error':
      return box('link-error', true, t('notice.linkError', { message: errorText(t, n.error) }), dismiss);
    case 'session-error':
      return box('session-error', true, t('notice.sessionError', { file: n.file, message: errorText(t, n.error) }), dismiss);
    case 'file-error':
      return box('file-error', true, t('notice.fileError', { file: n.file, target: n.target, message: errorText(t, n.error) }), dismiss);
    case 'state-error':
      return box('state-error', true, t('notice.stateError', { message: errorText(t, n.error) }), dismiss);
    case 'no-worker':
      return box('no-worker', false, t('notice.noWorker'), dismiss);
  }
}

export const notices: Section = {
  deps: (c) => [c.lang, c.notices],
  render: (c) => h('div', { class: 'notices', attrs: { 'data-testid': 'notices' } }, c.notices.map((n) => banner(c, n))),
};
