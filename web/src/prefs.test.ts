import { describe, expect, it } from 'vitest';
import { loadSound, loadTheme, saveSound, saveTheme, type KeyValue } from './prefs';

const memory = (): KeyValue & { data: Map<string, string> } => {
  const data = new Map<string, string>();
  return { data, getItem: (k) => data.get(k) ?? null, setItem: (k, v) => void data.set(k, v) };
};

describe('prefs', () => {
  it('has sound on and the normal theme by default', () => {
    expect(loadSound(memory())).toBe(true);
    expect(loadTheme(memory())).toBe('normal');
    expect(loadSound(null)).toBe(true);
  });
  it('keeps what the operator chose', () => {
    const m = memory();
    saveSound(m, false);
    saveTheme(m, 'contrast');
    expect(loadSound(m)).toBe(false);
    expect(loadTheme(m)).toBe('contrast');
    saveSound(m, true);
    expect(loadSound(m)).toBe(true);
  });
  it('survives a storage that throws', () => {
    const bad: KeyValue = {
      getItem: () => {
        throw new Error('denied');
      },
      setItem: () => {
        throw new Error('full');
      },
    };
    expect(loadTheme(bad)).toBe('normal');
    expect(() => saveSound(bad, false)).not.toThrow();
  });
});
