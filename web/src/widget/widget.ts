// The iframe widget: the compact calculator with its inputs from the URL fragment (share.ts),
// re-read on every hashchange, and nothing stored. No fragment shows the paper's example; a
// fragment that is not a share link shows empty panes rather than stale figures. ?lang=zh|en
// picks the language.
import '../styles.css';
import '../embed/embed.css';
import { App } from '../app/app';
import { exampleState } from '../app/example';
import { emptyState, type AppState } from '../app/state';
import { MemoryStore } from '../embed/memory-store';
import { decodeShare } from '../share';

declare const __APP_VERSION__: string;

function fromHash(): AppState {
  return location.hash.length > 1 ? (decodeShare(location.hash) ?? emptyState()) : exampleState();
}

const root = document.getElementById('app');
if (root) {
  const lang = new URLSearchParams(location.search).get('lang');
  const app = new App(root, {
    store: new MemoryStore(),
    languages: lang ? [lang] : (navigator.languages ?? [navigator.language]),
    version: __APP_VERSION__,
    initial: fromHash,
  });
  addEventListener('hashchange', () => app.update(fromHash(), true));
}
