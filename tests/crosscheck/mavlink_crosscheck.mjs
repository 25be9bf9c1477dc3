// Cross-check of the console's MAVLink v2 codec against node-mavlink@2.3.0, both directions:
// (1) frames we send (g2u_mavlink_vectors encode) are split, CRC-checked and decoded by
//     node-mavlink, every field compared, and re-serialized by node byte for byte;
// (2) frames the autopilot sends us are built and serialized by node-mavlink
//     (MavLinkProtocolV2(1, 1)), decoded by our parser (g2u_mavlink_vectors decode), every field
//     compared;
// (3) signing (MAVLink 2, SHA-256): frames we sign (g2u_mavlink_vectors sign) verify in node-mavlink
//     (MavLinkPacketSignature.matches), frames node-mavlink signs verify in ours
//     (g2u_mavlink_vectors verify); a tampered byte, a wrong key, a replay and an unsigned frame
//     fail in both where both can tell. Exit 1 on any mismatch, listing the differences.
// Usage: node mavlink_crosscheck.mjs <path to g2u_mavlink_vectors>
import { execFileSync } from 'node:child_process'
import { createHash } from 'node:crypto'
import { x25crc } from 'mavlink-mappings'
import { PassThrough } from 'node:stream'
import {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature,
  minimal, common, ardupilotmega,
} from 'node-mavlink'

const tool = process.argv[2]
if (!tool) {
  console.error('usage: node mavlink_crosscheck.mjs <g2u_mavlink_vectors>')
  process.exit(2)
}

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY, ...ardupilotmega.REGISTRY }
const failures = []
const fail = (what) => failures.push(what)

// Floats within 1e-6 relative (absolute 1e-12 near zero); integers, strings and arrays exactly.
function same(a, b) {
  if (typeof a === 'bigint') a = Number(a)
  if (typeof b === 'bigint') b = Number(b)
  if (Array.isArray(a) || Array.isArray(b)) {
    return Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((x, i) => same(x, b[i]))
  }
  if (typeof a === 'number' && typeof b === 'number') {
    if (Number.isInteger(a) && Number.isInteger(b)) return a === b
    return Math.abs(a - b) <= Math.max(1e-12, 1e-6 * Math.max(Math.abs(a), Math.abs(b)))
  }
  return a === b
}

function compareFields(label, expected, actual) {
  let n = 0
  for (const [k, v] of Object.entries(expected)) {
    if (!(k in actual)) { fail(`${label}: field ${k} missing on the other side`); continue }
    if (!same(v, actual[k])) fail(`${label}: ${k} expected ${JSON.stringify(v)} got ${JSON.stringify(actual[k], (_, x) => typeof x === 'bigint' ? Number(x) : x)}`)
    ++n
  }
  return n
}

// Runs bytes through node-mavlink's splitter and parser; resolves with the packets and CRC errors.
function nodeParse(bytes) {
  return new Promise((resolve, reject) => {
    const packets = []
    let crcErrors = 0
    const input = new PassThrough()
    const reader = input
      .pipe(new MavLinkPacketSplitter({}, { onCrcError: () => { ++crcErrors } }))
      .pipe(new MavLinkPacketParser())
    reader.on('data', (p) => packets.push(p))
    reader.on('end', () => resolve({ packets, crcErrors }))
    reader.on('error', reject)
    input.end(bytes)
  })
}

// ---- (1) our frames -> node-mavlink ----
async function checkOurFrames() {
  const lines = execFileSync(tool, ['encode'], { encoding: 'utf8' }).trim().split('\n')
  const ours = lines.map((l) => JSON.parse(l))
  const all = Buffer.concat(ours.map((o) => Buffer.from(o.hex, 'hex')))
  const { packets, crcErrors } = await nodeParse(all)
  if (crcErrors) fail(`node-mavlink reported ${crcErrors} CRC errors on our frames`)
  if (packets.length !== ours.length) fail(`node-mavlink found ${packets.length} packets in ${ours.length} frames`)
  let fields = 0
  for (let i = 0; i < Math.min(packets.length, ours.length); ++i) {
    const p = packets[i], o = ours[i], label = `ours#${i} ${o.name}`
    const h = p.header
    for (const [k, v] of [['msgid', o.msgid], ['seq', o.seq], ['sysid', o.sysid], ['compid', o.compid]]) {
      if (h[k] !== v) fail(`${label}: header ${k} ${h[k]} != ${v}`)
    }
    const frame = Buffer.from(o.hex, 'hex')
    if (p.crc !== frame.readUInt16LE(frame.length - 2)) fail(`${label}: crc ${p.crc} != ours`)
    const clazz = REGISTRY[h.msgid]
    if (!clazz) { fail(`${label}: node has no class for ${h.msgid}`); continue }
    const data = p.protocol.data(p.payload, clazz)
    fields += compareFields(label, o.fields, data)
    // node-mavlink re-serializes the decoded message to the very same bytes (same truncation).
    const again = new MavLinkProtocolV2(o.sysid, o.compid).serialize(data, o.seq).toString('hex')
    if (again !== o.hex) fail(`${label}: node re-serializes to ${again}\n   ours ${o.hex}`)
  }
  console.log(`ours -> node-mavlink: ${packets.length}/${ours.length} frames, ${fields} fields compared`)
}

