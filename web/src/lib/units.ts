// Length units. The solver is unit-agnostic; the interface converts for display only.

export const LENGTH_UNITS = ['mm', 'm', 'in', 'ft'] as const;
export type LengthUnit = (typeof LENGTH_UNITS)[number];

export const RESIDUAL_UNITS = ['µm', 'mm', 'm', 'in', 'mil'] as const;
export type ResidualUnit = (typeof RESIDUAL_UNITS)[number];

const MM: Record<LengthUnit | ResidualUnit, number> = {
  'µm': 1e-3,
  mm: 1,
  m: 1000,
  in: 25.4,
  ft: 304.8,
  mil: 0.0254,
};

/** Factor that converts a length in `from` into `to`. */
export function lengthFactor(from: LengthUnit | ResidualUnit, to: LengthUnit | ResidualUnit): number {
  return MM[from] / MM[to];
}

/** Decimals that show a coordinate in `unit` to about 0.1 µm, as the paper's tables do. */
export function coordinateDecimals(unit: LengthUnit): number {
  return { mm: 4, m: 7, in: 6, ft: 7 }[unit];
}

/** Catalogue key suffix of a unit. */
export function unitSlug(u: LengthUnit | ResidualUnit): 'mm' | 'm' | 'in' | 'ft' | 'um' | 'mil' {
  return u === 'µm' ? 'um' : u;
}
