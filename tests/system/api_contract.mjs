// The API contract for the system tests: docs/openapi.json compiled with Ajv (JSON Schema 2020-12).
// lib.mjs checks every HTTP answer against the operation's response for its status and every WebSocket
// message against the /ws path's x-websocket schemas; every violation fails the test file (thrown at
// the call, and listed again by a root after() hook, so a retry loop cannot hide it).
import fs from 'node:fs';
import path from 'node:path';
import { after } from 'node:test';
import { fileURLToPath } from 'node:url';
import Ajv2020 from 'ajv/dist/2020.js';

export const OPENAPI_PATH = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../docs/openapi.json');
export const openapiText = fs.readFileSync(OPENAPI_PATH, 'utf8');
export const openapi = JSON.parse(openapiText);

const METHODS = ['get', 'put', 'post', 'delete', 'patch', 'head', 'options'];
const BASE = 'https://g2u.invalid/openapi.json';

// components.schemas become $defs of one schema, so '#/components/schemas/X' refs resolve as BASE#/$defs/X.
const rewrite = (v) => JSON.parse(JSON.stringify(v).replaceAll('"#/components/schemas/', `"${BASE}#/$defs/`));
const ajv = new Ajv2020({ strict: true, allowUnionTypes: true });
ajv.addSchema({ $id: BASE, $defs: rewrite(openapi.components.schemas) });
const compiled = new Map();
function validator(schema) {
  const key = JSON.stringify(schema);
  if (!compiled.has(key)) compiled.set(key, ajv.compile(rewrite(schema)));
  return compiled.get(key);
}

/** The problems of `value` against `schema` (a schema of the document), [] when valid. */
export function schemaProblems(schema, value) {
  const v = validator(schema);
  if (v(value)) return [];
  return v.errors.map((e) => `${e.instancePath || '/'} ${e.message} ${JSON.stringify(e.params)}`);
}
export const componentSchema = (name) => ({ $ref: `#/components/schemas/${name}` });

const resolve = (r) => (r?.$ref ? r.$ref.split('/').slice(1).reduce((o, k) => o[k], openapi) : r);

