// The calculator's state: everything the user typed or chose, nothing derived. It is what the
// session file and localStorage hold, so it stays plain JSON.
import type { LengthUnit, ResidualUnit } from '../lib/units';

export type ModelKind = 'similarity' | 'rigid' | 'fixed_scale';
export type ScaleUnit = 'factor' | 'ppm';
export type SortColumn = 'order' | 'id' | 'dx' | 'dy' | 'dz' | 'd' | 'loo';

export interface FramePane {
  /** User text: the frame's name. */
  name: string;
  /** User text: the pasted or opened point list. */
  text: string;
}

export interface ExternalResult {
  name: string;
  /** B's common points carried into A by another tool, e.g. the tracker's move-station output. */
  text: string;
}

export interface AppState {
  a: FramePane;
  b: FramePane;
  inputUnit: LengthUnit;
  residualUnit: ResidualUnit;
  decimals: number;
  model: ModelKind;
  /** As typed, so a half-typed number is never rewritten. */
  fixedScale: string;
  fixedScaleUnit: ScaleUnit;
  /** In the residual unit; rows with |d| above it are highlighted. 0 turns it off. */
  tolerance: number;
  /** IDs of common points taken out of the fit. */
  excluded: string[];
  sort: { column: SortColumn; descending: boolean };
  /** Points measured in B to carry into A. */
  otherPoints: string;
  externals: ExternalResult[];
  bars: { text: string; nominal: string; uncertainty: string };
}

export function emptyState(): AppState {
  return {
    a: { name: '', text: '' },
    b: { name: '', text: '' },
    inputUnit: 'mm',
    residualUnit: 'µm',
    decimals: 1,
    model: 'similarity',
    fixedScale: '0',
    fixedScaleUnit: 'ppm',
    tolerance: 50,
    excluded: [],
    sort: { column: 'order', descending: false },
    otherPoints: '',
    externals: [],
    bars: { text: '', nominal: '', uncertainty: '' },
  };
}
