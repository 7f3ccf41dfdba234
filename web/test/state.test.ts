// validateState, the one gate of every stored, opened or linked state, and migrateV1.
import { describe, expect, it } from 'vitest';
import { exampleState } from '../src/app/example';
import { translator } from '../src/i18n/i18n';
import { emptyState, FRAME_COUNT, frameLetter, MAX_DECIMALS, migrateV1, validateState, emptyUncertainty } from '../src/state/state';

const example = exampleState(translator('en'));

/** The failure of validateState(v), or a test failure when it accepted v. */
function refusal(v: unknown) {
  const r = validateState(v);
  if (r.ok) throw new Error(`accepted ${JSON.stringify(v)}`);
  return r.error;
}

describe('validateState accepts', () => {
  it('the empty state and the example unchanged', () => {
    expect(validateState(emptyState())).toEqual({ ok: true, value: emptyState() });
    expect(validateState(example)).toEqual({ ok: true, value: example });
    // JSON round trip, as storage and links do.
    expect(validateState(JSON.parse(JSON.stringify(example)))).toEqual({ ok: true, value: example });
  });

  it('an empty object as the defaults', () => {
    expect(validateState({})).toEqual({ ok: true, value: emptyState() });
  });

  it('missing fields, and missing fields of nested records, as their defaults', () => {
    const r = validateState({ decimals: 3, tolerance: { text: '12' }, sort: { descending: true }, frames: [{ text: '1,2,3' }, {}] });
    expect(r).toEqual({
      ok: true,
      value: {
        ...emptyState(),
        decimals: 3,
        tolerance: { text: '12', unit: 'µm' },
        sort: { column: 'order', descending: true },
        frames: [{ name: '', text: '1,2,3', uncertainty: emptyUncertainty() }, { name: '', text: '', uncertainty: emptyUncertainty() }],
      },
    });
  });

  it('a field given as undefined as absent', () => {
    expect(validateState({ decimals: undefined })).toEqual({ ok: true, value: emptyState() });
  });

  it('the bounds of decimals', () => {
    expect(validateState({ decimals: 0 }).ok).toBe(true);
    expect(validateState({ decimals: MAX_DECIMALS }).ok).toBe(true);
  });

  it('does not share its defaults between calls', () => {
    const a = validateState({});
    if (!a.ok) throw new Error('refused');
    a.value.frames[0].text = 'changed';
    a.value.excluded.push('x');
    expect(emptyState().frames[0].text).toBe('');
    expect(validateState({})).toEqual({ ok: true, value: emptyState() });
  });

  it('frame letters A and B', () => {
    expect(FRAME_COUNT).toBe(2);
    expect([frameLetter(0), frameLetter(1)]).toEqual(['A', 'B']);
  });
});

