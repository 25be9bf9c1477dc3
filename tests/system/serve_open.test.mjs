// g2u serve's startup lines and --open (issue 15): the dashboard URL it prints (with the token when
// there is one) answers; off loopback it names the addresses a tablet on the same network uses;
// --open hands the URL to xdg-open (here a stand-in on PATH that writes down what it was given),
// and a missing xdg-open is said, not fatal.
import assert from 'node:assert/strict';
import { chmodSync, existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { start, tempDir, waitFor } from './lib.mjs';

const READY = /^g2u serve: listening http=http:\/\/[^ ]+:(\d+) ws=(\d+)/;

async function serveWith(args, env) {
  const dataDir = tempDir();
  const h = await start(['serve', '--glove', 'udp://127.0.0.1:0', '--no-record', '--data-dir', dataDir, ...args],
    { ready: READY, env });
  const line = async (re) => waitFor(`a line ${re}`, async () => h.lines().map((l) => l.match(re)).find(Boolean), 3000);
  return { h, line };
}

test('--open gives the dashboard URL to xdg-open; the URL answers', async () => {
  const bin = tempDir();
  const log = path.join(bin, 'opened.txt');
  writeFileSync(path.join(bin, 'xdg-open'), `#!/bin/sh\nprintf '%s\\n' "$1" > '${log}'\n`);
  chmodSync(path.join(bin, 'xdg-open'), 0o755);
  const { h, line } = await serveWith(['--http', '127.0.0.1:0', '--open'], { PATH: `${bin}:${process.env.PATH}` });
  try {
    const [, url] = await line(/^g2u serve: dashboard (\S+)$/);
    assert.match(url, /^http:\/\/127\.0\.0\.1:\d+\/$/);
    const opened = await waitFor('xdg-open called', async () => existsSync(log) && readFileSync(log, 'utf8').trim(), 3000);
    assert.equal(opened, url);
    const page = await fetch(url);
    assert.equal(page.status, 200);
    assert.match(await page.text(), /<html/i);
    assert.ok(!h.lines().some((l) => /on this network/.test(l)), 'no network address on loopback');
  } finally {
    await h.stop();
  }
});

test('off loopback: the URL carries the token, and each network address answers with it', async () => {
  const { h, line } = await serveWith(['--http', '0.0.0.0:0'], {});
  try {
    const [, url] = await line(/^g2u serve: dashboard (\S+)$/);
    const m = url.match(/^http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]{32,})$/);
    assert.ok(m, url);
    const info = await fetch(`http://127.0.0.1:${m[1]}/api/info?token=${m[2]}`);
    assert.equal(info.status, 200);
    const lan = h.lines().map((l) => l.match(/^g2u serve: on this network: (\S+)$/)).filter(Boolean).map((x) => x[1]);
    for (const u of lan) {
      assert.match(u, new RegExp(`^http://\\d+\\.\\d+\\.\\d+\\.\\d+:${m[1]}/\\?token=${m[2]}$`));
      const r = await fetch(u.replace('/?', '/api/info?'));
      assert.equal(r.status, 200, u);
    }
  } finally {
    await h.stop();
  }
});

test('--open without xdg-open: said, and the console keeps serving', async () => {
  const empty = tempDir();
  const { h, line } = await serveWith(['--http', '127.0.0.1:0', '--open'], { PATH: empty });
  try {
    const [, why] = await line(/^g2u serve: --open: (.+)$/);
    assert.match(why, /xdg-open is not installed \(Debian: xdg-utils\): open http:\/\/127\.0\.0\.1:\d+\/ yourself/);
    const [, url] = await line(/^g2u serve: dashboard (\S+)$/);
    assert.equal((await fetch(url)).status, 200);
  } finally {
    await h.stop();
  }
});
