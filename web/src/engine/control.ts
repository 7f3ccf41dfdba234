// How a run of the pipeline reports progress and lets newer work cancel it: the worker passes a
// control that posts progress and, at each pause, gives way to a newer request.
import type { Result } from './pipeline';

/** The pipeline's steps, as the progress bar names them. */
export const STAGES = ['parse', 'fit', 'loo', 'adjust', 'sort', 'compare', 'others'] as const;
export type Stage = (typeof STAGES)[number];

export interface Control {
  /** `done` of `total` units of `stage` are done. */
  progress(stage: Stage, done: number, total: number): void;
  /** Lets other work in; rejects with `Cancelled` when this run has been superseded. */
  pause(): Promise<void>;
  /** A result worth showing while the run goes on (a large fit before its leave-one-out). */
  partial(result: Result): void;
}

/** Thrown at a pause of a run that a newer request (or Cancel) has replaced. */
export class Cancelled extends Error {
  constructor() {
    super('cancelled');
  }
}

export const noControl: Control = {
  progress: () => {},
  pause: () => Promise.resolve(),
  partial: () => {},
};
