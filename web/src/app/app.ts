// Wires state, computation and rendering. Text panes are rendered once and keep the caret; every
// change recomputes and redraws the result sections below them.
import { parsePoints } from '../lib/parse';
import { coordinateDecimals, unitSlug } from '../lib/units';
import { detectLang, getLang, LANGS, setLang, t, type Lang } from '../i18n/i18n';
import type { Pairing } from '../lib/pairing';
import { attempt, compute, transformOthers, type Computation, type MovedPoint, type Outcome, type Solved } from './compute';
import { clear, download, h } from './dom';
import { exampleState } from './example';
import { inputHash, othersCsv, residualCsv, resultJson } from './exports';
import { errorText } from './messages';
import { barsView, type BarsView } from './render/bars';
import { errorChart, chartRange, type ChartHandle } from './render/chart';
import { comparisonView, externalEditors } from './render/compare';
import { pane, type PaneHandle } from './render/inputs';
import { options } from './render/options';
import { others, type OthersView } from './render/others';
import { residualTable } from './render/residuals';
import { reportHeader } from './render/report';
import { copyText, results } from './render/results';
import { fromSession, loadFrom, saveTo, toSession, type Store } from './session';
import { encodeShare } from '../share';
import { emptyState, type AppState, type SortColumn } from './state';

export const TOOL_NAME = 'procrustes-calculator';

export interface AppEnv {
  /** Where the state and the language persist. */
  store: Store;
  languages: readonly string[];
  version: string;
  now?: () => Date;
  /** Inside another page (custom element, widget): leaves the document's title and lang alone. */
  embedded?: boolean;
  /** The state to start from when the store holds none; the paper's example otherwise. */
  initial?: () => AppState;
  /** Called after every computation with the fit, or null when there is none. */
  onResult?: (solved: Solved | null, pairing: Pairing | null) => void;
}

const LANG_KEY = 'procrustes-calculator/lang';

export class App {
  private state: AppState;
  private panes: PaneHandle[] = [];
  private othersView: OthersView | null = null;
  private barsView: BarsView | null = null;
  private compareHost = h('div', { class: 'compare-host' });
  private resultHost = h('div', { class: 'result-host' });
  private charts: ChartHandle[] = [];
  private moved: Outcome<MovedPoint[]> | null = null;
  private pending = 0;
  /** This calculator's language; the catalogue's is page-wide, so it is set before each draw. */
  private lang: Lang;

  constructor(private root: HTMLElement, private env: AppEnv) {
    const stored = env.store.getItem(LANG_KEY);
    this.lang = LANGS.includes(stored as Lang) ? (stored as Lang) : detectLang(env.languages);
    setLang(this.lang);
    this.state = loadFrom(env.store) ?? env.initial?.() ?? exampleState();
    // Several calculators may share a page in different languages: take this one's back before
    // any of its handlers writes text.
    for (const type of ['input', 'change', 'click', 'drop', 'keydown']) {
      root.addEventListener(type, () => setLang(this.lang), { capture: true });
    }
    this.render();
  }

  /** Applies a change, saves it, and redraws the results (coalesced per frame). */
  update(patch: Partial<AppState>, full = false): void {
    Object.assign(this.state, patch);
    saveTo(this.env.store, this.state);
    if (full) {
      this.render();
      return;
    }
    if (this.pending) return;
    this.pending = requestAnimationFrame(() => {
      this.pending = 0;
      this.refresh();
    });
  }

  private render(): void {
    setLang(this.lang);
    if (!this.env.embedded) {
      document.documentElement.lang = getLang() === 'zh' ? 'zh-Hans' : 'en';
      document.title = t('app.title');
    }
    this.root.lang = getLang() === 'zh' ? 'zh-Hans' : 'en';
    clear(this.root);
    this.panes = [
      pane('a', this.state.a, (p) => this.update({ a: { ...this.state.a, ...p } })),
      pane('b', this.state.b, (p) => this.update({ b: { ...this.state.b, ...p } })),
    ];
    this.othersView = others(this.state, (text) => this.update({ otherPoints: text }), () => this.downloadOthers());
    this.barsView = barsView(this.state, (p) => this.update({ bars: { ...this.state.bars, ...p } }));
    this.root.append(
      this.header(),
      h('main', {},
        h('div', { class: 'panes' }, this.panes.map((p) => p.element)),
        options(this.state, (p) => this.update(p)),
        this.resultHost,
        h('section', { class: 'comparison', attrs: { 'aria-labelledby': 'compare-title' } },
          h('h2', { id: 'compare-title' }, t('compare.title')),
          h('div', { class: 'no-print' }, externalEditors(this.state, { set: (externals) => this.update({ externals }) })),
          this.compareHost,
        ),
        this.barsView.element,
        this.othersView.element,
      ),
      h('footer', {}, h('p', {}, t('app.offline')), h('p', {}, t('app.method')), h('p', {}, t('app.version', { version: this.env.version }))),
    );
    this.refresh();
  }

