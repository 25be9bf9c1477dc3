// HTTP helpers: JSON requests with the page's token, and the API's error shape as an exception.
import type { ApiErrorBody } from './types';

export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly code: string,
    message: string,
    readonly field?: string,
  ) {
    super(message);
  }
}

/** The access token the page was opened with (`?token=` in the URL), or null. */
export function pageToken(loc: { search: string; hash: string } = location): string | null {
  const fromSearch = new URLSearchParams(loc.search).get('token');
  if (fromSearch) return fromSearch;
  const q = loc.hash.indexOf('?');
  return q >= 0 ? new URLSearchParams(loc.hash.slice(q + 1)).get('token') : null;
}

/** Adds the token to a URL (for links and the WebSocket, which cannot send headers). */
export function withToken(url: string, token: string | null = pageToken()): string {
  if (!token) return url;
  return `${url}${url.includes('?') ? '&' : '?'}token=${encodeURIComponent(token)}`;
}

/** The WebSocket URL of this console. */
export function wsUrl(
  loc: { protocol: string; host: string; search: string; hash: string } = location,
): string {
  const scheme = loc.protocol === 'https:' ? 'wss' : 'ws';
  return withToken(`${scheme}://${loc.host}/ws`, pageToken(loc));
}

export async function api<T = unknown>(method: string, path: string, body?: unknown): Promise<T> {
  const headers: Record<string, string> = { Accept: 'application/json' };
  const token = pageToken();
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let res: Response;
  try {
    res = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  } catch (e) {
    throw new ApiError(0, 'network', `cannot reach the console (${(e as Error).message})`);
  }
  const text = await res.text();
  let json: unknown = null;
  if (text) {
    try {
      json = JSON.parse(text);
    } catch {
      json = null;
    }
  }
  if (!res.ok) {
    const err = (json as ApiErrorBody | null)?.error;
    throw new ApiError(
      res.status,
      err?.code ?? 'http_' + res.status,
      err?.message ?? `${res.status} ${res.statusText}`,
      err?.field,
    );
  }
  return json as T;
}
