// Every route of docs/openapi.json and its error paths, against a real g2u serve fed by g2u glove-sim.
// lib.mjs checks every answer against the document; the last test fails when an operation of the
// document was never called here.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import {
  allOperations, calledOperations, openapiText, rawHttp, rawSocketRequest, snapshotProblems, startConsoleWithGlove,
  startServe, stopConsoleWithGlove, waitFor, wsHandshake,
} from './lib.mjs';

let serve;
let glove;

before(async () => ({ serve, glove } = await startConsoleWithGlove()));

after(async () => {
  const r = await stopConsoleWithGlove(serve, glove);
  assert.equal(r?.code, 0, serve?.output());
});

/** Asserts an error response: status, error.code and (when given) error.field. */
function assertError(res, status, code, field) {
  assert.equal(res.status, status, res.text);
  assert.equal(res.json?.error?.code, code, res.text);
  assert.equal(typeof res.json.error.message, 'string');
  assert.ok(res.json.error.message.length > 0);
  if (field !== undefined) assert.equal(res.json.error.field, field, res.text);
}

test('GET /api/world: the simulator\'s world, read at start', async () => {
  const r = await serve.get('/api/world');
  assert.equal(r.status, 200, r.text);
  assert.equal(typeof r.json.name, 'string');
  assert.ok(Array.isArray(r.json.obstacles));
  assert.equal(r.json.bounds_ned_m.min.length, 3);
});

test('GET /api/info: version, ports, ws url, glove and uav summary', async () => {
  const r = await serve.get('/api/info');
  assert.equal(r.status, 200);
  assert.match(r.headers.get('content-type'), /application\/json/);
  assert.equal(r.json.name, 'g2u');
  assert.match(r.json.version, /^\d+\.\d+/);
  assert.equal(r.json.http_port, serve.httpPort);
  assert.equal(r.json.ws_port, serve.wsPort);
  assert.equal(r.json.glove_port, serve.glovePort);
  assert.equal(r.json.ws_url, `ws://127.0.0.1:${serve.wsPort}/ws`);
  assert.equal(r.json.token_required, false);
  assert.equal(r.json.glove.id, 'G2U-SIM');
  assert.ok(r.json.glove.frames > 0);
  assert.equal(r.json.uav.link, 'sim');
  assert.equal(r.json.recording.enabled, true);
});

test('GET /api/state: every documented key present with its type', async () => {
  const r = await serve.get('/api/state');
  assert.equal(r.status, 200);
  assert.deepEqual(snapshotProblems(r.json), []);
  assert.equal(r.json.type, 'state');
  assert.equal(r.json.glove.connected, true);
  assert.equal(r.json.hand.q.length, 4);
  assert.equal(r.json.uav.pos_ned_m.length, 3);
  assert.deepEqual(r.json.haptic.speed_thresholds_m_s, [1.5, 2.5, 3.5]);
  assert.equal(r.json.uav.link, 'sim');
  // Every request counts, this one included (the tests before it made several).
  const again = await serve.get('/api/state');
  assert.ok(r.json.health.http_requests >= 2, `http_requests ${r.json.health.http_requests}`);
  assert.ok(again.json.health.http_requests > r.json.health.http_requests);
});

test('POST /api/uav/takeoff: bad bodies and no reference pose are refused', async () => {
  assert.equal((await serve.state()).hand.reference_set, false);
  assertError(await serve.post('/api/uav/takeoff', { alt_m: 'high' }), 400, 'wrong_type', 'alt_m');
  assertError(await serve.post('/api/uav/takeoff', { alt_m: 100 }), 400, 'out_of_range', 'alt_m');
  assertError(await serve.post('/api/uav/takeoff', { alt_m: 0.1 }), 400, 'out_of_range', 'alt_m');
  assertError(await serve.post('/api/uav/takeoff', '{"alt_m": 2'), 400, 'malformed_json');
  assertError(await serve.post('/api/uav/takeoff', '[2]'), 400, 'wrong_type');
  const refused = await serve.post('/api/uav/takeoff', { alt_m: 2 });
  assertError(refused, 409, 'takeoff_refused');
  assert.match(refused.json.error.message, /reference/i);
  const s = await serve.state();
  assert.equal(s.uav.landed, 'on_ground');
  assert.ok(Math.abs(s.uav.altitude_m) < 1e-9, String(s.uav.altitude_m));
});