  private header(): HTMLElement {
    const langSelect = h(
      'select',
      { id: 'lang', attrs: { 'data-testid': 'lang' }, on: { change: () => this.switchLang(langSelect.value as Lang) } },
      // Each language named in itself, so these are not translated.
      h('option', { attrs: { value: 'en', lang: 'en', 'data-raw': true } }, 'English'),
      h('option', { attrs: { value: 'zh', lang: 'zh-Hans', 'data-raw': true } }, '中文'),
    );
    langSelect.value = getLang();
    const sessionInput = h('input', {
      class: 'visually-hidden',
      attrs: { type: 'file', accept: '.json,application/json', tabindex: -1, 'aria-hidden': 'true' },
      on: { change: () => this.openSession(sessionInput) },
    });
    const button = (key: Parameters<typeof t>[0], testId: string, onClick: () => void) =>
      h('button', { attrs: { type: 'button', 'data-testid': testId }, on: { click: onClick } }, t(key));
    return h(
      'header',
      {},
      h('div', { class: 'title' }, h('h1', {}, t('app.title')), h('p', { class: 'subtitle' }, t('app.subtitle'))),
      h('div', { class: 'toolbar no-print', attrs: { role: 'toolbar', 'aria-label': t('app.title') } },
        button('toolbar.example', 'load-example', () => this.loadExample()),
        button('toolbar.save', 'save-session', () => this.saveSession()),
        button('toolbar.open', 'open-session', () => sessionInput.click()),
        sessionInput,
        button('toolbar.print', 'print', () => window.print()),
        button('toolbar.share', 'share', () => this.share()),
        button('toolbar.clear', 'clear', () => this.clearAll()),
        h('label', { attrs: { for: 'lang' } }, t('app.language')),
        langSelect,
      ),
      h('p', { class: 'toolbar-note', attrs: { 'aria-live': 'polite', 'data-testid': 'toolbar-note' } }),
    );
  }

  private note(text: string): void {
    this.root.querySelector('[data-testid="toolbar-note"]')?.replaceChildren(text);
  }

  private switchLang(lang: Lang): void {
    this.lang = lang;
    try {
      this.env.store.setItem(LANG_KEY, lang);
    } catch {
      // not remembered; still switched
    }
    this.render();
  }

  private loadExample(): void {
    const hasOwn = this.state.a.text.trim() || this.state.b.text.trim();
    if (hasOwn && !window.confirm(t('toolbar.confirmExample'))) return;
    this.state = exampleState();
    this.update({}, true);
  }

  private clearAll(): void {
    if (!window.confirm(t('toolbar.confirmClear'))) return;
    this.state = emptyState();
    this.update({}, true);
  }

  private saveSession(): void {
    download(`session-${this.stamp()}.json`, toSession(this.state, this.now()), 'application/json');
  }

  private openSession(input: HTMLInputElement): void {
    const file = input.files?.[0];
    input.value = '';
    if (!file) return;
    file.text().then((text) => {
      const s = fromSession(text);
      if (!s) {
        this.note(t('toolbar.sessionError'));
        return;
      }
      this.state = s;
      this.update({}, true);
    }, () => this.note(t('toolbar.sessionError')));
  }

  /** Copies a link to this page that restores the inputs, when they are small enough. */
  private share(): void {
    const fragment = encodeShare(this.state);
    if (!fragment) {
      this.note(t('toolbar.shareTooLong'));
      return;
    }
    const link = `${location.href.split('#')[0]}#${fragment}`;
    void copyText(link).then(() => this.note(t('toolbar.shareCopied')));
  }

  private now(): Date {
    return this.env.now?.() ?? new Date();
  }

  private stamp(): string {
    return this.now().toISOString().slice(0, 19).replace(/[:T]/g, '-');
  }