// ---- (2) node-mavlink frames (the autopilot's) -> ours ----
function make(clazz, values) {
  const m = new clazz()
  Object.assign(m, values)
  return m
}

function autopilotMessages() {
  return [
    make(minimal.Heartbeat, { type: 2, autopilot: 12, baseMode: 157, customMode: 0x00060000, systemStatus: 4, mavlinkVersion: 3 }), // PX4 OFFBOARD armed
    make(minimal.Heartbeat, { type: 2, autopilot: 3, baseMode: 89, customMode: 4, systemStatus: 3, mavlinkVersion: 3 }), // ArduCopter GUIDED disarmed
    make(common.SysStatus, {
      onboardControlSensorsPresent: 0x3fffff, onboardControlSensorsEnabled: 0x2fffff, onboardControlSensorsHealth: 0x1fffff,
      load: 412, voltageBattery: 15890, currentBattery: 1234, batteryRemaining: 76, dropRateComm: 12, errorsComm: 3,
      errorsCount1: 1, errorsCount2: 2, errorsCount3: 3, errorsCount4: 4,
      onboardControlSensorsPresentExtended: 1, onboardControlSensorsEnabledExtended: 1, onboardControlSensorsHealthExtended: 0,
    }),
    make(common.Attitude, { timeBootMs: 123456, roll: 0.1, pitch: -0.25, yaw: 2.9, rollspeed: 0.01, pitchspeed: -0.02, yawspeed: 0.3 }),
    make(common.LocalPositionNed, { timeBootMs: 223344, x: 12.5, y: -4.25, z: -10.1, vx: 1.5, vy: -0.5, vz: -0.2 }),
    make(common.GlobalPositionInt, { timeBootMs: 5000, lat: 473977418, lon: 85455939, alt: 488123, relativeAlt: 10456, vx: -150, vy: 220, vz: -33, hdg: 27000 }),
    make(common.BatteryStatus, {
      currentConsumed: 1234, energyConsumed: 5678, temperature: 2512, voltages: [4100, 4090, 4080, 4070, 65535, 65535, 65535, 65535, 65535, 65535],
      currentBattery: 2500, id: 0, batteryFunction: 1, type: 1, batteryRemaining: 64,
      timeRemaining: 900, chargeState: 1, voltagesExt: [0, 0, 0, 0], mode: 0, faultBitmask: 0,
    }),
    make(common.ExtendedSysState, { vtolState: 0, landedState: 2 }),
    make(common.ExtendedSysState, { vtolState: 0, landedState: 0 }), // all zero: node sends len 0
    make(common.CommandAck, { command: 400, result: 0, progress: 0, resultParam2: 0, targetSystem: 255, targetComponent: 190 }),
    make(common.CommandAck, { command: 176, result: 4, progress: 0, resultParam2: -7, targetSystem: 255, targetComponent: 190 }),
    make(common.CommandAck, { command: 22, result: 5, progress: 40, resultParam2: 0, targetSystem: 0, targetComponent: 0 }),
    make(common.StatusText, { severity: 4, text: 'Preflight Fail: Accel Sensor 0 missing', id: 0, chunkSeq: 0 }),
    make(common.StatusText, { severity: 6, text: 'x'.repeat(50), id: 3, chunkSeq: 1 }),
    make(common.GpsRawInt, {
      timeUsec: 1234567890123n, lat: -353632621, lon: 1491652374, alt: 584070, eph: 121, epv: 200, vel: 3, cog: 35999,
      fixType: 6, satellitesVisible: 10, altEllipsoid: -7, hAcc: 300, vAcc: 500, velAcc: 40, hdgAcc: 9, yaw: 1,
    }),
    make(ardupilotmega.EkfStatusReport, {
      velocityVariance: 0.01, posHorizVariance: 0.02, posVertVariance: 0.03, compassVariance: 0.04,
      terrainAltVariance: 0.5, flags: 0x037f, airspeedVariance: 0.25,
    }),
    make(common.HomePosition, {
      latitude: -353632621, longitude: 1491652374, altitude: 584090, x: 0.5, y: -0.25, z: 0.125, q: [1, 0, 0, 0],
      approachX: 1, approachY: 2, approachZ: 3, timeUsec: 42n,
    }),
    make(common.VfrHud, { airspeed: 0.5, groundspeed: 1.58, alt: 498.25, climb: -0.35, heading: 271, throttle: 43 }),
    make(common.PositionTargetLocalNed, { timeBootMs: 1000, x: 0, y: 0, z: 0, vx: 1.5, vy: -0.5, vz: 0, afx: 0, afy: 0, afz: 0, yaw: 0, yawRate: 0.2, typeMask: 1479, coordinateFrame: 8 }),
  ]
}