test('POST /api/pose/reset, arm, takeoff, hold, gripper close/open, land, disarm', async () => {
  const reset = await serve.post('/api/pose/reset');
  assert.equal(reset.status, 202, reset.text);
  await waitFor('reference pose set', async () => (await serve.state()).hand.reference_set);

  const arm = await serve.post('/api/uav/arm');
  assert.equal(arm.status, 200, arm.text);
  assert.deepEqual(arm.json, { action: 'arm', status: 'accepted', result: 'accepted', message: 'arm accepted' });
  await waitFor('armed', async () => (await serve.state()).uav.armed);

  const takeoff = await serve.post('/api/uav/takeoff', { alt_m: 2 });
  assert.equal(takeoff.status, 200, takeoff.text);
  await waitFor('in the air near 2 m', async () => {
    const s = await serve.state();
    return s.uav.landed === 'in_air' && s.uav.altitude_m > 1.5 && s;
  }, 15000);
  const again = await serve.post('/api/uav/takeoff', { alt_m: 2 });
  assertError(again, 409, 'takeoff_refused');
  assert.match(again.json.error.message, /already flying/);

  assert.equal((await serve.post('/api/uav/hold')).status, 200);
  assert.equal((await serve.post('/api/uav/gripper/close')).status, 200);
  await waitFor('gripper closed', async () => (await serve.state()).uav.gripper_closed === true);
  assert.equal((await serve.post('/api/uav/gripper/open')).status, 200);
  await waitFor('gripper open', async () => (await serve.state()).uav.gripper_closed === false);

  assert.equal((await serve.post('/api/uav/land')).status, 200);
  await waitFor('landed', async () => (await serve.state()).uav.landed === 'on_ground', 15000);
  assert.equal((await serve.post('/api/uav/disarm')).status, 200);
  await waitFor('disarmed', async () => (await serve.state()).uav.armed === false);
});

test('GET/PUT /api/config: a valid change is applied and visible; bad ones are 422 with error.field', async () => {
  const before = await serve.get('/api/config');
  assert.equal(before.status, 200);
  assert.equal(before.json.mapping.max_speed_m_s, 4);
  assert.deepEqual(before.json.haptics.speed_thresholds_m_s, [1.5, 2.5, 3.5]);
  assert.equal(before.json.safety.stale_after_ms, 250);

  const put = await serve.put('/api/config', { mapping: { max_speed_m_s: 3 }, haptics: { speed_thresholds_m_s: [1, 2, 3] } });
  assert.equal(put.status, 200, put.text);
  assert.equal(put.json.mapping.max_speed_m_s, 3);
  assert.equal(put.json.safety.stale_after_ms, 250, 'a partial PUT keeps the other settings');
  const get = await serve.get('/api/config');
  assert.equal(get.json.mapping.max_speed_m_s, 3);
  assert.deepEqual(get.json.haptics.speed_thresholds_m_s, [1, 2, 3]);
  await waitFor('thresholds in the snapshot', async () =>
    JSON.stringify((await serve.state()).haptic.speed_thresholds_m_s) === '[1,2,3]');

  const cases = [
    [{ mapping: { bogus: 1 } }, 'mapping.bogus'],
    [{ nonsense: true }, 'nonsense'],
    [{ mapping: { max_speed_m_s: 'fast' } }, 'mapping.max_speed_m_s'],
    [{ wrist: { use_mag: 1 } }, 'wrist.use_mag'],
    [{ session: { end_silence_ms: 2500.5 } }, 'session.end_silence_ms'],
    [{ mapping: { max_speed_m_s: 100 } }, 'mapping.max_speed_m_s'],
    [{ safety: { stale_after_ms: -1 } }, 'safety.stale_after_ms'],
    [{ safety: { stale_action: 'panic' } }, 'safety.stale_action'],
    [{ haptics: { speed_thresholds_m_s: [1, 2] } }, 'haptics.speed_thresholds_m_s'],
    [{ haptics: { speed_thresholds_m_s: [3, 2, 4] } }, 'haptics.speed_thresholds_m_s'],
    [{ mapping: { forward: { deadzone_deg: 20, full_scale_deg: 10 } } }, 'mapping.forward.full_scale_deg'],
    [{ limits: { min_alt_m: 20, max_alt_m: 10 } }, 'limits.min_alt_m'],
  ];
  for (const [body, field] of cases) {
    const r = await serve.put('/api/config', body);
    assertError(r, 422, 'invalid_field', field);
    assert.ok(Array.isArray(r.json.error.errors) && r.json.error.errors.length >= 1, r.text);
  }
  // A bad PUT changes nothing, not even its valid parts.
  assertError(await serve.put('/api/config', { mapping: { max_speed_m_s: 2, bogus: 1 } }), 422, 'invalid_field', 'mapping.bogus');
  assert.equal((await serve.get('/api/config')).json.mapping.max_speed_m_s, 3);

  assertError(await serve.put('/api/config', '{"mapping": '), 400, 'malformed_json');
  assertError(await serve.put('/api/config', '[1, 2]'), 400, 'wrong_type');
  const restore = await serve.put('/api/config', before.json);
  assert.equal(restore.status, 200, restore.text);
  assert.deepEqual(restore.json, before.json);
});

