// Helpers for system tests: start real g2u processes on loopback, talk to them over HTTP, WebSocket
// and UDP, and always clean up. Every process gets ephemeral ports, so tests can run in parallel.
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import WebSocket from 'ws';

export const G2U = process.env.G2U_BINARY;
if (!G2U) throw new Error('G2U_BINARY is not set (ctest sets it; or export G2U_BINARY=build/server/g2u)');

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** A temporary folder removed at process exit. */
export function tempDir(prefix = 'g2u-system-') {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  process.on('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/** Waits until predicate() is truthy (polling), or throws with `what` after timeoutMs. */
export async function waitFor(what, predicate, timeoutMs = 10000, everyMs = 25) {
  const deadline = Date.now() + timeoutMs;
  let last;
  while (Date.now() < deadline) {
    try {
      last = await predicate();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(everyMs);
  }
  throw new Error(`timed out waiting for ${what} (last: ${last instanceof Error ? last.message : JSON.stringify(last)})`);
}

const children = new Set();
process.on('exit', () => {
  for (const c of children) {
    try { c.kill('SIGKILL'); } catch { /* gone */ }
  }
});

/**
 * Starts `g2u ARGS...`; resolves once a stdout line matches `ready` (a RegExp), with
 * {proc, match, lines(), stop(signal), exited}. Output is kept for failure messages.
 */
export function start(args, { ready = null, env = {}, timeoutMs = 15000 } = {}) {
  const proc = spawn(G2U, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
  children.add(proc);
  const out = [];
  let buffer = '';
  const exited = new Promise((resolve) => proc.on('exit', (code, signal) => { children.delete(proc); resolve({ code, signal }); }));
  const handle = {
    proc,
    exited,
    lines: () => out.slice(),
    output: () => out.join('\n'),
    async stop(signal = 'SIGTERM') {
      if (proc.exitCode !== null || proc.signalCode !== null) return exited;
      proc.kill(signal);
      const timer = setTimeout(() => proc.kill('SIGKILL'), 5000);
      const r = await exited;
      clearTimeout(timer);
      return r;
    },
  };
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`g2u ${args.join(' ')}: not ready after ${timeoutMs} ms:\n${handle.output()}`)), timeoutMs);
    const onLine = (line) => {
      out.push(line);
      if (ready) {
        const m = line.match(ready);
        if (m) { clearTimeout(timer); handle.match = m; resolve(handle); }
      }
    };
    proc.stdout.on('data', (d) => {
      buffer += d.toString();
      let i;
      while ((i = buffer.indexOf('\n')) >= 0) { onLine(buffer.slice(0, i)); buffer = buffer.slice(i + 1); }
    });
    proc.stderr.on('data', (d) => out.push(...d.toString().split('\n').filter(Boolean).map((l) => `[stderr] ${l}`)));
    proc.on('exit', (code, signal) => {
      clearTimeout(timer);
      if (!ready) resolve(handle);
      else reject(new Error(`g2u ${args.join(' ')} exited (${code ?? signal}) before ready:\n${handle.output()}`));
    });
    if (!ready) resolve(handle);
  });
}

/**
 * Starts `g2u serve` on ephemeral ports with its own data folder. Resolves to
 * {http, ws, glovePort, base, dataDir, db, get(), post(), put(), del(), state(), stop()}.
 */
export async function startServe(extraArgs = [], { dataDir = tempDir(), gloveHost = '127.0.0.1' } = {}) {
  const args = ['serve', '--http', '127.0.0.1:0', '--glove', `udp://${gloveHost}:0`, '--data-dir', dataDir, ...extraArgs];
  const h = await start(args, { ready: /^g2u serve: listening http=http:\/\/127\.0\.0\.1:(\d+) ws=(\d+) glove=udp:\/\/[^:]+:(\d+)/ });
  const base = `http://127.0.0.1:${h.match[1]}`;
  const request = async (method, route, body, headers = {}) => {
    const init = { method, headers: { ...headers } };
    if (body !== undefined) {
      init.body = typeof body === 'string' ? body : JSON.stringify(body);
      init.headers['Content-Type'] = init.headers['Content-Type'] ?? 'application/json';
    } else if (method !== 'GET') {
      init.body = '';
    }
    const res = await fetch(base + route, init);
    const text = await res.text();
    let json = null;
    try { json = JSON.parse(text); } catch { /* not JSON */ }
    return { status: res.status, json, text, headers: res.headers };
  };
  return {
    ...h,
    base,
    httpPort: Number(h.match[1]),
    wsPort: Number(h.match[2]),
    glovePort: Number(h.match[3]),
    dataDir,
    db: path.join(dataDir, 'sessions.db'),
    request,
    get: (r, headers) => request('GET', r, undefined, headers),
    post: (r, body, headers) => request('POST', r, body, headers),
    put: (r, body, headers) => request('PUT', r, body, headers),
    del: (r, headers) => request('DELETE', r, undefined, headers),
    state: async () => (await request('GET', '/api/state')).json,
  };
}

/** Starts `g2u glove-sim` sending to the console's glove port. */
export function startGloveSim(glovePort, { scenario = 'still', script = null, extra = [] } = {}) {
  const args = ['glove-sim', '--to', `127.0.0.1:${glovePort}`, '--scenario', scenario, ...extra];
  if (script) args.push('--script', script);
  return start(args, { ready: /^glove-sim: / });
}

/** Writes a hand-pose timeline (scenario format, docs/virtual-glove.md) and returns its path. */
export function writeScript(dir, name, spec) {
  const file = path.join(dir, `${name}.json`);
  fs.writeFileSync(file, JSON.stringify(spec, null, 2));
  return file;
}

/** A WebSocket client of the console's state stream; keeps every message it receives. */
export async function connectWs(wsPort, query = '') {
  const ws = new WebSocket(`ws://127.0.0.1:${wsPort}/ws${query}`);
  const messages = [];
  ws.on('message', (data) => {
    try { messages.push({ at: Date.now(), msg: JSON.parse(data.toString()) }); } catch { /* ignore */ }
  });
  await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  return { ws, messages, close: () => ws.close() };
}

/** A UDP socket bound on loopback: {socket, port, received[], send(buf, port)}. */
export async function udpSocket() {
  const socket = dgram.createSocket('udp4');
  const received = [];
  socket.on('message', (msg, rinfo) => received.push({ at: process.hrtime.bigint(), msg, rinfo }));
  await new Promise((r) => socket.bind(0, '127.0.0.1', r));
  return {
    socket,
    received,
    port: socket.address().port,
    send: (buf, port) => new Promise((r) => socket.send(buf, port, '127.0.0.1', r)),
    close: () => socket.close(),
  };
}
