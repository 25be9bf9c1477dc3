// Helpers for system tests: start real g2u processes on loopback, talk to them over HTTP, WebSocket
// and UDP, and always clean up. Every process gets ephemeral ports, so tests can run in parallel.
// Every HTTP answer and WebSocket message that passes through these helpers is checked against
// docs/openapi.json (api_contract.mjs): an undocumented route, status or field fails the test.
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import http from 'node:http';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import WebSocket from 'ws';
import {
  checkClientMessage, checkHandshake, checkHttpAnswer, checkServerMessage, componentSchema, schemaProblems,
} from './api_contract.mjs';

export { allOperations, calledOperations, componentSchema, openapiText, schemaProblems } from './api_contract.mjs';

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
export async function startServe(extraArgs = [], { dataDir = tempDir(), gloveHost = '127.0.0.1', httpHost = '127.0.0.1' } = {}) {
  const args = ['serve', '--http', `${httpHost}:0`, '--glove', `udp://${gloveHost}:0`, '--data-dir', dataDir, ...extraArgs];
  const h = await start(args, { ready: /^g2u serve: listening http=http:\/\/[^:]+:(\d+) ws=(\d+) glove=udp:\/\/[^:]+:(\d+)/ });
  const base = `http://127.0.0.1:${h.match[1]}`;
  wsPorts.add(Number(h.match[2]));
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
    checkHttpAnswer({ method, url: route, status: res.status, contentType: res.headers.get('content-type'), text });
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

/** WebSocket ports of the consoles started here: their answers are checked against the /ws path. */
const wsPorts = new Set();
const serverOf = (port) => (wsPorts.has(Number(port)) ? 'ws' : 'http');

/**
 * A WebSocket client of the console's state stream; keeps every message it receives, each checked
 * against the document's server messages (and every message sent against its client messages).
 */
export async function connectWs(wsPort, query = '') {
  const route = `/ws${query}`;
  const ws = new WebSocket(`ws://127.0.0.1:${wsPort}${route}`);
  const messages = [];
  ws.on('message', (data) => {
    let msg;
    try { msg = JSON.parse(data.toString()); } catch { msg = data.toString(); }
    try { checkServerMessage(msg); } catch { /* recorded: api_contract's after() hook fails the file */ }
    messages.push({ at: Date.now(), msg });
  });
  const send = ws.send.bind(ws);
  ws.send = (data, ...rest) => { checkClientMessage(data); return send(data, ...rest); };
  await new Promise((resolve, reject) => {
    ws.once('open', resolve);
    ws.once('unexpected-response', (_req, res) => {
      ws.terminate();
      try { checkHandshake(route, res.statusCode); } catch (e) { reject(e); return; }
      reject(new Error(`WebSocket handshake refused: ${res.statusCode}`));
    });
    ws.once('error', reject);
  });
  checkHandshake(route, 101);
  return { ws, messages, close: () => ws.close() };
}

/** Opens and closes a WebSocket: resolves 'open', or the handshake's refusal status (checked). */
export function wsHandshake(wsPort, route = '/ws', headers = {}) {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${wsPort}${route}`, { headers });
    ws.once('open', () => { checkHandshake(route, 101); ws.close(); resolve('open'); });
    ws.once('unexpected-response', (_req, res) => {
      ws.terminate();
      try { checkHandshake(route, res.statusCode); } catch (e) { resolve(`contract: ${e.message}`); return; }
      resolve(res.statusCode);
    });
    ws.once('error', (e) => resolve(`error ${e.message}`));
  });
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

/**
 * One HTTP request with full control of the headers (Host, Origin, no Content-Length...), over
 * node:http, to the console's HTTP or WebSocket port. Resolves to {status, json, text, headers}.
 */
export function rawHttp(port, { method = 'GET', path: route = '/', headers = {}, body = null } = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, method, path: route, headers, setHost: !('Host' in headers) }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => {
        const text = Buffer.concat(chunks).toString();
        try {
          checkHttpAnswer({ server: serverOf(port), method, url: route, status: res.statusCode, contentType: res.headers['content-type'], text });
        } catch (e) {
          reject(e);
          return;
        }
        let json = null;
        try { json = JSON.parse(text); } catch { /* not JSON */ }
        resolve({ status: res.statusCode, json, text, headers: res.headers });
      });
    });
    req.on('error', reject);
    if (body !== null) req.write(body);
    req.end();
  });
}

/**
 * Writes `head` (a request's text, e.g. without Content-Length) on a raw TCP connection and reads
 * the answer until the server closes or timeoutMs: {status, text, json} (checked like every answer).
 */
export function rawSocketRequest(port, head, timeoutMs = 9000) {
  return new Promise((resolve, reject) => {
    const s = net.connect(port, '127.0.0.1', () => s.write(head));
    let got = '';
    let finished = false;
    const done = () => {
      if (finished) return;
      finished = true;
      clearTimeout(timer);
      s.destroy();
      const [headers, ...rest] = got.split('\r\n\r\n');
      const status = Number(headers.match(/^HTTP\/1\.1 (\d+)/)?.[1]);
      const type = headers.match(/^content-type: *(.*)$/im)?.[1] ?? '';
      const text = rest.join('\r\n\r\n');
      const [method, url] = head.split(' ');
      try {
        checkHttpAnswer({ server: serverOf(port), method, url, status, contentType: type, text });
      } catch (e) {
        reject(e);
        return;
      }
      let json = null;
      try { json = JSON.parse(text); } catch { /* not JSON */ }
      resolve({ status, text, json, raw: got });
    };
    const timer = setTimeout(done, timeoutMs);
    s.on('data', (d) => { got += d; });
    s.on('end', done);
    s.on('error', reject);
  });
}

/**
 * A WebSocket client that completes the handshake on a raw TCP socket and then never reads
 * (the socket is paused): {socket, close()}.
 */
export function stalledWsClient(wsPort, route = '/ws') {
  // A python3 child: node cannot shrink a socket's receive buffer, and with the default (several
  // MB on loopback) a client that never reads takes minutes to show. With 4 kB it shows in
  // seconds, like a stuck browser tab over Wi-Fi.
  const script = `
import socket, sys, time
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
s.connect(("127.0.0.1", ${wsPort}))
s.sendall(b"GET ${route} HTTP/1.1\\r\\nHost: 127.0.0.1:${wsPort}\\r\\nUpgrade: websocket\\r\\nConnection: Upgrade\\r\\n"
          b"Sec-WebSocket-Key: ZzJ1LXN5c3RlbS10ZXN0IQ==\\r\\nSec-WebSocket-Version: 13\\r\\n\\r\\n")
head = b""
while b"\\r\\n\\r\\n" not in head:
    chunk = s.recv(1)
    if not chunk: sys.exit(1)
    head += chunk
print(head.split(b"\\r\\n")[0].decode(), flush=True)
while True: time.sleep(3600)
`;
  return new Promise((resolve, reject) => {
    const child = spawn('python3', ['-c', script], { stdio: ['ignore', 'pipe', 'inherit'] });
    children.add(child);
    child.stdout.once('data', (d) => {
      const line = d.toString().trim();
      checkHandshake(route, Number(line.split(' ')[1]));
      if (!line.startsWith('HTTP/1.1 101')) reject(new Error(`handshake refused: ${line}`));
      else resolve({ close: () => child.kill('SIGKILL') });
    });
    child.on('exit', (code) => reject(new Error(`stalled client exited (${code})`)));
  });
}

/** Percentile p (0..100) of an array of numbers (nearest rank). */
export function percentile(values, p) {
  if (values.length === 0) return NaN;
  const s = [...values].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))];
}

/** The problems of a state snapshot against docs/openapi.json's StateSnapshot; [] when it is one. */
export const snapshotProblems = (s) => schemaProblems(componentSchema('StateSnapshot'), s);

/** `g2u serve --uav sim` fed by a `g2u glove-sim` (still hand), once frames arrive: {serve, glove}. */
export async function startConsoleWithGlove(serveArgs = ['--uav', 'sim'], scenario = 'still') {
  const serve = await startServe(serveArgs);
  const glove = await startGloveSim(serve.glovePort, { scenario });
  await waitFor('glove frames', async () => (await serve.state()).glove.frames > 50);
  return { serve, glove };
}

/** Stops both; returns the console's exit result (0 expected after SIGTERM). */
export async function stopConsoleWithGlove(serve, glove) {
  await glove?.stop();
  return serve?.stop('SIGTERM');
}