test('calibration: GET, unknown step 404, save incomplete 409, start 202, second start while running 409', async () => {
  const cal = await serve.get('/api/calibration');
  assert.equal(cal.status, 200);
  assert.equal(cal.json.complete, false);
  const ids = cal.json.steps.map((s) => s.id);
  assert.ok(ids.includes('gyro_bias'), ids.join());
  for (const s of cal.json.steps) {
    assert.match(s.status, /^(pending|running|done|refused)$/);
    assert.equal(typeof s.title, 'string');
    assert.equal(typeof s.progress, 'number');
  }
  assertError(await serve.post('/api/calibration/no_such_step/start'), 404, 'unknown_step', 'step');
  assertError(await serve.post('/api/calibration/save'), 409, 'calibration_incomplete');
  const start = await serve.post('/api/calibration/gyro_bias/start');
  assert.equal(start.status, 202, start.text);
  const running = (await serve.get('/api/calibration')).json.steps.find((s) => s.id === 'gyro_bias');
  assert.equal(running.status, 'running');
  assertError(await serve.post(`/api/calibration/${ids.find((i) => i !== 'gyro_bias')}/start`), 409, 'step_running');
  assertError(await serve.post('/api/calibration/save'), 409, 'calibration_incomplete');
});

test('sessions: list, detail, series and its bad queries, export.csv, notes, delete, stop, start', async () => {
  const id = (await serve.state()).session_id;
  assert.ok(Number.isInteger(id) && id > 0, `session_id ${id}`);
  const list = await serve.get('/api/sessions');
  assert.equal(list.status, 200);
  assert.ok(Array.isArray(list.json), list.text.slice(0, 200));
  const live = list.json.find((s) => s.id === id);
  assert.ok(live, list.text.slice(0, 300));
  for (const k of ['started_ms', 'ended_ms', 'duration_s', 'glove_id', 'uav_link', 'distance_m', 'max_speed_m_s',
    'haptic_warnings', 'gestures', 'frames_lost', 'interrupted', 'live', 'notes']) {
    assert.ok(k in live, `summary key ${k}`);
  }
  assert.equal(live.live, true);
  assert.equal(live.ended_ms, null);
  assert.equal(live.glove_id, 'G2U-SIM');

  const detail = await serve.get(`/api/sessions/${id}`);
  assert.equal(detail.status, 200);
  assert.ok(detail.json.series_names.includes('hand.tilt_forward_deg'), detail.json.series_names.join());
  assert.ok(Array.isArray(detail.json.events));
  assert.ok(detail.json.events.some((e) => e.kind === 'uav'), 'the flight above left uav events');
  assert.ok(detail.json.events.every((e) => typeof e.t_s === 'number'));

  const names = 'hand.tilt_forward_deg,uav.ground_speed_m_s,cmd.forward_m_s';
  const full = await serve.get(`/api/sessions/${id}/series?names=${names}`);
  assert.equal(full.status, 200, full.text.slice(0, 300));
  assert.ok(full.json.t_s.length > 100);
  for (const n of names.split(',')) assert.equal(full.json.series[n].length, full.json.t_s.length, n);
  for (let i = 1; i < full.json.t_s.length; ++i) assert.ok(full.json.t_s[i] >= full.json.t_s[i - 1], `t_s[${i}]`);
  const down = await serve.get(`/api/sessions/${id}/series?names=${names}&max_points=10`);
  assert.equal(down.status, 200);
  assert.equal(down.json.downsampled, true);
  assert.ok(down.json.t_s.length <= 20 && down.json.t_s.length >= 2, `${down.json.t_s.length} rows`);
  const alt = (r) => Math.max(...r.json.series['uav.ground_speed_m_s'].filter((v) => v !== null));
  assert.equal(alt(down), alt(full), 'downsampling keeps the maximum');
  const window = await serve.get(`/api/sessions/${id}/series?names=${names}&from=1&to=2`);
  assert.equal(window.status, 200);
  assert.ok(window.json.t_s.length > 0);
  assert.ok(window.json.t_s.every((t) => t >= 1 - 1e-9 && t <= 2 + 1e-9), `${window.json.t_s[0]}..${window.json.t_s.at(-1)}`);

  assertError(await serve.get(`/api/sessions/${id}/series`), 400, 'missing_field', 'names');
  assertError(await serve.get(`/api/sessions/${id}/series?names=no.such_series`), 400, 'unknown_series', 'names');
  assertError(await serve.get(`/api/sessions/${id}/series?names=${names}&max_points=1`), 400, 'out_of_range', 'max_points');
  assertError(await serve.get(`/api/sessions/${id}/series?names=${names}&max_points=lots`), 400, 'bad_query');
  assertError(await serve.get(`/api/sessions/${id}/series?names=${names}&from=soon`), 400, 'bad_query');
  assertError(await serve.get(`/api/sessions/99999/series?names=${names}`), 404, 'not_found', 'id');
  assertError(await serve.get('/api/sessions/99999'), 404, 'not_found', 'id');
  assertError(await serve.get('/api/sessions/0'), 400, 'bad_id', 'id');
  assertError(await serve.get('/api/sessions/abc'), 404, 'not_found');

  const csv = await serve.get(`/api/sessions/${id}/export.csv`);
  assert.equal(csv.status, 200);
  assert.match(csv.headers.get('content-type'), /text\/csv/);
  const rows = csv.text.trim().split('\n');
  assert.ok(rows.length > 10, `${rows.length} CSV rows`);
  assert.match(rows[0], /^[a-z_]+(,[a-z_.0-9]+)+$/i, rows[0]);
  assertError(await serve.get('/api/sessions/99999/export.csv'), 404, 'not_found');

  const notes = await serve.put(`/api/sessions/${id}`, { notes: 'system test flight' });
  assert.equal(notes.status, 200, notes.text);
  assert.equal(notes.json.notes, 'system test flight');
  assert.equal((await serve.get(`/api/sessions/${id}`)).json.notes, 'system test flight');
  assertError(await serve.put(`/api/sessions/${id}`, { notes: 7 }), 400, 'wrong_type', 'notes');
  assertError(await serve.put(`/api/sessions/${id}`, '{"notes":'), 400, 'malformed_json');
  assertError(await serve.put('/api/sessions/99999', { notes: 'x' }), 404, 'not_found');

  assertError(await serve.del(`/api/sessions/${id}`), 409, 'session_running');
  const stop = await serve.post(`/api/sessions/${id}/stop`);
  assert.equal(stop.status, 200, stop.text);
  assertError(await serve.post(`/api/sessions/${id}/stop`), 409, 'not_running');
  // The end is written by the recorder's thread (batches every 200 ms): closed within a second.
  const stopped = await waitFor('the stopped session closed', async () => {
    const d = (await serve.get(`/api/sessions/${id}`)).json;
    return d.live === false && d;
  }, 1000);
  assert.equal(typeof stopped.ended_ms, 'number');
  assert.equal((await serve.state()).session_id, null, 'the glove stream does not reopen a session at once');

  const del = await serve.del(`/api/sessions/${id}`);
  assert.equal(del.status, 200, del.text);
  assertError(await serve.get(`/api/sessions/${id}`), 404, 'not_found');
  assertError(await serve.del(`/api/sessions/${id}`), 404, 'not_found');
  assert.ok(!(await serve.get('/api/sessions')).json.some((s) => s.id === id));

  const started = await serve.post('/api/sessions/start');
  assert.equal(started.status, 201, started.text);
  const next = started.json.session_id;
  assert.ok(next > id);
  assert.equal((await serve.state()).session_id, next);
  assertError(await serve.post('/api/sessions/start'), 409, 'session_running');
  assert.equal((await serve.post(`/api/sessions/${next}/stop`)).status, 200);
});

