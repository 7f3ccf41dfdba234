// The residual table's window arithmetic (views/window.ts): rows in view, spacers, the scaled
// scroll range past the cap, and every row reachable, the last one included.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_SCROLL_PX, contentHeight, maxScroll, realOffset, rowAt, scaleOf, scrollFor, scrollToRow, sliceAt, type Rows } from '../src/app/views/window';

const RH = 28;
const rows = (count: number, view = 450, max?: number): Rows => ({ count, rowHeight: RH, view, max });

/** Row p's top relative to the top of the view, as the slice places it. */
const placed = (p: number, scrollTop: number, g: Rows) => {
  const s = sliceAt(scrollTop, g, 0);
  return s.before + (p - s.first) * g.rowHeight - Math.min(Math.max(0, scrollTop), maxScroll(g));
};

describe('below the cap', () => {
  it('the rows in view, with the overscan either side', () => {
    const g = rows(1000);
    expect(sliceAt(0, g, 5)).toEqual({ first: 0, last: Math.ceil(450 / RH) - 1 + 5, before: 0, after: (1000 - 22) * RH });
    const s = sliceAt(10 * RH + 3, g, 5);
    expect(s.first).toBe(5);
    expect(s.last).toBe(Math.ceil((10 * RH + 3 + 450) / RH) - 1 + 5);
    expect(s.before).toBe(5 * RH);
    expect(s.before + (s.last - s.first + 1) * RH + s.after).toBe(1000 * RH);
  });

  it('the mapping is the identity and a row sits where its index puts it', () => {
    const g = rows(5000);
    expect(scaleOf(g)).toBe(1);
    expect(realOffset(1234, g)).toBe(1234);
    expect(scrollToRow(100, g)).toBe(100 * RH);
    expect(placed(100, 100 * RH, g)).toBe(0);
  });

  it('fewer rows than fill the view: all of them, nothing to scroll', () => {
    const g = rows(3);
    expect(maxScroll(g)).toBe(0);
    expect(sliceAt(500, g)).toEqual({ first: 0, last: 2, before: 0, after: 0 });
  });

  it('no rows: nothing drawn', () => {
    expect(sliceAt(0, rows(0))).toEqual({ first: 0, last: -1, before: 0, after: 0 });
  });
});

describe('past the cap', () => {
  it('caps the content and scales the scroll position onto the rows', () => {
    const g = rows(1_000_000);
    expect(contentHeight(g)).toBe(MAX_SCROLL_PX);
    expect(scaleOf(g)).toBeCloseTo((1_000_000 * RH - 450) / (MAX_SCROLL_PX - 450), 12);
    expect(realOffset(maxScroll(g), g)).toBeCloseTo(1_000_000 * RH - 450, 6);
  });

  it('the last row is drawn at the end of the range, its bottom on the view bottom', () => {
    for (const count of [357_143, 1_000_000, 3_000_000]) {
      const g = rows(count);
      const end = maxScroll(g);
      const s = sliceAt(end, g, 5);
      expect(s.last).toBe(count - 1);
      expect(s.after).toBeCloseTo(0, 6);
      expect(placed(count - 1, end, g) + RH).toBeCloseTo(g.view, 6);
      expect(rowAt(g.view - 1, end, g)).toBe(count - 1);
    }
  });

  it('spacers and rows make up the content at every scroll position', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 5_000_000 }), fc.double({ min: 0, max: 1, noNaN: true }), fc.integer({ min: 28, max: 2000 }), (count, at, view) => {
        const g = rows(count, view);
        const s = sliceAt(at * maxScroll(g), g, 5);
        expect(s.before).toBeGreaterThanOrEqual(0);
        expect(s.after).toBeGreaterThanOrEqual(0);
        expect(s.last).toBeLessThan(count);
        if (s.last >= s.first) expect(s.before + (s.last - s.first + 1) * RH + s.after).toBeCloseTo(contentHeight(g), 3);
      }),
    );
  });

  it('the row asked for is drawn, at the top of the view (away from the ends)', () => {
    fc.assert(
      fc.property(fc.integer({ min: 400_000, max: 5_000_000 }), fc.double({ min: 0.001, max: 0.999, noNaN: true }), (count, at) => {
        const g = rows(count);
        const p = Math.floor(at * (count - 20));
        const top = scrollToRow(p, g);
        const s = sliceAt(top, g, 5);
        expect(p).toBeGreaterThanOrEqual(s.first);
        expect(p).toBeLessThanOrEqual(s.last);
        expect(Math.abs(placed(p, top, g))).toBeLessThan(1e-6 * count + 1e-3);
        expect(rowAt(0, top, g)).toBe(p);
      }),
    );
  });

  it('scroll position and real offset round-trip', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 5_000_000 }), fc.double({ min: 0, max: 1, noNaN: true }), (count, at) => {
        const g = rows(count);
        const s = at * maxScroll(g);
        expect(scrollFor(realOffset(s, g), g)).toBeCloseTo(s, 6);
      }),
    );
  });

  it('a smaller cap behaves the same (as a browser with a lower limit would need)', () => {
    const g = rows(10_000, 450, 100_000);
    expect(contentHeight(g)).toBe(100_000);
    const s = sliceAt(maxScroll(g), g, 5);
    expect(s.last).toBe(9_999);
    expect(placed(9_999, maxScroll(g), g) + RH).toBeCloseTo(450, 6);
  });
});