  private refresh(): void {
    setLang(this.lang);
    const c = compute(this.state);
    this.panes[0].status(c.a);
    this.panes[1].status(c.b);
    this.charts.forEach((ch) => ch.destroy());
    this.charts = [];
    clear(this.resultHost);
    clear(this.compareHost);
    this.moved = this.transformOtherPoints(c);
    this.othersView?.show(this.moved);
    this.barsView?.show(c.bars);
    this.env.onResult?.(c.solved?.ok ? c.solved.value : null, c.pairing?.ok ? c.pairing.value : null);
    if (!c.pairing) {
      this.resultHost.append(h('p', { class: 'hint' }, t('results.none')));
      return;
    }
    if (!c.pairing.ok) {
      this.resultHost.append(h('p', { class: 'error', attrs: { role: 'alert' } }, errorText(c.pairing.error)));
      return;
    }
    const pairing = c.pairing.value;
    const ids = pairing.pairs.map((p) => p.id);
    this.resultHost.append(
      h('p', { class: 'pairing', attrs: { 'data-testid': 'pairing' } },
        h('span', {}, t(pairing.byId ? 'pairing.byId' : 'pairing.byOrder', { count: pairing.pairs.length })),
        pairing.onlyA.length ? h('span', {}, t('pairing.onlyA', { ids: pairing.onlyA.join(', ') })) : null,
        pairing.onlyB.length ? h('span', {}, t('pairing.onlyB', { ids: pairing.onlyB.map((p) => p.id).join(', ') })) : null,
      ),
    );
    if (!c.solved?.ok) {
      if (c.solved) this.resultHost.append(h('p', { class: 'error', attrs: { role: 'alert', 'data-testid': 'fit-error' } }, t('results.error', { message: errorText(c.solved.error, ids) })));
      return;
    }
    const solved = c.solved.value;
    const unit = t(`units.${unitSlug(this.state.residualUnit)}`);
    const col = (k: number) => Float64Array.from(solved.rows, (r) => [r.dx, r.dy, r.dz][k]);
    const chartData = { ids, dx: col(0), dy: col(1), dz: col(2) };
    const chart = errorChart(chartData, {
      title: h('span', {}, t('chart.title')),
      unit,
      tolerance: this.state.tolerance,
      decimals: this.state.decimals,
      range: chartRange([chartData], this.state.tolerance),
    });
    this.charts.push(chart);
    const meta = this.meta();
    this.resultHost.prepend(reportHeader(this.state, { date: new Date(meta.created), version: meta.version, hash: meta.inputHash }, t(`method.${solved.report.model.kind}`)));
    this.resultHost.append(
      results(this.state, solved, pairing),
      residualTable(this.state, solved.rows, {
        sort: (column) => this.sortBy(column),
        toggle: (id, inFit) => this.toggle(id, inFit),
        exportCsv: () => download(`residuals-${this.stamp()}.csv`, residualCsv(solved.rows, unitSlug(this.state.residualUnit), this.state.decimals + 2), 'text/csv'),
        exportJson: () => download(`result-${this.stamp()}.json`, resultJson(this.state, solved, pairing, this.meta()), 'application/json'),
      }),
      h('section', { class: 'charts', attrs: { 'aria-label': t('chart.title') } }, chart.element),
    );
    if (c.comparison) {
      const view = comparisonView(this.state, c.comparison, pairing, solved.residualFactor);
      this.charts.push(...view.charts);
      this.compareHost.append(view.element);
    }
  }

  private meta() {
    return { tool: TOOL_NAME, version: this.env.version, created: this.now().toISOString(), inputHash: inputHash(this.state) };
  }

  /** B-only points of the common lists, then the points pasted under "Transform other points". */
  private transformOtherPoints(c: Computation): Outcome<MovedPoint[]> | null {
    const solved = c.solved?.ok ? c.solved.value : null;
    if (!solved || !c.b?.ok || !c.pairing?.ok) return null;
    const b = c.b.value;
    const onlyB = { ...b, points: c.pairing.value.onlyB.map((p) => b.points[p.b]) };
    const text = this.state.otherPoints;
    if (text.trim() === '' && onlyB.points.length === 0) return null;
    return attempt(() => [
      ...transformOthers(solved.report, onlyB),
      ...(text.trim() === '' ? [] : transformOthers(solved.report, parsePoints(text))),
    ]);
  }

  private downloadOthers(): void {
    if (this.moved?.ok) download(`points-in-A-${this.stamp()}.csv`, othersCsv(this.moved.value, coordinateDecimals(this.state.inputUnit) + 2), 'text/csv');
  }

  private sortBy(column: SortColumn): void {
    const s = this.state.sort;
    this.update({ sort: { column, descending: s.column === column ? !s.descending : false } });
  }

  private toggle(id: string, inFit: boolean): void {
    const excluded = new Set(this.state.excluded);
    if (inFit) excluded.delete(id);
    else excluded.add(id);
    this.update({ excluded: [...excluded] });
  }
}
