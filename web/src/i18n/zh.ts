// 简体中文 catalogue. Must have exactly the keys of en.ts.
import { en, type Catalogue } from './en';

// Filled in with the translations; until then the English text stands in.
export const zh: Catalogue = { ...en };
