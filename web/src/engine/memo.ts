// Stage caches of the pipeline: a stage reruns only when one of its inputs changed.

/** `f` remembering its last call: the same arguments (compared with Object.is) return the last
 * result without running `f`. */
export function memoLast<A extends unknown[], R>(f: (...args: A) => R): (...args: A) => R {
  let last: { args: A; result: R } | null = null;
  return (...args: A) => {
    if (last && last.args.length === args.length && last.args.every((a, i) => Object.is(a, args[i]))) return last.result;
    const result = f(...args);
    last = { args, result };
    return result;
  };
}

/** `f` of one text, remembering the results of the last `size` distinct texts. */
export function memoText<R>(f: (text: string) => R, size = 16): (text: string) => R {
  const cache = new Map<string, R>();
  return (text: string) => {
    const hit = cache.get(text);
    if (hit !== undefined || cache.has(text)) {
      cache.delete(text);
      cache.set(text, hit as R);
      return hit as R;
    }
    const result = f(text);
    cache.set(text, result);
    if (cache.size > size) cache.delete(cache.keys().next().value as string);
    return result;
  };
}
