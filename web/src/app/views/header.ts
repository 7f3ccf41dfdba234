// The title, the toolbar and its one-line confirmations, and the footer.
import { LANGS, type Lang, type MessageKey } from '../../i18n/i18n';
import { h } from '../dom';
import type { Ctx, Section } from '../view';

/** Each language named in itself, so these are not translated. */
const NATIVE: Record<Lang, { name: string; tag: string }> = { en: { name: 'English', tag: 'en' }, zh: { name: '中文', tag: 'zh-Hans' } };

function toolbar(c: Ctx): HTMLElement {
  const { t, act } = c;
  const sessionInput = h('input', {
    class: 'visually-hidden',
    attrs: { type: 'file', accept: '.json,application/json', tabindex: -1, 'aria-hidden': 'true', 'data-testid': 'session-file' },
    on: {
      change: () => {
        const f = sessionInput.files?.[0];
        sessionInput.value = '';
        if (f) act.openSession(f);
      },
    },
  });
  const button = (key: MessageKey, testId: string, onClick: () => void) =>
    h('button', { attrs: { type: 'button', 'data-testid': testId, 'data-focus': testId }, on: { click: onClick } }, t(key));
  const langSelect = h(
    'select',
    { id: 'lang', attrs: { 'data-testid': 'lang', 'data-focus': 'lang' }, on: { change: () => act.switchLang(langSelect.value as Lang) } },
    LANGS.map((l) => h('option', { attrs: { value: l, lang: NATIVE[l].tag, 'data-raw': true } }, NATIVE[l].name)),
  );
  langSelect.value = c.lang;
  return h('div', { class: 'toolbar no-print', attrs: { role: 'toolbar', 'aria-label': t('toolbar.label') } },
    button('toolbar.example', 'load-example', act.loadExample),
    button('toolbar.save', 'save-session', act.saveSession),
    button('toolbar.open', 'open-session', () => sessionInput.click()),
    sessionInput,
    button('toolbar.print', 'print', act.print),
    button('toolbar.share', 'share', act.share),
    button('toolbar.clear', 'clear', act.clear),
    h('label', { attrs: { for: 'lang' } }, t('app.language')),
    langSelect,
  );
}

export const header: Section = {
  deps: (c) => [c.lang],
  render: (c) =>
    h('header', {},
      h('div', { class: 'title' }, h('h1', {}, c.t('app.title')), h('p', { class: 'subtitle' }, c.t('app.subtitle'))),
      toolbar(c),
    ),
};

/** A short confirmation ("Share link copied."), announced politely. */
export const toolbarNote: Section = {
  deps: (c) => [c.note],
  render: (c) => h('p', { class: 'toolbar-note no-print', attrs: { role: 'status', 'data-testid': 'toolbar-note' } }, c.note),
};

export const footer: Section = {
  deps: (c) => [c.lang],
  render: (c) =>
    h('footer', {},
      h('p', {}, c.t('app.offline')),
      h('p', {}, c.t('app.method')),
      h('p', {}, c.t('app.version', { version: c.meta().version })),
    ),
};
