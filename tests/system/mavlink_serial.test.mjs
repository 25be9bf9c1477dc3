// The MAVLink serial link with real processes: a socat pty pair is the cable, `g2u serve --uav
// mavlink:serial://DIR/console:57600` the ground station on one end and `g2u drone-sim --mavlink
// serial://DIR/vehicle:57600` the autopilot on the other.
// - the link comes up, telemetry flows, arm is accepted, takeoff and OFFBOARD work over it;
// - socat killed (the cable unplugged): the console reports the link lost at once (link_ok false,
//   alarm uav_link_lost, the device error in the link detail) and keeps running; socat restarted
//   with the same links and drone-sim restarted: the link comes back by itself;
// - unplugged again and only socat restarted: both ends reopen by themselves;
// - a bad baud rate or a missing device: a clear error naming the device and the rate, and the
//   exit code (serve 1; drone-sim 2 for a bad rate on its command line, 1 for a device).
// Skips, saying so, only when socat is not installed (scripts/setup installs it).
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { sleep, start, startGloveSim, startServe, tempDir, waitFor } from './lib.mjs';
import { armAndTakeoff, droneLines, waitConnected } from './mavlink_lib.mjs';

const SOCAT = spawnSync('socat', ['-V'], { stdio: 'ignore' }).error ? null : 'socat';
const NO_SOCAT = SOCAT ? false : 'socat is not installed (scripts/setup installs it): no pty pair for the serial link';

const hasAlarm = (st, code) => st.alarms.some((a) => a.code === code);

const socats = new Set();
process.on('exit', () => {
  for (const s of socats) {
    try { s.kill('SIGKILL'); } catch { /* gone */ }
  }
});

/**
 * `socat -d -d pty,raw,echo=0,link=DIR/console pty,raw,echo=0,link=DIR/vehicle`, resolved once both
 * links point at their ptys and the transfer loop runs: {proc, log(), kill(signal), exited}.
 */
async function startSocat(dir) {
  const links = ['console', 'vehicle'].map((n) => path.join(dir, n));
  const proc = spawn(SOCAT, ['-d', '-d', ...links.map((l) => `pty,raw,echo=0,link=${l}`)], { stdio: ['ignore', 'ignore', 'pipe'] });
  socats.add(proc);
  let log = '';
  proc.stderr.on('data', (d) => { log += d.toString(); });
  const exited = new Promise((r) => proc.on('exit', (code, signal) => { socats.delete(proc); r({ code, signal }); }));
  await waitFor('socat to create the pty pair', () => /starting data transfer loop/.test(log) &&
    links.every((l) => { try { return fs.realpathSync(l).startsWith('/dev/'); } catch { return false; } }), 5000);
  return { proc, exited, log: () => log, kill: async (signal = 'SIGKILL') => { proc.kill(signal); await exited; } };
}

/** `g2u drone-sim --mavlink serial://DEVICE:57600`, ready once its start line is printed. */
const startSerialDroneSim = (device, extra = []) =>
  start(['drone-sim', '--mavlink', `serial://${device}:57600`, ...extra], { ready: /^drone-sim: serial / });

const linkOf = async (serve) => {
  const st = await serve.state();
  return { st, link: st.health.uav_link };
};

