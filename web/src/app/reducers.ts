// State changes that are more than a merge: sorting and taking points in and out of the fit.
import type { AppState, SortColumn } from '../state/state';

/** Columns of errors, where a first click should show the worst first. */
const ERROR_COLUMNS: readonly SortColumn[] = ['dx', 'dy', 'dz', 'd', 'loo', 'w', 'test', 'mdb'];

/** Sorting by `column`: a new error column starts worst first, a repeated click reverses. */
export function sortBy(state: AppState, column: SortColumn): Partial<AppState> {
  const s = state.sort;
  const descending = s.column === column ? !s.descending : ERROR_COLUMNS.includes(column);
  return { sort: { column, descending } };
}

/** Takes a point in or out of the fit. */
export function toggle(state: AppState, id: string, inFit: boolean): Partial<AppState> {
  const excluded = new Set(state.excluded);
  if (inFit) excluded.delete(id);
  else excluded.add(id);
  return { excluded: [...excluded] };
}

/** The residual unit changed: the tolerance follows it, converted, so its label and the table's
 * figures stay in one unit. */
export function convertLength(text: string, factor: number): string {
  const v = Number(text.trim());
  if (text.trim() === '' || !Number.isFinite(v)) return text;
  return String(Number((v * factor).toPrecision(12)));
}

/** The fixed scale's unit changed: 8.5 ppm becomes the factor 1.0000085 and back. */
export function convertScale(text: string, to: AppState['fixedScaleUnit']): string {
  const v = Number(text.trim());
  if (text.trim() === '' || !Number.isFinite(v)) return text;
  const converted = to === 'factor' ? 1 + v * 1e-6 : (v - 1) * 1e6;
  return String(Number(converted.toPrecision(to === 'factor' ? 15 : 10)));
}
