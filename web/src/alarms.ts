// The lines of the alarm banner: console alarms, a lost WebSocket, stale data.
import type { StateSnapshot } from './types';
import type { LinkStatus } from './ws_client';

export function alarmLines(
  state: StateSnapshot | null,
  link: LinkStatus,
  stale: boolean,
  ageMs: number,
  retryMs: number,
): string[] {
  const out: string[] = [];
  if (link !== 'open') out.push(`NO CONNECTION TO THE CONSOLE — retrying (${(retryMs / 1000).toFixed(1)} s)`);
  else if (stale)
    out.push(
      Number.isFinite(ageMs)
        ? `DATA STALE — no state for ${(ageMs / 1000).toFixed(1)} s`
        : 'DATA STALE — no state received yet',
    );
  for (const a of state?.alarms ?? []) {
    const code = String(a.code ?? 'alarm')
      .toUpperCase()
      .replace(/_/g, ' ');
    out.push(a.message ? `${code}: ${a.message}` : code);
  }
  return out;
}
