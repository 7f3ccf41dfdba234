// Views are pure functions of (state, result, translator): a section declares what it depends on
// and is rebuilt only when one of those changed. Controls the user types into are rebuilt only
// when their text is replaced from outside (revision), so the caret stays where it is; a rebuilt
// section gives focus (and the selection) back to the control that had it.
import type { Progress } from '../engine/bridge';
import type { ExportKind } from '../engine/exports';
import type { Result } from '../engine/pipeline';
import type { Lang, T } from '../i18n/i18n';
import type { PersistStatus } from '../state/persistence';
import type { AppState } from '../state/state';
import type { Failure } from '../state/outcome';

/** Something to tell the user above the calculator, with actions to resolve it. */
export type Notice =
  | { kind: 'persist'; status: PersistStatus }
  | { kind: 'stale'; savedAt: string; failedAt: string }
  | { kind: 'unreadable'; code: string }
  | { kind: 'adopted' }
  | { kind: 'link-error'; error: Failure }
  | { kind: 'session-error'; error: Failure; file: string }
  | { kind: 'file-error'; error: Failure; file: string; target: string }
  | { kind: 'state-error'; error: Failure }
  | { kind: 'no-worker' };

export interface Actions {
  /** A user edit: merged into the state, saved, recomputed. */
  update(patch: Partial<AppState>): void;
  /** Replaces the whole state (example, session, clear, link): text controls are rebuilt. */
  replace(state: AppState): void;
  /** Text for a frame pane. */
  frame(index: number, patch: Partial<AppState['frames'][number]>): void;
  toggle(id: string, inFit: boolean): void;
  sort(column: AppState['sort']['column']): void;
  openPoints(file: File, target: (text: string) => void, label: string): void;
  switchLang(lang: Lang): void;
  loadExample(): void;
  clear(): void;
  saveSession(): void;
  openSession(file: File): void;
  share(): void;
  print(): void;
  returnToMain(): void;
  makeMain(): void;
  dismiss(notice: Notice): void;
  download(kind: ExportKind): void;
  /** Stops the computation under way. */
  cancel(): void;
  /** Computes again (after a Cancel). */
  recompute(): void;
}

export interface Ctx {
  state: AppState;
  result: Result;
  t: T;
  lang: Lang;
  act: Actions;
  /** Bumped whenever the state is replaced from outside the text controls. */
  revision: number;
  notices: Notice[];
  /** A short confirmation under the toolbar ("Share link copied."). */
  note: string;
  /** The computation under way, once it has run long enough to show; null when idle. */
  progress: Progress | null;
  /** Version, time and input hash for reports and exports (computed when asked). */
  meta(): { version: string; created: string; inputHash: string };
}

export interface Section {
  deps(c: Ctx): readonly unknown[];
  render(c: Ctx): Node;
  /** Sections drawn inside the rendered element, each kept current on its own. */
  children?: Section[];
}

/** An element holding sections of its own, e.g. a pane's inputs and its status line. */
export function group(deps: Section['deps'], render: (c: Ctx) => HTMLElement, children: Section[]): Section {
  return { deps, render, children };
}

interface Mounted {
  deps: readonly unknown[];
  node: Node;
  inner: Sections | null;
}

function sameDeps(p: readonly unknown[], q: readonly unknown[]): boolean {
  return p.length === q.length && p.every((x, i) => Object.is(x, q[i]));
}

/** What had focus inside `node`: its data-focus key and, for text controls, the selection. */
function focusOf(node: Node): { key: string; start: number | null; end: number | null; scroll: number } | null {
  const root = node.getRootNode() as Document | ShadowRoot;
  const active = root.activeElement;
  if (!active || !node.contains(active)) return null;
  const el = active.closest<HTMLElement>('[data-focus]');
  if (!el) return null;
  const text = el as HTMLInputElement;
  const selectable = el instanceof HTMLTextAreaElement || (el instanceof HTMLInputElement && ['text', 'search'].includes(el.type));
  return { key: el.dataset.focus ?? '', start: selectable ? text.selectionStart : null, end: selectable ? text.selectionEnd : null, scroll: el.scrollTop };
}

function restoreFocus(node: Node, f: NonNullable<ReturnType<typeof focusOf>>): void {
  const el = (node as Element).querySelector?.<HTMLElement>(`[data-focus="${CSS.escape(f.key)}"]`);
  if (!el) return;
  el.focus({ preventScroll: true });
  if (f.start !== null && 'setSelectionRange' in el) (el as HTMLInputElement).setSelectionRange(f.start, f.end);
  el.scrollTop = f.scroll;
}

/** Mounts sections in order under `host` and keeps them current. */
export class Sections {
  private mounted: (Mounted | null)[];

  constructor(
    private host: HTMLElement,
    private sections: Section[],
  ) {
    this.mounted = sections.map(() => null);
  }

  /** Rebuilds every section whose dependencies changed. */
  draw(c: Ctx): void {
    this.sections.forEach((s, i) => {
      const deps = s.deps(c);
      const old = this.mounted[i];
      if (old && sameDeps(old.deps, deps)) {
        old.inner?.draw(c);
        return;
      }
      const node = s.render(c);
      const focus = old ? focusOf(old.node) : null;
      if (old) {
        old.inner?.destroy();
        this.host.replaceChild(node, old.node);
      } else {
        const next = this.mounted.slice(i + 1).find((m) => m)?.node ?? null;
        this.host.insertBefore(node, next);
      }
      const inner = s.children ? new Sections(node as HTMLElement, s.children) : null;
      inner?.draw(c);
      if (focus) restoreFocus(node, focus);
      this.mounted[i] = { deps, node, inner };
    });
  }

  /** Removes everything, e.g. before a language switch rebuilds the page. */
  destroy(): void {
    for (const m of this.mounted) {
      m?.inner?.destroy();
      if (m) this.host.removeChild(m.node);
    }
    this.mounted = this.sections.map(() => null);
  }
}