test('unknown route 404, wrong method 405, huge body 413, POST without a length 400', async () => {
  assertError(await serve.get('/api/nope'), 404, 'not_found');
  assertError(await serve.post('/api/uav/fly-to-the-moon'), 404, 'not_found');
  assertError(await serve.del('/api/info'), 405, 'method_not_allowed');
  assertError(await serve.get('/api/pose/reset'), 405, 'method_not_allowed');
  assertError(await serve.request('PATCH', '/api/config', {}), 405, 'method_not_allowed');
  assertError(await serve.post('/api/state'), 405, 'method_not_allowed');
  const huge = JSON.stringify({ notes: 'x'.repeat(2 * 1024 * 1024) });
  assertError(await serve.put('/api/config', huge), 413, 'body_too_large');
  assert.equal((await serve.get('/api/info')).status, 200, 'still serving after the huge body');

  // A raw POST with neither Content-Length nor a body: cpp-httplib waits for it, then says why.
  const raw = await rawSocketRequest(serve.httpPort,
    `POST /api/pose/reset HTTP/1.1\r\nHost: 127.0.0.1:${serve.httpPort}\r\nConnection: close\r\n\r\n`);
  assertError(raw, 400, 'length_required');
});

test('the dashboard, its files, this API\'s document, and plain HTTP on the WebSocket port', async () => {
  const page = await serve.get('/');
  assert.equal(page.status, 200);
  assert.match(page.headers.get('content-type'), /^text\/html/);
  assert.equal(page.headers.get('cache-control'), 'no-cache');
  const script = page.text.match(/src="(\/assets\/[^"]+\.js)"/)?.[1];
  assert.ok(script, page.text.slice(0, 400));
  const js = await serve.get(script);
  assert.equal(js.status, 200);
  assert.match(js.headers.get('content-type'), /^text\/javascript/);
  assertError(await serve.get('/assets/no-such-file.js'), 404, 'not_found');
  assert.equal((await serve.get('/index.html')).text, page.text);
  assert.equal((await serve.get('/live')).text, page.text, 'a path without an extension is the page');
  assertError(await serve.get('/no-such-file.png'), 404, 'not_found');

  // The document the binary was built with is docs/openapi.json, byte for byte.
  const doc = await serve.get('/api/openapi.json');
  assert.equal(doc.status, 200);
  assert.match(doc.headers.get('content-type'), /application\/json/);
  assert.ok(doc.text === openapiText, 'GET /api/openapi.json differs from docs/openapi.json (rebuild g2u?)');
  assertError(await serve.post('/api/openapi.json'), 405, 'method_not_allowed');

  assertError(await rawHttp(serve.wsPort, { path: '/ws' }), 426, 'upgrade_required');
  assert.equal(await wsHandshake(serve.wsPort), 'open');
  assert.equal(await wsHandshake(serve.wsPort, '/ws', { Origin: 'http://evil.example' }), 403);
});

