// Helpers for the fault matrix (fault_matrix*.test.mjs): a simulated flight with a streaming glove,
// the session's recorded commands, and g2u serve started inside another command (unshare).
import { spawn } from 'node:child_process';
import { G2U, startGloveSim, tempDir, waitFor, writeScript } from './lib.mjs';
import { timeline } from './mavlink_lib.mjs';
import { checkHttpAnswer } from './api_contract.mjs';

export const hasAlarm = (st, code) => st.alarms.some((a) => a.code === code);

/** Reset pose, arm, take off (simulator link): resolves with the state once hovering under glove control. */
export async function flySim(serve, altM = 1.5) {
  await waitFor('a fresh glove', async () => {
    const st = await serve.state();
    return st.glove.connected && !st.glove.stale && st.glove.frames > 50;
  }, 10000);
  const reset = await serve.post('/api/pose/reset');
  if (reset.status >= 300) throw new Error(`reset pose: ${reset.status} ${reset.text}`);
  await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set, 5000);
  const arm = await serve.post('/api/uav/arm');
  if (arm.status >= 300) throw new Error(`arm: ${arm.status} ${arm.text}`);
  await waitFor('armed', async () => (await serve.state()).uav.armed, 5000);
  const takeoff = await serve.post('/api/uav/takeoff', { alt_m: altM });
  if (takeoff.status >= 300) throw new Error(`takeoff: ${takeoff.status} ${takeoff.text}`);
  return waitFor('hovering under glove control', async () => {
    const st = await serve.state();
    return st.uav.landed === 'in_air' && st.uav.flight_phase === 'flying' && st.command.motion_enabled ? st : null;
  }, 15000);
}

/** A glove-sim playing a [t_s, pitch_deg, roll_deg, fingers] timeline (no gyro bias), forever. */
export function startScriptedGlove(glovePort, name, frames, extra = [], { loop = false } = {}) {
  const dir = tempDir();
  return startGloveSim(glovePort, { script: writeScript(dir, name, timeline(frames, { loop })), extra: ['--duration', '0', ...extra] });
}

/** The recorded commands of a session, [{t_us, forward, right, down, yaw}], via the CSV export. */
export async function recordedCommands(serve, sessionId) {
  const text = (await serve.get(`/api/sessions/${sessionId}/export.csv?stream=commands`)).text.trim();
  const [head, ...rows] = text.split('\n');
  const cols = head.split(',');
  const at = (r, name) => Number(r[cols.indexOf(name)]);
  return rows.map((l) => l.split(',')).map((r) => ({
    t_s: at(r, 't_s'), t_us: at(r, 't_us'), forward: at(r, 'forward_m_s'), right: at(r, 'right_m_s'),
    down: at(r, 'down_m_s'), yaw: at(r, 'yaw_rate_deg_s'),
  }));
}

/**
 * `g2u serve --uav sim` on ephemeral ports run as `WRAPPER... sh -c 'PREFIX && exec g2u serve ...'`
 * (e.g. ['unshare', '-m'] and a mount), for a console on a tiny filesystem. Resolves to
 * {proc, exited, lines(), output(), glovePort, wsPort, get(), post(), state(), stop()}.
 */
export function startServeWrapped(wrapper, prefix, dataDir, extraArgs = []) {
  const quoted = (s) => `'${String(s).replace(/'/g, `'\\''`)}'`;
  const serveArgs = ['serve', '--http', '127.0.0.1:0', '--glove', 'udp://127.0.0.1:0', '--data-dir', dataDir, ...extraArgs];
  const inner = `${prefix} && exec ${[G2U, ...serveArgs].map(quoted).join(' ')}`;
  const proc = spawn(wrapper[0], [...wrapper.slice(1), 'sh', '-c', inner], { stdio: ['ignore', 'pipe', 'pipe'] });
  process.on('exit', () => { try { proc.kill('SIGKILL'); } catch { /* gone */ } });
  const out = [];
  let buffer = '';
  const exited = new Promise((resolve) => proc.on('exit', (code, signal) => resolve({ code, signal })));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`wrapped serve not ready:\n${out.join('\n')}`)), 15000);
    proc.stderr.on('data', (d) => out.push(...d.toString().split('\n').filter(Boolean).map((l) => `[stderr] ${l}`)));
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`wrapped serve exited (${code}):\n${out.join('\n')}`)); });
    proc.stdout.on('data', (d) => {
      buffer += d.toString();
      let i;
      while ((i = buffer.indexOf('\n')) >= 0) {
        const line = buffer.slice(0, i);
        buffer = buffer.slice(i + 1);
        out.push(line);
        const m = line.match(/^g2u serve: listening http=http:\/\/[^:]+:(\d+) ws=(\d+) glove=udp:\/\/[^:]+:(\d+)/);
        if (!m) continue;
        clearTimeout(timer);
        const base = `http://127.0.0.1:${m[1]}`;
        const request = async (method, route, body) => {
          const res = await fetch(base + route, { method, body: method === 'GET' ? undefined : JSON.stringify(body ?? {}),
            headers: method === 'GET' ? {} : { 'Content-Type': 'application/json' } });
          const text = await res.text();
          checkHttpAnswer({ method, url: route, status: res.status, contentType: res.headers.get('content-type'), text });
          let json = null;
          try { json = JSON.parse(text); } catch { /* not JSON */ }
          return { status: res.status, json, text };
        };
        resolve({
          proc, exited, lines: () => out.slice(), output: () => out.join('\n'),
          wsPort: Number(m[2]), glovePort: Number(m[3]),
          get: (r) => request('GET', r), post: (r, b) => request('POST', r, b),
          state: async () => (await request('GET', '/api/state')).json,
          async stop(signal = 'SIGTERM') {
            if (proc.exitCode !== null || proc.signalCode !== null) return exited;
            proc.kill(signal);
            const t = setTimeout(() => proc.kill('SIGKILL'), 5000);
            const r = await exited;
            clearTimeout(t);
            return r;
          },
        });
      }
    });
  });
}

/** Runs a command to its end: {code, stdout, stderr}. */
export function run(cmd, args) {
  return new Promise((resolve) => {
    const p = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    p.stdout.on('data', (d) => { stdout += d; });
    p.stderr.on('data', (d) => { stderr += d; });
    p.on('error', (e) => resolve({ code: -1, stdout, stderr: String(e) }));
    p.on('exit', (code) => resolve({ code, stdout, stderr }));
  });
}
