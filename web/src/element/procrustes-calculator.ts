// <procrustes-calculator>: the calculator in an open shadow root, for wiki and intranet pages.
// Options come from attributes and the points from a child <script type="application/json"> or
// the a-points / b-points attributes (see options.ts); each computation dispatches `result`.
// Styles are adopted sheets, so a strict CSP needs no 'unsafe-inline'.
// First: starts the engine's worker while the rest of the script loads.
import '../engine/boot';
import appCss from '../styles.css?inline';
import embedCss from '../embed/embed.css?inline';
import { App } from '../app/app';
import type { ResultDetail } from '../engine/detail';
import { initialState } from './options';
import { serveIfWorker } from '../engine/worker';

declare const __APP_VERSION__: string;

const TAG = 'procrustes-calculator';

let sheet: CSSStyleSheet | null = null;

/** One sheet for every element of the page; the page's :root variables move to the host. */
function styles(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync([appCss.replace(/:root\b/g, ':host'), embedCss].join('\n'));
  }
  return sheet;
}

// Defined on pages only: the same script is the engine's worker, which has no HTMLElement.
function define(): void {
class ProcrustesCalculator extends HTMLElement {
  #started = false;
  #result: ResultDetail | null = null;

  /** The last computation's detail, as in the `result` event; null when there is no fit. */
  get result(): ResultDetail | null {
    return this.#result;
  }

  connectedCallback(): void {
    if (this.#started) return;
    this.#started = true;
    // Upgraded while the parser is still inside it: the preset script is not there yet.
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', () => this.#start(), { once: true });
    else this.#start();
  }

  #start(): void {
    const shadow = this.attachShadow({ mode: 'open' });
    shadow.adoptedStyleSheets = [styles()];
    const root = document.createElement('div');
    root.className = this.hasAttribute('compact') ? 'procrustes-root compact' : 'procrustes-root';
    shadow.append(root);
    const lang = this.getAttribute('lang');
    const initial = initialState(this);
    new App(root, {
      languages: lang ? [lang] : (navigator.languages ?? [navigator.language]),
      version: __APP_VERSION__,
      embedded: true,
      initial: () => initial.state,
      initialNotice: initial.error,
      onDetail: (detail) => {
        this.#result = detail;
        this.dispatchEvent(new CustomEvent('result', { bubbles: true, composed: true, detail }));
      },
    });
  }
}

// A wiki may load the script twice; the first definition stays.
if (!customElements.get(TAG)) customElements.define(TAG, ProcrustesCalculator);
}

if (!serveIfWorker()) define();
