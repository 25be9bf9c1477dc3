// The operator's display preferences, kept in localStorage: alarm sound on/off and the theme
// (normal or high contrast for sunlight). Pure over a Storage-like object.

export type Theme = 'normal' | 'contrast';

export interface KeyValue {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export const SOUND_KEY = 'g2u.alarm_sound';
export const THEME_KEY = 'g2u.theme';

/** Sound is on unless the operator turned it off (alarms should be heard by default). */
export function loadSound(store: KeyValue | null): boolean {
  return readKey(store, SOUND_KEY) !== 'off';
}

export function saveSound(store: KeyValue | null, on: boolean): void {
  writeKey(store, SOUND_KEY, on ? 'on' : 'off');
}

export function loadTheme(store: KeyValue | null): Theme {
  return readKey(store, THEME_KEY) === 'contrast' ? 'contrast' : 'normal';
}

export function saveTheme(store: KeyValue | null, theme: Theme): void {
  writeKey(store, THEME_KEY, theme);
}

/** localStorage, or null where the browser refuses it (private mode, file://). */
export function browserStore(): KeyValue | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

function readKey(store: KeyValue | null, key: string): string | null {
  try {
    return store?.getItem(key) ?? null;
  } catch {
    return null;
  }
}

function writeKey(store: KeyValue | null, key: string, value: string): void {
  try {
    store?.setItem(key, value);
  } catch {
    // storage full or refused: the choice holds for this page only
  }
}
