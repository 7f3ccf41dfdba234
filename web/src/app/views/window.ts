// Index arithmetic of a window over rows of one fixed height: which rows a scroll position shows,
// and how tall the spacers above and below them are. The scroll range is capped (MAX_SCROLL_PX):
// browsers stop laying out or scrolling elements past a few million pixels (Firefox near
// 17.9 M px, 10⁶ rows of 28 px are 28 M px), so past the cap the scroll position maps
// proportionally onto the rows, and the last row is reached at the end of the range. Below the
// cap the mapping is the identity, and rows sit where their index puts them. DOM-free.

/** The tallest scroll range used, in px: under every browser's limit. */
export const MAX_SCROLL_PX = 10_000_000;

export interface Rows {
  count: number;
  /** Height of one row, px. */
  rowHeight: number;
  /** The visible height of the rows' area (the scroll box's, less a sticky heading), px. */
  view: number;
  /** The cap on the scroll range; MAX_SCROLL_PX unless a test says otherwise. */
  max?: number;
}

/** The height of the scrolled content: every row's, or the cap. */
export function contentHeight(g: Rows): number {
  return Math.min(g.count * g.rowHeight, g.max ?? MAX_SCROLL_PX);
}

/** The largest scroll position. */
export function maxScroll(g: Rows): number {
  return Math.max(0, contentHeight(g) - g.view);
}

/** Real px (into all the rows, count × rowHeight) per px scrolled; 1 below the cap. */
export function scaleOf(g: Rows): number {
  const range = maxScroll(g);
  const real = Math.max(0, g.count * g.rowHeight - g.view);
  return range > 0 && real > range ? real / range : 1;
}

/** The offset into all the rows shown at the top of the view for a scroll position. */
export function realOffset(scrollTop: number, g: Rows): number {
  const s = Math.min(Math.max(0, scrollTop), maxScroll(g));
  return s * scaleOf(g);
}

/** The scroll position that shows `real` px into the rows at the top of the view (clamped). */
export function scrollFor(real: number, g: Rows): number {
  return Math.min(maxScroll(g), Math.max(0, real / scaleOf(g)));
}

/** The scroll position that puts row p at the top of the view (or as near as the range allows). */
export function scrollToRow(p: number, g: Rows): number {
  return scrollFor(p * g.rowHeight, g);
}

/** The rows drawn and the spacers around them. */
export interface Slice {
  /** First and last row drawn (last < first: none). */
  first: number;
  last: number;
  /** Heights of the spacers above and below the drawn rows, px; with the rows they make up
   * contentHeight. */
  before: number;
  after: number;
}

/**
 * The rows to draw at a scroll position: those in view and `overscan` either side, placed so
 * that row p sits at (p × rowHeight − realOffset) below the top of the view. Past the cap, the
 * rows above the content's top edge and below its bottom edge cannot be placed and are left
 * out (near the two ends of the range only).
 */
export function sliceAt(scrollTop: number, g: Rows, overscan = 5): Slice {
  const { count, rowHeight: rh } = g;
  const content = contentHeight(g);
  if (count <= 0 || rh <= 0) return { first: 0, last: -1, before: 0, after: content };
  const s = Math.min(Math.max(0, scrollTop), maxScroll(g));
  const real = realOffset(s, g);
  // Row p's top in the content: s − real + p·rh (s = real below the cap).
  const shift = s - real;
  let first = Math.max(0, Math.floor(real / rh) - overscan);
  let last = Math.min(count - 1, Math.ceil((real + g.view) / rh) - 1 + overscan);
  // Only rows that lie wholly inside the content.
  first = Math.max(first, Math.ceil(-shift / rh - 1e-9));
  last = Math.min(last, Math.floor((content - shift) / rh + 1e-9) - 1);
  if (last < first) return { first: 0, last: -1, before: 0, after: content };
  const before = Math.max(0, shift + first * rh);
  const after = Math.max(0, content - before - (last - first + 1) * rh);
  return { first, last, before, after };
}

/** The row at `y` px below the top of the view (for hit tests and keyboard paging). */
export function rowAt(y: number, scrollTop: number, g: Rows): number {
  // A row's top edge counts as the row despite rounding in the scaled mapping (1e-6 px).
  return Math.min(g.count - 1, Math.max(0, Math.floor((realOffset(scrollTop, g) + y + 1e-6) / g.rowHeight)));
}