// Every operation with its path template as a regex; a path-level ws:// server puts it on the WebSocket port.
const operations = [];
for (const [template, item] of Object.entries(openapi.paths)) {
  const server = (item.servers ?? []).some((s) => s.url.startsWith('ws')) ? 'ws' : 'http';
  const segments = template.split('/').map((s) => (s.startsWith('{') ? '[^/]+' : s.replace(/[.*+?^$()|[\]\\]/g, '\\$&')));
  const regex = new RegExp(`^${segments.join('/')}$`);
  const params = (template.match(/\{/g) ?? []).length;
  for (const method of METHODS) {
    if (item[method]) operations.push({ key: `${method.toUpperCase()} ${template}`, server, method, regex, params, op: item[method], item });
  }
}
/** "METHOD /template" of every operation in the document. */
export const allOperations = () => operations.map((o) => o.key);
/** The operations the helpers have seen answered in this process. */
export const calledOperations = new Set();

/** The operation serving (server, method, pathname), by OpenAPI's rule: concrete paths before templated ones. */
export function findOperation(server, method, pathname) {
  const matching = operations.filter((o) => o.server === server && o.regex.test(pathname));
  const own = matching.filter((o) => o.method === method.toLowerCase()).sort((a, b) => a.params - b.params);
  return { operation: own[0] ?? null, pathKnown: matching.length > 0 };
}

const violations = [];
after(() => {
  if (violations.length > 0) throw new Error(`API contract violations (docs/openapi.json):\n${violations.join('\n')}`);
});
function fail(what, problems) {
  const msg = `${what}: ${problems.join('; ')}`;
  violations.push(msg);
  throw new Error(`API contract: ${msg}`);
}

function mediaType(content, header) {
  const type = (header ?? '').split(';')[0].trim().toLowerCase();
  const types = Object.keys(content);
  // websocketpp sends its 426 without a Content-Type: the document says so; one documented type applies.
  if (!type) return types.length === 1 ? types[0] : null;
  return types.find((t) => t === type) ?? types.find((t) => t === `${type.split('/')[0]}/*`) ?? types.find((t) => t === '*/*') ?? null;
}

/**
 * Checks one HTTP answer: {server ('http' | 'ws'), method, url (path and query), status, contentType, text}.
 * Throws (and records) when the route, the status or the body is not what the document says.
 */
export function checkHttpAnswer({ server = 'http', method, url, status, contentType, text }) {
  const pathname = new URL(url, 'http://x').pathname;
  const { operation, pathKnown } = findOperation(server, method, pathname);
  const what = `${method} ${url} -> ${status}`;
  let spec;
  if (operation) {
    calledOperations.add(operation.key);
    spec = resolve(operation.op.responses[String(status)]);
    if (!spec) fail(what, [`status ${status} is not documented for ${operation.key}`]);
  } else {
    // No such route: the access refusals, else 405 when the path exists with other methods, else 404.
    const unrouted = openapi['x-unrouted'].responses;
    spec = (pathKnown ? status !== 404 : status !== 405) ? resolve(unrouted[String(status)]) : null;
    if (!spec) fail(what, [`no route for ${method} ${pathname} (${pathKnown ? 'method' : 'path'} not in the document) and ${status} is not an x-unrouted answer`]);
  }
  if (!spec.content) {
    if (text) fail(what, ['the document says no body']);
    return;
  }
  const type = mediaType(spec.content, contentType);
  if (!type) fail(what, [`Content-Type ${contentType} is not documented (${Object.keys(spec.content).join(', ')})`]);
  const schema = spec.content[type].schema ?? {};
  let body = text;
  if (type === 'application/json') {
    try { body = JSON.parse(text); } catch { fail(what, [`not JSON: ${text.slice(0, 80)}`]); }
  }
  const problems = schemaProblems(schema, body);
  if (problems.length) fail(what, problems);
}

const ws = openapi.paths['/ws']['x-websocket'];
/** Checks a message the console sent on the WebSocket (parsed JSON). */
export function checkServerMessage(msg) {
  const problems = schemaProblems(ws.serverMessages, msg);
  if (problems.length === 0) return;
  // The oneOf's errors say little: name the branch the message meant (state, or the event's kind).
  const name = msg?.type === 'state' ? 'StateSnapshot' : `${String(msg?.kind ?? '')[0]?.toUpperCase()}${String(msg?.kind ?? '').slice(1)}Event`;
  const branch = openapi.components.schemas[name] ? schemaProblems(componentSchema(name), msg) : [];
  fail(`WebSocket message ${JSON.stringify(msg).slice(0, 160)}`, branch.length ? [`${name}:`, ...branch] : problems);
}
/** Checks a message a client is about to send (the text as sent). */
export function checkClientMessage(data) {
  let msg = data;
  try { msg = JSON.parse(String(data)); } catch { /* a text that is not JSON */ }
  const problems = schemaProblems(ws.clientMessages, msg);
  if (problems.length) fail(`WebSocket message sent ${String(data).slice(0, 80)}`, ['the document allows no client message', ...problems]);
}
/** Checks the status of a WebSocket opening handshake (101 when accepted). */
export function checkHandshake(url, status) {
  checkHttpAnswer({ server: 'ws', method: 'GET', url, status, contentType: '', text: '' });
}

// Compile every validator now: compiling on first use stalls the event loop for most of a second in
// the middle of a test (timestamps of WebSocket messages would be off by that much).
for (const { op } of operations) {
  for (const r of Object.values(op.responses)) {
    for (const media of Object.values(resolve(r).content ?? {})) validator(media.schema ?? {});
  }
}
for (const schema of [ws.serverMessages, ws.clientMessages]) validator(schema);
