// Entry point of the calculator page.
import './styles.css';
import { App } from './app/app';
import { startAudit } from './i18n/i18n';
import { decodeShare } from './share';

declare const __APP_VERSION__: string;

// ?audit=i18n records every catalogue string shown, for the browser test that looks for text
// outside the catalogues.
if (new URLSearchParams(location.search).get('audit') === 'i18n') {
  (window as unknown as { __i18nAudit: Set<string> }).__i18nAudit = startAudit();
}

const root = document.getElementById('app');
if (root) {
  const app = new App(root, { store: localStorage, languages: navigator.languages ?? [navigator.language], version: __APP_VERSION__ });
  // A share link's inputs replace the stored ones once; dropping the fragment then keeps a
  // reload from undoing the user's later edits.
  const shared = location.hash.length > 1 ? decodeShare(location.hash) : null;
  if (shared) {
    app.update(shared, true);
    history.replaceState(null, '', location.pathname + location.search);
  }
}
