// ArduCopter SITL: a signed vehicle whose signing clock is far behind the console's, as one that
// was provisioned (or last saved its timestamp) long ago and has booted without a GPS fix or RTC:
// ArduPilot starts its timestamp at the stored one + 1 minute and only a GPS/RTC time or a newer
// signed frame received moves it forward. Provisions the key with initial_timestamp = now -
// BEHIND s (BRD_RTC_TYPES 0 keeps the GPS from correcting it), records the vehicle's timestamp
// against the clock, then runs `g2u serve --mavlink-key` (UDP listen) and reports whether the link
// comes up, with the signing counters. See docs/mavlink.md "Signing".
// Usage: node signing_clock.mjs --g2u BIN --ardupilot DIR [--behind-s 86400] [--rtc]   (--rtc: leave BRD_RTC_TYPES at its default)
import { spawn } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { MavlinkProbe, signingTime } from './mavlink_probe.mjs';

const args = process.argv.slice(2);
const opt = (n) => { const i = args.indexOf(n); return i >= 0 ? args[i + 1] : undefined; };
process.env.G2U_BINARY = opt('--g2u') ?? process.env.G2U_BINARY;
const { startServe, tempDir, sleep } = await import('../system/lib.mjs');
const dir = opt('--ardupilot');
const behindS = Number(opt('--behind-s') ?? 86400);
const log = (...a) => console.log('signing-clock:', ...a);

const work = tempDir('g2u-sitl-clock-');
const extra = path.join(work, 'extra.parm');
fs.writeFileSync(extra, args.includes('--rtc') ? '' : 'BRD_RTC_TYPES 0\n');
const out = fs.openSync(path.join(work, 'ardupilot.log'), 'w');
const sitl = spawn(path.join(dir, 'build/sitl/bin/arducopter'), ['--model', 'quad', '--speedup', '1', '-w', '--defaults',
  `${path.join(dir, 'Tools/autotest/default_params/copter.parm')},${extra}`, '--sim-address', '127.0.0.1',
  '--serial0', 'udpclient:127.0.0.1:14550', '--serial1', 'udpclient:127.0.0.1:14551', '--serial2', 'none'],
{ cwd: work, stdio: ['ignore', out, out] });
process.on('exit', () => { try { sitl.kill('SIGKILL'); } catch { /* gone */ } });
let code = 1;
const probe = await new MavlinkProbe(14550).open();
try {
  const key = crypto.randomBytes(32);
  const keyFile = path.join(work, 'mavlink.key');
  fs.writeFileSync(keyFile, `${key.toString('hex')}\n`, { mode: 0o600 });
  await probe.waitVehicle(120000);
  const p = await probe.setupSigning(key, 20000, signingTime() - behindS * 100000);
  log(`SETUP_SIGNING initial_timestamp = now - ${behindS} s (${args.includes('--rtc') ? 'BRD_RTC_TYPES default' : 'BRD_RTC_TYPES 0'}): ` +
    (p.signed ? `signing, the vehicle's timestamp ${p.aheadS.toFixed(1)} s from the clock` : 'the vehicle did not sign'));
  const offsetNow = () => {
    const f = probe.frames.filter((x) => x.signed).at(-1);
    return f ? ((f.timestamp - signingTime(f.at)) / 100000).toFixed(1) : 'none';
  };
  for (let i = 0; i < 4; ++i) { await sleep(5000); log(`+${5 * (i + 1)} s: the vehicle's timestamp ${offsetNow()} s from the clock`); }
  const serve = await startServe(['--uav', 'mavlink:udp://127.0.0.1:14551', '--mavlink-key', keyFile]);
  let up = false;
  for (let i = 0; i < 6; ++i) {
    await sleep(5000);
    const st = await serve.state();
    const g = st.health.uav_link.signing;
    up = st.uav.link_ok;
    log(`console +${5 * (i + 1)} s: link ${up ? 'up' : 'down'}; signed_ok ${g.signed_ok}, old_timestamp ${g.old_timestamp}, bad_signature ${g.bad_signature}, signed_out ${g.signed_out}; the vehicle's timestamp ${offsetNow()} s from the clock; detail "${st.health.uav_link.detail}"`);
    if (up && i >= 1) break;
  }
  await serve.stop('SIGTERM').catch(() => {});
  log(up ? 'the console hears the vehicle' : 'the console never heard the vehicle');
  code = up ? 0 : 1;
} finally {
  probe.close();
  sitl.kill('SIGINT');
  await sleep(1000);
  sitl.kill('SIGKILL');
}
process.exit(code);