describe('validateState refuses, naming the field', () => {
  it.each<[string, unknown, string, Record<string, unknown>]>([
    ['a missing state', undefined, 'state_field', { field: 'state', expected: 'an object' }],
    ['null', null, 'state_field', { field: 'state', expected: 'an object' }],
    ['a string', 'hello', 'state_field', { field: 'state', expected: 'an object' }],
    ['a number', 5, 'state_field', { field: 'state', expected: 'an object' }],
    ['a list', [1, 2], 'state_field', { field: 'state', expected: 'an object' }],
    ['a mistyped nested field', { frames: [{ name: '', text: '' }, { name: '', text: 42 }] }, 'state_field', { field: 'frames[1].text', expected: 'text' }],
    ['a frame that is not an object', { frames: [{}, 'x'] }, 'state_field', { field: 'frames[1]', expected: 'an object' }],
    ['frames not a list', { frames: { a: {} } }, 'state_field', { field: 'frames', expected: 'a list' }],
    ['one frame', { frames: [{}] }, 'state_field', { field: 'frames', expected: '2 frames' }],
    ['three frames', { frames: [{}, {}, {}] }, 'state_field', { field: 'frames', expected: '2 frames' }],
    ['decimals 12', { decimals: 12 }, 'state_field', { field: 'decimals', expected: 'an integer from 0 to 8' }],
    ['decimals −1', { decimals: -1 }, 'state_field', { field: 'decimals', expected: 'an integer from 0 to 8' }],
    ['decimals 1.5', { decimals: 1.5 }, 'state_field', { field: 'decimals', expected: 'an integer from 0 to 8' }],
    ['decimals as text', { decimals: '3' }, 'state_field', { field: 'decimals', expected: 'an integer from 0 to 8' }],
    ['a bad input unit', { inputUnit: 'furlong' }, 'state_field', { field: 'inputUnit', expected: 'mm, m, in, ft' }],
    ['a bad residual unit', { residualUnit: 'um' }, 'state_field', { field: 'residualUnit', expected: 'µm, mm, m, in, mil' }],
    ['a bad tolerance unit', { tolerance: { text: '5', unit: 'nm' } }, 'state_field', { field: 'tolerance.unit', expected: 'µm, mm, m, in, mil' }],
    ['a tolerance number (v1 shape in v2)', { tolerance: 12 }, 'state_field', { field: 'tolerance', expected: 'an object' }],
    ['an unknown model', { model: 'affine' }, 'state_field', { field: 'model', expected: 'similarity, rigid, fixed_scale' }],
    ['a fixed scale number', { fixedScale: 8.5 }, 'state_field', { field: 'fixedScale', expected: 'text' }],
    ['an unknown sort column', { sort: { column: 'name', descending: false } }, 'state_field', { field: 'sort.column', expected: 'order, id, dx, dy, dz, d, loo, w, test, mdb' }],
    ['descending as text', { sort: { column: 'd', descending: 'yes' } }, 'state_field', { field: 'sort.descending', expected: 'true or false' }],
    ['an excluded ID that is a number', { excluded: ['1', 2] }, 'state_field', { field: 'excluded[1]', expected: 'text' }],
    ['an external without text', { externals: [{ name: 'x', text: null }] }, 'state_field', { field: 'externals[0].text', expected: 'text' }],
    ['bars nominal a number', { bars: { nominal: 1001.573 } }, 'state_field', { field: 'bars.nominal', expected: 'text' }],
    ['an unknown field', { colour: 'red' }, 'state_unknown_field', { field: 'colour' }],
    ['a v1 field in a v2 state', { a: { text: '' } }, 'state_unknown_field', { field: 'a' }],
    ['an unknown nested field', { frames: [{}, { name: '', text: '', unit: 'mm' }] }, 'state_unknown_field', { field: 'frames[1].unit' }],
    ['an unknown sort field', { sort: { column: 'd', reverse: true } }, 'state_unknown_field', { field: 'sort.reverse' }],
    ['an unknown bars field', { bars: { text: '', count: 3 } }, 'state_unknown_field', { field: 'bars.count' }],
  ])('%s', (_what, v, code, details) => {
    expect(refusal(v)).toEqual({ code, details });
  });

  it('__proto__ and constructor are not settings', () => {
    expect(refusal(JSON.parse('{"__proto__":{"decimals":3}}'))).toEqual({ code: 'state_unknown_field', details: { field: '__proto__' } });
    expect(refusal({ constructor: 'x' }).code).toBe('state_unknown_field');
    expect(refusal({ toString: 'x' }).code).toBe('state_unknown_field');
  });
});

describe('migrateV1', () => {
  const v1 = {
    a: { name: 'Station 1', text: '1,0,0,0\n2,1,0,0\n3,0,1,0\n' },
    b: { name: 'Station 2', text: '1,5,5,5\n2,6,5,5\n3,5,6,5\n' },
    residualUnit: 'mm',
    tolerance: 0.05,
    decimals: 3,
    excluded: ['2'],
  };

  it('turns a and b into frames and a tolerance number into text in the residual unit', () => {
    expect(validateState(migrateV1(v1))).toEqual({
      ok: true,
      value: {
        ...emptyState(),
        frames: [{ ...v1.a, uncertainty: emptyUncertainty() }, { ...v1.b, uncertainty: emptyUncertainty() }],
        residualUnit: 'mm',
        tolerance: { text: '0.05', unit: 'mm' },
        decimals: 3,
        excluded: ['2'],
      },
    });
  });

  it('takes µm when the v1 residual unit is missing or unknown (validateState then refuses the unit)', () => {
    expect(migrateV1({ tolerance: 12 })).toEqual({ tolerance: { text: '12', unit: 'µm' } });
    const bad = migrateV1({ tolerance: 12, residualUnit: 'furlong' }) as { tolerance: unknown };
    expect(bad.tolerance).toEqual({ text: '12', unit: 'µm' });
    expect(refusal(bad).details.field).toBe('residualUnit');
  });

  it('fills a missing frame with an empty one', () => {
    expect(migrateV1({ b: { name: 'B', text: 'x' } })).toEqual({ frames: [{ name: '', text: '' }, { name: 'B', text: 'x' }] });
  });

  it('leaves a state without v1 fields, and non-objects, as they are', () => {
    expect(migrateV1({ decimals: 2 })).toEqual({ decimals: 2 });
    for (const v of [null, 'text', 5, [1, 2], undefined]) expect(migrateV1(v)).toBe(v);
  });

  it('passes a mistyped v1 frame on to validateState, which names it', () => {
    expect(refusal(migrateV1({ a: { text: 3 } }))).toEqual({ code: 'state_field', details: { field: 'frames[0].text', expected: 'text' } });
  });

  it('leaves a tolerance that is not a number for validateState to check', () => {
    expect(migrateV1({ tolerance: { text: '5', unit: 'mm' } })).toEqual({ tolerance: { text: '5', unit: 'mm' } });
    expect(refusal(migrateV1({ tolerance: '5' })).details.field).toBe('tolerance');
  });

  it('does not change its argument', () => {
    const copy = JSON.parse(JSON.stringify(v1));
    migrateV1(v1);
    expect(v1).toEqual(copy);
  });
});
