// The element's starting state: a child <script type="application/json"> preset, then the
// attributes on top, validated as a session file is (unknown values take their defaults).
import { fromSession, SESSION_FORMAT, SESSION_VERSION } from '../app/session';
import { emptyState, type AppState } from '../app/state';

type Preset = Record<string, unknown>;

function presetScript(el: HTMLElement): Preset {
  const script = el.querySelector(':scope > script[type="application/json"]');
  if (!script) return {};
  try {
    const v: unknown = JSON.parse(script.textContent ?? '');
    if (v && typeof v === 'object' && !Array.isArray(v)) return v as Preset;
  } catch {
    // falls through to the warning
  }
  console.warn('procrustes-calculator: the preset <script type="application/json"> is not a JSON object; ignored');
  return {};
}

/** `"text"` or `{ name, text }`. */
const pane = (v: unknown) => (typeof v === 'string' ? { name: '', text: v } : v);

/** `fixed-scale="12.5 ppm"` in ppm, `fixed-scale="1.0000125"` a factor. */
function fixedScale(value: string): Partial<AppState> {
  const ppm = /^(.*?)\s*ppm$/i.exec(value);
  return ppm ? { fixedScale: ppm[1], fixedScaleUnit: 'ppm' } : { fixedScale: value, fixedScaleUnit: 'factor' };
}

function fromAttributes(el: HTMLElement): Preset {
  const out: Preset = {};
  const attr = (name: string, set: (v: string) => void) => {
    const v = el.getAttribute(name)?.trim();
    if (v) set(v);
  };
  attr('model', (v) => (out.model = v));
  attr('fixed-scale', (v) => Object.assign(out, fixedScale(v)));
  attr('input-unit', (v) => (out.inputUnit = v));
  // µ is awkward to type in wiki markup.
  attr('residual-unit', (v) => (out.residualUnit = v === 'um' ? 'µm' : v));
  attr('tolerance', (v) => (out.tolerance = Number(v)));
  attr('decimals', (v) => (out.decimals = Number(v)));
  attr('a-points', (v) => (out.a = v));
  attr('b-points', (v) => (out.b = v));
  return out;
}

export function initialState(el: HTMLElement): AppState {
  const state = { ...presetScript(el), ...fromAttributes(el) };
  state.a = pane(state.a);
  state.b = pane(state.b);
  return fromSession(JSON.stringify({ format: SESSION_FORMAT, version: SESSION_VERSION, state })) ?? emptyState();
}
