// A small MAVLink ground-station probe on a UDP port, written with node-mavlink (the cross-check's
// copy in tests/crosscheck/node_modules): it listens where the autopilot sends (udpclient / PX4's
// remote port), answers to the address the vehicle's frames come from, sends SETUP_SIGNING to
// provision a signing key, and sends single COMMAND_LONGs (unsigned, or signed with a given key)
// to see whether the vehicle answers them. Used by sitl_flight.mjs --signed; also a command line:
//
//   node tests/sitl/mavlink_probe.mjs setup-signing --port 14550 --key FILE [--timeout S]
//
// which waits for the vehicle's HEARTBEAT on 127.0.0.1:PORT, sends SETUP_SIGNING (the key file's 32
// bytes, initial_timestamp = now) once a second until the vehicle's frames verify with the key, and
// exits 0 (signing on) or 1 (the vehicle kept sending unsigned frames). See docs/mavlink.md "Signing".
import dgram from 'node:dgram';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import { PassThrough } from 'node:stream';

const require = createRequire(new URL('../crosscheck/package.json', import.meta.url));
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal, common } =
  require('node-mavlink');

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const EPOCH_MS = Date.UTC(2015, 0, 1);
/** MAVLink signing time (10 us units since 2015-01-01 UTC) of a Date.now() value. */
export const signingTime = (ms = Date.now()) => (ms - EPOCH_MS) * 100;

export class MavlinkProbe {
  /** Binds 127.0.0.1:port. sysid/compid of the probe's own frames (default 255/191: not the console's 190). */
  constructor(port, { sysid = 255, compid = 191 } = {}) {
    this.port = port;
    this.proto = new MavLinkProtocolV2(sysid, compid);
    this.signer = new MavLinkProtocolV2(sysid, compid, MavLinkProtocolV2.IFLAG_SIGNED);
    this.seq = 0;
    this.vehicle = null;  // {address, port, sysid, compid}
    this.frames = [];     // {at, msgid, sysid, compid, signed, linkId, timestamp, buffer, packet}
    this.waiters = new Set();
    this.sock = dgram.createSocket('udp4');
    const input = new PassThrough();
    this.reader = input.pipe(new MavLinkPacketSplitter({}, {})).pipe(new MavLinkPacketParser());
    this.reader.on('data', (p) => this.#onPacket(p));
    this.sock.on('message', (buf, rinfo) => {
      this.lastFrom = rinfo;
      input.write(buf);
    });
  }

  async open() {
    await new Promise((resolve, reject) => {
      this.sock.once('error', reject);
      this.sock.bind(this.port, '127.0.0.1', resolve);
    });
    return this;
  }

  close() {
    try { this.sock.close(); } catch { /* closed */ }
  }

  #onPacket(p) {
    const h = p.header;
    const f = {
      at: Date.now(), msgid: h.msgid, sysid: h.sysid, compid: h.compid,
      signed: (h.incompatibilityFlags & 1) !== 0, linkId: p.signature?.linkId, timestamp: p.signature?.timestamp,
      packet: p,
    };
    if (h.sysid !== 255 && h.msgid === 0 && !this.vehicle && this.lastFrom) {
      this.vehicle = { address: this.lastFrom.address, port: this.lastFrom.port, sysid: h.sysid, compid: h.compid };
    }
    this.frames.push(f);
    if (this.frames.length > 20000) this.frames.splice(0, 10000);
    for (const w of [...this.waiters]) if (w.test(f)) { this.waiters.delete(w); w.resolve(f); }
  }

  /** Resolves with the first frame from now on for which test(frame) is true, or null after ms. */
  next(test, ms) {
    return new Promise((resolve) => {
      const w = { test, resolve };
      this.waiters.add(w);
      setTimeout(() => { if (this.waiters.delete(w)) resolve(null); }, ms);
    });
  }

  /** The vehicle's first HEARTBEAT (its address), or throws after ms. */
  async waitVehicle(ms) {
    if (this.vehicle) return this.vehicle;
    await this.next(() => this.vehicle !== null, ms);
    if (!this.vehicle) throw new Error(`no HEARTBEAT from a vehicle on udp 127.0.0.1:${this.port} within ${ms / 1000} s`);
    return this.vehicle;
  }

  /** Sends a message to the vehicle: unsigned, or signed with key (32 bytes) and link id 0. */
  send(msg, key) {
    if (!this.vehicle) throw new Error('no vehicle yet');
    const seq = this.seq++ & 0xff;
    const buf = key ? this.signer.sign(this.signer.serialize(msg, seq), 0, key) : this.proto.serialize(msg, seq);
    this.sock.send(buf, this.vehicle.port, this.vehicle.address);
    return buf;
  }