function plain(m) {
  const out = {}
  for (const f of m.constructor.FIELDS) out[f.name] = m[f.name]
  return out
}

async function checkNodeFrames() {
  const proto = new MavLinkProtocolV2(1, 1)
  const msgs = autopilotMessages()
  const frames = msgs.map((m, i) => proto.serialize(m, i))
  // One frame signed by node-mavlink (incompat 0x01 + 13 bytes): the parser decodes it alike.
  const signedMsg = msgs[0]
  const signing = new MavLinkProtocolV2(1, 1, MavLinkProtocolV2.IFLAG_SIGNED)
  frames.push(signing.sign(signing.serialize(signedMsg, msgs.length), 7, MavLinkPacketSignature.key('g2u test key')))
  if (frames.at(-1)[2] !== 1) fail('node-mavlink did not set incompat flag 0x01 on its signed frame')
  msgs.push(signedMsg)
  const zeroLen = frames[8][1]
  if (zeroLen !== 0) fail(`expected node-mavlink to send len 0 for the all-zero message, got ${zeroLen}`)
  const out = execFileSync(tool, ['decode'], { input: frames.map((f) => f.toString('hex')).join('\n') + '\n', encoding: 'utf8' })
  const decoded = out.trim().split('\n').map((l) => JSON.parse(l))
  if (decoded.length !== frames.length) fail(`decoder answered ${decoded.length} lines for ${frames.length} frames`)
  let fields = 0
  for (let i = 0; i < Math.min(decoded.length, frames.length); ++i) {
    const d = decoded[i], m = msgs[i], label = `node#${i} ${m.constructor.MSG_NAME}`
    if (d.error) { fail(`${label}: ${JSON.stringify(d)}`); continue }
    for (const [k, v] of [['msgid', m.constructor.MSG_ID], ['seq', i], ['sysid', 1], ['compid', 1], ['len', frames[i][1]]]) {
      if (d[k] !== v) fail(`${label}: ${k} ${d[k]} != ${v}`)
    }
    const crcAt = 10 + frames[i][1]
    if (d.crc !== frames[i].readUInt16LE(crcAt)) fail(`${label}: crc ${d.crc} != node's`)
    fields += compareFields(label, plain(m), d.fields)
  }
  console.log(`node-mavlink -> ours: ${decoded.length}/${frames.length} frames (1 signed, 1 len 0), ${fields} fields compared`)
}

// ---- (3) signing both ways ----
const KEY = createHash('sha256').update('g2u crosscheck passphrase').digest()  // Mission Planner's way
const WRONG = createHash('sha256').update('another passphrase').digest()
const EPOCH_MS = Date.UTC(2015, 0, 1)
const T0_MS = Date.UTC(2026, 0, 1, 12)  // a fixed clock: the vectors do not depend on today
const T0 = (T0_MS - EPOCH_MS) * 100     // in 10 us units

// The frame with its checksum recomputed after a test altered it (so only the signature can tell).
function fixCrc(frame) {
  const len = frame[1]
  const clazz = REGISTRY[frame.readUIntLE(7, 3)]
  frame.writeUInt16LE(x25crc(frame.subarray(0, 10 + len + 2), 1, 2, clazz.MAGIC_NUMBER), 10 + len)
  return frame
}