test('Origin and Host rules', async () => {
  const port = serve.httpPort;
  const post = (headers) => rawHttp(port, { method: 'POST', path: '/api/pose/reset', headers: { 'Content-Length': '0', ...headers } });
  assertError(await post({ Origin: 'http://evil.example' }), 403, 'bad_origin');
  assertError(await post({ Origin: `http://127.0.0.1:${port + 1}` }), 403, 'bad_origin');
  assertError(await post({ Origin: 'null' }), 403, 'bad_origin');
  assert.equal((await post({ Origin: `http://127.0.0.1:${port}` })).status, 202);
  assert.equal((await post({ Origin: `http://localhost:${port}`, Host: `localhost:${port}` })).status, 202);
  assert.equal((await post({})).status, 202, 'no Origin (scripts, curl): served');
  const put = await rawHttp(port, { method: 'PUT', path: '/api/config', headers: { Origin: 'http://evil.example', 'Content-Type': 'application/json' }, body: '{"mapping":{"max_speed_m_s":1}}' });
  assertError(put, 403, 'bad_origin');
  assert.equal((await serve.get('/api/config')).json.mapping.max_speed_m_s, 4, 'the refused PUT changed nothing');
  const read = await rawHttp(port, { path: '/api/info', headers: { Origin: 'http://evil.example' } });
  assert.equal(read.status, 200, 'reads are not state-changing');
  // DNS rebinding: a foreign name pointing at 127.0.0.1 is refused on every request.
  assertError(await rawHttp(port, { path: '/api/state', headers: { Host: 'evil.example' } }), 403, 'bad_host');
  assertError(await rawHttp(port, { path: '/api/info', headers: { Host: `evil.example:${port}` } }), 403, 'bad_host');
  assertError(await post({ Host: `evil.example:${port}`, Origin: `http://evil.example:${port}` }), 403, 'bad_host');
  // The WebSocket follows the same policy: a rebound Host name is refused there too.
  assert.equal(await wsHandshake(serve.wsPort, '/ws', { Host: `evil.example:${serve.wsPort}` }), 403);
  assert.equal(await wsHandshake(serve.wsPort, '/ws', { Origin: `http://localhost:${port}` }), 403, 'Origin host is not the Host');
});

