// Session list: filtering and sorting of the summaries (pure).
import type { SessionSummary } from './types';

export type SortKey = keyof SessionSummary;

export interface ListFilter {
  text: string; // matches glove id, link, notes, id
  onlyWarnings: boolean; // haptic_warnings > 0
  hideInterrupted: boolean;
}

export function filterSessions(list: SessionSummary[], f: ListFilter): SessionSummary[] {
  const needle = f.text.trim().toLowerCase();
  return list.filter((s) => {
    if (f.onlyWarnings && !(s.haptic_warnings > 0)) return false;
    if (f.hideInterrupted && s.interrupted) return false;
    if (!needle) return true;
    return [String(s.id), s.glove_id, s.uav_link, s.notes].some((v) =>
      String(v ?? '')
        .toLowerCase()
        .includes(needle),
    );
  });
}

export function sortSessions(list: SessionSummary[], key: SortKey, ascending: boolean): SessionSummary[] {
  const dir = ascending ? 1 : -1;
  return [...list].sort((a, b) => {
    const x = a[key];
    const y = b[key];
    if (x === y) return (a.id - b.id) * dir;
    if (x === null || x === undefined) return 1;
    if (y === null || y === undefined) return -1;
    if (typeof x === 'number' && typeof y === 'number') return (x - y) * dir;
    return String(x).localeCompare(String(y)) * dir;
  });
}