  setupSigningMessage(key, initialTimestamp = signingTime()) {
    const m = new common.SetupSigning();
    m.targetSystem = this.vehicle.sysid;
    m.targetComponent = this.vehicle.compid;
    m.secretKey = [...key];
    m.initialTimestamp = BigInt(initialTimestamp);
    return m;
  }

  /**
   * Sends SETUP_SIGNING (initial_timestamp: now unless given) once a second until a frame of the vehicle arrives signed and verifies with
   * key, or ms pass. Returns {signed, sent, afterMs, linkId, aheadS (the vehicle's timestamp minus
   * the clock, s), unsignedAfter (unsigned vehicle frames in the last second when it did not sign)}.
   */
  async setupSigning(key, ms, initialTimestamp = undefined) {
    await this.waitVehicle(ms);
    const t0 = Date.now();
    let sent = 0;
    const isOurs = (f) => f.sysid === this.vehicle.sysid && f.signed && f.packet.signature.matches(key);
    while (Date.now() - t0 < ms) {
      this.send(this.setupSigningMessage(key, initialTimestamp ?? signingTime()));
      ++sent;
      const f = await this.next(isOurs, 1000);
      if (f) {
        return {
          signed: true, sent, afterMs: f.at - t0, linkId: f.linkId,
          aheadS: (f.timestamp - signingTime(f.at)) / 100000,
        };
      }
    }
    const recent = this.frames.filter((f) => f.sysid === this.vehicle.sysid && f.at > Date.now() - 1000);
    return { signed: false, sent, afterMs: Date.now() - t0, unsignedAfter: recent.filter((f) => !f.signed).length };
  }

  /**
   * Sends one COMMAND_LONG (unsigned, or signed with key) up to `tries` times, 0.5 s apart, and
   * returns its COMMAND_ACK's result (a number) or null when the vehicle never answered.
   */
  async command(command, params = [], { key, tries = 4 } = {}) {
    const m = new common.CommandLong();
    m.targetSystem = this.vehicle.sysid;
    m.targetComponent = this.vehicle.compid;
    m.command = command;
    [m._param1, m._param2, m._param3, m._param4, m._param5, m._param6, m._param7] = [0, 0, 0, 0, 0, 0, 0];
    params.forEach((v, i) => { m[`_param${i + 1}`] = v; });
    m.confirmation = 0;
    for (let i = 0; i < tries; ++i) {
      this.send(m, key);
      const ack = await this.next((f) => f.msgid === common.CommandAck.MSG_ID && f.sysid === this.vehicle.sysid &&
        f.packet.protocol.data(f.packet.payload, common.CommandAck).command === command, 500);
      if (ack) return ack.packet.protocol.data(ack.packet.payload, common.CommandAck).result;
      m.confirmation = Math.min(255, m.confirmation + 1);
    }
    return null;
  }
}

export const REQUEST_MESSAGE = 512;       // MAV_CMD_REQUEST_MESSAGE
export const AUTOPILOT_VERSION = 148;     // its param1 here: a harmless request every autopilot answers
export const resultName = (r) => (r === null ? 'no answer' : `${r} (${common.MavResult[r] ?? '?'})`);
export { MavLinkPacketSignature, REGISTRY };

// Command line: setup-signing.
if (import.meta.url === `file://${process.argv[1]}`) {
  const args = process.argv.slice(2);
  const opt = (n) => { const i = args.indexOf(n); return i >= 0 ? args[i + 1] : undefined; };
  if (args[0] !== 'setup-signing' || !opt('--port') || !opt('--key')) {
    console.error('usage: node tests/sitl/mavlink_probe.mjs setup-signing --port PORT --key FILE [--timeout S]');
    process.exit(2);
  }
  const text = fs.readFileSync(opt('--key'), 'utf8').trim();
  if (!/^[0-9a-fA-F]{64}$/.test(text)) { console.error('mavlink_probe: the key file must hold 64 hex digits'); process.exit(2); }
  const probe = await new MavlinkProbe(Number(opt('--port'))).open();
  const r = await probe.setupSigning(Buffer.from(text, 'hex'), 1000 * Number(opt('--timeout') ?? 15));
  probe.close();
  console.log(`mavlink_probe: sysid ${probe.vehicle.sysid}: ${r.signed
    ? `signs with the key ${(r.afterMs / 1000).toFixed(1)} s after the first SETUP_SIGNING (${r.sent} sent; link id ${r.linkId})`
    : `still unsigned after ${r.sent} SETUP_SIGNING`}`);
  process.exit(r.signed ? 0 : 1);
}
