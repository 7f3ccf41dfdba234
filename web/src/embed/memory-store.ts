// State that lives as long as the page: each embedded calculator keeps its own, and a wiki page
// never inherits what the full calculator left in localStorage.
import type { Store } from '../app/session';

export class MemoryStore implements Store {
  private items = new Map<string, string>();

  getItem(key: string): string | null {
    return this.items.get(key) ?? null;
  }

  setItem(key: string, value: string): void {
    this.items.set(key, value);
  }

  removeItem(key: string): void {
    this.items.delete(key);
  }
}