async function checkSigning() {
  // Ours -> node-mavlink.
  const ours = execFileSync(tool, ['sign', KEY.toString('hex'), String(T0)], { encoding: 'utf8' })
    .trim().split('\n').map((l) => JSON.parse(l))
  const { packets, crcErrors } = await nodeParse(Buffer.concat(ours.map((o) => Buffer.from(o.hex, 'hex'))))
  if (crcErrors) fail(`node-mavlink reported ${crcErrors} CRC errors on our signed frames`)
  if (packets.length !== ours.length) fail(`node-mavlink found ${packets.length} packets in ${ours.length} signed frames`)
  let ok = 0, last = -1
  for (let i = 0; i < Math.min(packets.length, ours.length); ++i) {
    const p = packets[i], label = `signed ours#${i} ${ours[i].name}`
    if (p.header.incompatibilityFlags !== 1) fail(`${label}: incompat ${p.header.incompatibilityFlags}`)
    if (!p.signature) { fail(`${label}: node sees no signature`); continue }
    if (p.signature.linkId !== 3) fail(`${label}: link id ${p.signature.linkId}`)
    if (p.signature.timestamp !== ours[i].timestamp) fail(`${label}: timestamp ${p.signature.timestamp} != ${ours[i].timestamp}`)
    if (p.signature.timestamp <= last) fail(`${label}: timestamp not increasing`)
    last = p.signature.timestamp
    if (!p.signature.matches(KEY)) fail(`${label}: node-mavlink says the signature does not match the key`)
    else ++ok
    if (p.signature.matches(WRONG)) fail(`${label}: matches another key`)
    // A byte of the payload altered (checksum fixed) and a byte of the timestamp altered.
    const payloadTampered = Buffer.from(ours[i].hex, 'hex'); payloadTampered[10] ^= 0x01; fixCrc(payloadTampered)
    const tsTampered = Buffer.from(ours[i].hex, 'hex'); tsTampered[tsTampered.length - 10] ^= 0x01
    for (const [what, buf] of [['payload', payloadTampered], ['timestamp', tsTampered]]) {
      const q = (await nodeParse(buf)).packets[0]
      if (!q) fail(`${label}: node dropped the ${what}-tampered frame before its signature`)
      else if (q.signature.matches(KEY)) fail(`${label}: ${what}-tampered frame still matches`)
    }
  }
  console.log(`ours signed -> node-mavlink: ${ok}/${ours.length} signatures match; wrong key and tampered payload/timestamp fail`)

  // node-mavlink -> ours: each signed at 1 s steps after T0, link id 1, sysid 1 compid 1.
  const proto = new MavLinkProtocolV2(1, 1, MavLinkProtocolV2.IFLAG_SIGNED)
  const msgs = autopilotMessages()
  const signed = msgs.map((m, i) => proto.sign(proto.serialize(m, i), 1, KEY, T0_MS + 1000 * i))
  const lines = [], expect = []
  const add = (buf, verdict, what) => { lines.push(buf.toString('hex')); expect.push([verdict, what]) }
  signed.forEach((b, i) => add(b, 'signed_ok', `node#${i} ${msgs[i].constructor.MSG_NAME}`))
  add(signed[3], 'old_timestamp', 'a replayed frame')
  add(proto.sign(proto.serialize(msgs[0], 200), 1, KEY, T0_MS + 500), 'old_timestamp', 'an older timestamp on the stream')
  // The newest timestamp is now the last valid frame's: a new stream may start up to 60 s behind it.
  const newest = T0_MS + 1000 * (msgs.length - 1)
  add(proto.sign(proto.serialize(msgs[0], 201), 2, KEY, newest - 59_000), 'signed_ok', 'a new stream (link 2) 59 s behind')
  add(proto.sign(proto.serialize(msgs[0], 202), 4, KEY, newest - 61_000), 'old_timestamp', 'a new stream (link 4) 61 s behind')
  add(proto.sign(proto.serialize(msgs[1], 203), 1, WRONG, T0_MS + 100_000), 'bad_signature', 'the wrong key')
  const tampered = proto.sign(proto.serialize(msgs[3], 204), 1, KEY, T0_MS + 101_000)
  tampered[12] ^= 0x10; fixCrc(tampered)
  add(tampered, 'bad_signature', 'a payload byte altered')
  add(new MavLinkProtocolV2(1, 1).serialize(msgs[0], 205), 'unsigned_rejected', 'an unsigned frame')
  const out = execFileSync(tool, ['verify', KEY.toString('hex'), String(T0)], { input: lines.join('\n') + '\n', encoding: 'utf8' })
  const verdicts = out.trim().split('\n').map((l) => JSON.parse(l))
  if (verdicts.length !== lines.length) fail(`verifier answered ${verdicts.length} lines for ${lines.length}`)
  let good = 0
  verdicts.forEach((v, i) => {
    if (v.verdict !== expect[i][0]) fail(`node-signed ${expect[i][1]}: ours says ${JSON.stringify(v)}, expected ${expect[i][0]}`)
    else ++good
  })
  console.log(`node-mavlink signed -> ours: ${good}/${lines.length} verdicts as expected (${signed.length} valid, replay, older, new-stream window both sides, wrong key, tampered, unsigned)`)
}

await checkOurFrames()
await checkNodeFrames()
await checkSigning()
if (failures.length) {
  console.error(`${failures.length} mismatches:`)
  for (const f of failures) console.error('  ' + f)
  process.exit(1)
}
console.log('mavlink crosscheck: OK')