test('off loopback a token is required on every API and WebSocket request', async () => {
  // A token with characters that URL-encoding changes: both servers decode it the same way.
  const token = 'sek+rit/42=';
  const enc = encodeURIComponent(token);
  const s = await startServe(['--no-record', '--token', token], { httpHost: '0.0.0.0' });
  try {
    assertError(await s.get('/api/info'), 401, 'unauthorized');
    assertError(await s.post('/api/pose/reset'), 401, 'unauthorized');
    assertError(await s.get('/api/info', { Authorization: 'Bearer wrong' }), 401, 'unauthorized');
    assertError(await s.get('/api/info?token=wrong'), 401, 'unauthorized');
    const bearer = await s.get('/api/info', { Authorization: `Bearer ${token}` });
    assert.equal(bearer.status, 200, bearer.text);
    assert.equal(bearer.json.token_required, true);
    assert.equal((await s.get(`/api/state?token=${enc}`)).status, 200);
    assert.equal((await s.post('/api/pose/reset', undefined, { Authorization: `Bearer ${token}` })).status, 202);
    assert.equal(await wsHandshake(s.wsPort), 401);
    assert.equal(await wsHandshake(s.wsPort, '/ws?token=wrong'), 401);
    assert.equal(await wsHandshake(s.wsPort, `/ws?token=${enc}`), 'open', 'the WebSocket URL-decodes the token');
    assert.equal(await wsHandshake(s.wsPort, `/ws?token=${token}`), 401, "undecoded, '+' is a space");
    assert.equal((await s.get(`/api/state?token=${token}`)).status, 401, 'so is it for HTTP');
    assert.equal(await wsHandshake(s.wsPort, '/ws', { Authorization: `Bearer ${token}` }), 'open');
    assert.equal(await wsHandshake(s.wsPort, `/ws?token=${enc}`, { Origin: 'http://evil.example:' + s.httpPort }), 403);
    assertError(await s.get('/api/openapi.json'), 401, 'unauthorized');
    assert.equal((await s.get('/')).status, 200, 'the page itself needs no token');
    assert.equal((await s.get(`/api/openapi.json?token=${enc}`)).text, openapiText);
  } finally {
    assert.equal((await s.stop()).code, 0, s.output());
  }
  // Without --token a token is generated and printed.
  const g = await startServe(['--no-record'], { httpHost: '0.0.0.0' });
  try {
    const line = g.lines().find((l) => /API token/.test(l));
    assert.ok(line, g.output());
    const token = line.match(/API token ([0-9a-f]{16,})/)[1];
    assertError(await g.get('/api/info'), 401, 'unauthorized');
    assert.equal((await g.get('/api/info', { Authorization: `Bearer ${token}` })).status, 200);
  } finally {
    assert.equal((await g.stop()).code, 0, g.output());
  }
});

test('every operation of docs/openapi.json was called by the tests above', () => {
  const missing = allOperations().filter((op) => !calledOperations.has(op));
  assert.deepEqual(missing, [], `never called: ${missing.join(', ')}`);
});
