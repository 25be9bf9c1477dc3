// Cross-check of the console's MAVLink v2 codec against node-mavlink@2.3.0, both directions:
// (1) frames we send (g2u_mavlink_vectors encode) are split, CRC-checked and decoded by
//     node-mavlink, every field compared, and re-serialized by node byte for byte;
// (2) frames the autopilot sends us are built and serialized by node-mavlink
//     (MavLinkProtocolV2(1, 1)), decoded by our parser (g2u_mavlink_vectors decode), every field
//     compared. Exit 1 on any mismatch, listing the differences.
// Usage: node mavlink_crosscheck.mjs <path to g2u_mavlink_vectors>
import { execFileSync } from 'node:child_process'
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
  // One frame signed by node-mavlink (incompat 0x01 + 13 bytes): we accept it without verifying.
  const signedMsg = msgs[0]
  frames.push(proto.sign(proto.serialize(signedMsg, msgs.length), 7, MavLinkPacketSignature.key('g2u test key')))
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

await checkOurFrames()
await checkNodeFrames()
if (failures.length) {
  console.error(`${failures.length} mismatches:`)
  for (const f of failures) console.error('  ' + f)
  process.exit(1)
}
console.log('mavlink crosscheck: OK')
