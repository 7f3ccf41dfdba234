// The two point panes, "Reference frame (A)" and "Frame to transform (B)".
import type { ParsedList } from '../../lib/parse';
import { t, type MessageKey } from '../../i18n/i18n';
import type { Outcome } from '../compute';
import { append, clear, h, nextId } from '../dom';
import { errorText } from '../messages';
import type { FramePane } from '../state';

export interface PaneHandle {
  element: HTMLElement;
  /** Shows the parse outcome under the text box. */
  status(outcome: Outcome<ParsedList> | null): void;
}

/** Selects line `line` (1-based) of a textarea, so the user sees where the error is. */
export function selectLine(area: HTMLTextAreaElement, line: number): void {
  const lines = area.value.split(/\r\n|\r|\n/);
  let start = 0;
  for (let i = 0; i < line - 1 && i < lines.length; i++) start += lines[i].length + 1;
  area.focus();
  area.setSelectionRange(start, start + (lines[line - 1]?.length ?? 0));
}

function readFile(file: File, onText: (text: string) => void, onError: () => void): void {
  file.text().then(onText, onError);
}

export function pane(
  which: 'a' | 'b',
  frame: FramePane,
  onChange: (patch: Partial<FramePane>) => void,
): PaneHandle {
  const titleKey: MessageKey = which === 'a' ? 'pane.a.title' : 'pane.b.title';
  const nameId = nextId(`name-${which}`);
  const textId = nextId(`points-${which}`);
  const titleId = nextId(`title-${which}`);
  const statusEl = h('div', { class: 'status', attrs: { 'aria-live': 'polite', 'data-testid': `status-${which}` } });
  const area = h('textarea', {
    id: textId,
    attrs: { rows: 12, spellcheck: 'false', autocomplete: 'off', wrap: 'off', 'data-testid': `points-${which}` },
    props: { value: frame.text },
    on: { input: () => onChange({ text: area.value }) },
  });
  const setText = (text: string) => {
    area.value = text;
    onChange({ text });
  };
  const fileInput = h('input', {
    class: 'visually-hidden',
    attrs: { type: 'file', accept: '.csv,.txt,.tsv,.dat,text/plain,text/csv', tabindex: -1, 'aria-hidden': 'true' },
    on: {
      change: () => {
        const f = fileInput.files?.[0];
        if (f) readFile(f, setText, () => statusEl.replaceChildren(h('p', { class: 'error' }, t('pane.readError'))));
        fileInput.value = '';
      },
    },
  });
  area.addEventListener('dragover', (e) => {
    e.preventDefault();
    area.classList.add('drop');
  });
  area.addEventListener('dragleave', () => area.classList.remove('drop'));
  area.addEventListener('drop', (e) => {
    e.preventDefault();
    area.classList.remove('drop');
    const f = e.dataTransfer?.files?.[0];
    if (f) readFile(f, setText, () => statusEl.replaceChildren(h('p', { class: 'error' }, t('pane.readError'))));
  });

  const element = h(
    'section',
    { class: `pane pane-${which}`, attrs: { 'aria-labelledby': titleId } },
    h('h2', { id: titleId }, t(titleKey)),
    h('label', { attrs: { for: nameId } }, t('pane.name')),
    h('input', {
      id: nameId,
      attrs: { type: 'text', 'data-testid': `name-${which}` },
      props: { value: frame.name },
      on: { input: (e) => onChange({ name: (e.target as HTMLInputElement).value }) },
    }),
    h('label', { attrs: { for: textId } }, t('pane.points')),
    area,
    h(
      'div',
      { class: 'row' },
      h('button', { attrs: { type: 'button' }, on: { click: () => fileInput.click() } }, t('pane.open')),
      fileInput,
      h('span', { class: 'hint' }, t('pane.drop')),
    ),
    statusEl,
  );

  return {
    element,
    status(outcome) {
      clear(statusEl);
      if (!outcome) {
        statusEl.append(h('p', { class: 'hint' }, t('pane.empty')));
      } else if (outcome.ok) {
        const l = outcome.value;
        const summary = t('pane.summary', {
          count: l.points.length,
          ids: t(l.hasIds ? 'pane.withIds' : 'pane.withoutIds'),
          separator: t(`separator.${l.separator}`),
        });
        statusEl.append(
          h(
            'p',
            { class: 'ok parts' },
            h('span', {}, summary),
            l.header ? h('span', {}, t('pane.header')) : null,
            l.decimalComma ? h('span', {}, t('pane.decimalComma')) : null,
          ),
        );
      } else {
        const line = outcome.error.details.line;
        append(statusEl, [
          h('p', { class: 'error', attrs: { role: 'alert' } }, errorText(outcome.error)),
          typeof line === 'number'
            ? h('button', { attrs: { type: 'button' }, on: { click: () => selectLine(area, line) } }, t('pane.goToLine', { line }))
            : null,
        ]);
      }
    },
  };
}
