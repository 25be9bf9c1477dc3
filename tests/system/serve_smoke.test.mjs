// Smoke test of the system-test harness: a real g2u serve answers /api/info and refuses unknown routes.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { startServe } from './lib.mjs';

test('serve starts on ephemeral ports and answers /api/info', async () => {
  const serve = await startServe(['--no-record']);
  try {
    const info = await serve.get('/api/info');
    assert.equal(info.status, 200);
    assert.equal(info.json.http_port, serve.httpPort);
    assert.equal(info.json.ws_url, `ws://127.0.0.1:${serve.wsPort}/ws`);
    assert.equal(info.json.uav.link, 'sim');
    const missing = await serve.get('/api/nope');
    assert.equal(missing.status, 404);
    assert.equal(missing.json.error.code, 'not_found');
  } finally {
    const { code } = await serve.stop('SIGTERM');
    assert.equal(code, 0, serve.output());
  }
});