test('mavlink over a serial pty pair: link, telemetry, arm, unplug and replug', { skip: NO_SOCAT, timeout: 180000 }, async () => {
  const dir = tempDir('g2u-serial-');
  const console_ = path.join(dir, 'console');
  const vehicle = path.join(dir, 'vehicle');
  let socat = await startSocat(dir);
  const serve = await startServe(['--uav', `mavlink:serial://${console_}:57600`]);
  let drone = null;
  let glove = null;
  let exit = null;
  try {
    // 1. Up: the console hears drone-sim over the pty, telemetry flows, the vehicle flies.
    drone = await startSerialDroneSim(vehicle);
    await waitConnected(serve, drone);
    const a = await linkOf(serve);
    assert.match(a.link.detail, new RegExp(`^PX4 sys 1, serial ${console_} 57600 baud`), a.link.detail);
    assert.equal(a.st.uav.mode, 'AUTO.LOITER');
    await sleep(1000);
    const b = await linkOf(serve);
    const rate = b.link.messages_in - a.link.messages_in;
    assert.ok(rate > 20, `telemetry flows over the serial link: ${rate} messages in 1 s`);
    assert.equal(b.link.errors_in, 0, 'no bad CRC on the pty');
    glove = await startGloveSim(serve.glovePort);
    const flying = await armAndTakeoff(serve, drone, 1.5);  // POST /api/uav/arm answers 200 once accepted
    assert.ok(droneLines(drone).includes('armed'));
    assert.ok(flying.uav.altitude_m > 1.0, `climbed over serial: ${flying.uav.altitude_m} m`);

    // 2. Unplugged: socat dies. The console closes the port and reports the link lost at once.
    await socat.kill('SIGKILL');
    const unplugged = Date.now();
    const lost = await waitFor('uav_link_lost after the unplug', async () => {
      const { st, link } = await linkOf(serve);
      return !st.uav.link_ok && hasAlarm(st, 'uav_link_lost') ? { st, link } : null;
    }, 5000);
    console.log(`unplug -> uav_link_lost in ${Date.now() - unplugged} ms; detail: ${lost.link.detail}`);
    assert.ok(Date.now() - unplugged < 2000, 'a closed port is a lost link without waiting for the heartbeat timeout');
    assert.match(lost.link.detail, new RegExp(`serial ${console_}: .+, reopening in [0-9.]+ s`), lost.link.detail);
    await waitFor('no motion without a link', async () => (await serve.state()).command.motion_enabled === false, 1000);
    await waitFor('the link-lost haptic cue', async () => (await serve.state()).haptic.level === 4, 2000);
    await waitFor('drone-sim to see its end go', () => droneLines(drone).some((l) => l.startsWith(`lost serial ${vehicle}: `)), 3000);
    // It keeps running and keeps retrying (the pty's link now dangles: no such file).
    await sleep(3000);
    const waiting = await linkOf(serve);
    assert.equal(serve.proc.exitCode, null, 'the console keeps running');
    assert.equal(waiting.st.uav.link_ok, false);
    assert.match(waiting.link.detail, /reopening in/, waiting.link.detail);

    // 3. Replugged: socat with the same links, a fresh drone-sim; the console reconnects by itself.
    await drone.stop('SIGTERM');
    socat = await startSocat(dir);
    const replugged = Date.now();
    drone = await startSerialDroneSim(vehicle);
    await waitFor('link_ok again after the replug', async () => {
      const st = await serve.state();
      return st.uav.link_ok && !hasAlarm(st, 'uav_link_lost');
    }, 10000);
    console.log(`replug -> link_ok in ${Date.now() - replugged} ms`);
    await waitConnected(serve, drone);
    const back = await linkOf(serve);
    assert.match(back.link.detail, new RegExp(`serial ${console_} 57600 baud.*device lost 1x`), back.link.detail);
    assert.equal(back.st.uav.armed, false, 'a fresh drone-sim boots disarmed');
    const arm = await serve.post('/api/uav/arm');
    assert.equal(arm.status, 200, `arm over the re-opened link: ${arm.status} ${arm.text}`);
    await waitFor('armed again', async () => (await serve.state()).uav.armed === true, 5000);

    // 4. Unplugged and replugged again, nothing restarted but socat: both ends reopen by themselves.
    await socat.kill('SIGKILL');
    await waitFor('lost again', async () => (await serve.state()).uav.link_ok === false, 5000);
    await sleep(1500);
    socat = await startSocat(dir);
    await waitFor('both ends back by themselves', async () => {
      const st = await serve.state();
      return st.uav.link_ok && !hasAlarm(st, 'uav_link_lost') && st.uav.armed;
    }, 12000);
    assert.ok(droneLines(drone).some((l) => l.startsWith(`reopened serial ${vehicle} 57600 baud`)), droneLines(drone).join('\n'));
    const disarm = await serve.post('/api/uav/disarm');
    assert.equal(disarm.status, 200, `disarm: ${disarm.status} ${disarm.text}`);
  } finally {
    if (glove) await glove.stop('SIGTERM');
    exit = await serve.stop('SIGTERM');
    if (drone) await drone.stop('SIGTERM');
    await socat.kill('SIGTERM');
  }
  assert.equal(exit.code, 0, `the console exits cleanly: ${JSON.stringify(exit)}\n${serve.output()}`);
});

test('serial link start errors: bad baud rate, missing device', { timeout: 60000 }, async () => {
  const dir = tempDir('g2u-serial-');
  const device = path.join(dir, 'ttyNONE');
  const serveWith = async (uav) => {
    const h = await start(['serve', '--http', '127.0.0.1:0', '--glove', 'udp://127.0.0.1:0', '--data-dir', dir, '--uav', uav]);
    return { ...(await h.exited), out: h.output() };
  };
  for (const baud of ['12345', '0']) {
    const r = await serveWith(`mavlink:serial://${device}:${baud}`);
    assert.equal(r.code, 1, r.out);
    assert.match(r.out, new RegExp(`g2u serve: .*serial ${device} at ${baud} baud: not a baud rate`), r.out);
  }
  const missing = await serveWith(`mavlink:serial://${device}:57600`);
  assert.equal(missing.code, 1, missing.out);
  assert.match(missing.out, new RegExp(`cannot open serial ${device} at 57600 baud: no such file or directory`), missing.out);
  const notTty = await serveWith('mavlink:serial:///dev/null:57600');
  assert.equal(notTty.code, 1, notTty.out);
  assert.match(notTty.out, /cannot open serial \/dev\/null at 57600 baud: .*not a serial device/, notTty.out);

  const droneWith = async (url) => {
    const h = await start(['drone-sim', '--mavlink', url]);
    return { ...(await h.exited), out: h.output() };
  };
  const badRate = await droneWith(`serial://${device}:12345`);
  assert.equal(badRate.code, 2, badRate.out);
  assert.match(badRate.out, new RegExp(`--mavlink: serial ${device} at 12345 baud: not a baud rate`), badRate.out);
  const noDevice = await droneWith(`serial://${device}:57600`);
  assert.equal(noDevice.code, 1, noDevice.out);
  assert.match(noDevice.out, new RegExp(`cannot open serial ${device} at 57600 baud`), noDevice.out);
});
