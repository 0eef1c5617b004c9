// A stand-in for `scanmend serve` (the HTTP API of docs/serve.md) to develop and test the page
// alone, without the C++ build: node tests/e2e/mock_server.mjs [cloud.ply] [holes.json]
// [--port N] [--output out.ply] [--budget B] [--fail-apply] [--synthetic N] (a sphere of N
// points with one hole instead of the files, for the large-cloud test). It serves web/ from disk and three.js from
// web/node_modules at the paths the binary embeds them under, and answers the API on the cloud
// with simple stand-ins for the geometry: candidates at rim-distant points, a selection by the
// curve's bounding sphere, the patch moved centroid to centre, the fill = the placed patch.
// Like the real server it listens on 127.0.0.1 only and prints
// "scanmend serve: http://127.0.0.1:PORT/".

import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const web = path.join(root, 'web');

// Also takes `scanmend serve`'s own arguments: [serve] INPUT [--holes holes.json] ...
const args = process.argv.slice(2);
if (args[0] === 'serve') args.shift();
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : fallback;
};
const flag = (name) => {
  const i = args.indexOf(name);
  if (i >= 0) args.splice(i, 1);
  return i >= 0;
};
const port = Number(option('--port', '0'));
const output = option('--output', null);
const fail_apply = flag('--fail-apply');
const holes_option = option('--holes', null);
const synthetic = Number(option('--synthetic', '0'));
const budget_option = Number(option('--budget', '1000000'));
const cloud_path = args[0] ?? path.join(root, 'samples/chameleon_holes.ply');
const holes_path = holes_option ?? args[1] ?? path.join(root, 'samples/chameleon_holes.json');

// ---------------------------------------------------------------- PLY (binary little endian)

const SIZES = {char: 1, uchar: 1, int8: 1, uint8: 1, short: 2, ushort: 2, int16: 2, uint16: 2,
               int: 4, uint: 4, int32: 4, uint32: 4, float: 4, float32: 4, double: 8, float64: 8};
function read_value(view, at, type) {
  switch (type) {
    case 'char': case 'int8': return view.getInt8(at);
    case 'uchar': case 'uint8': return view.getUint8(at);
    case 'short': case 'int16': return view.getInt16(at, true);
    case 'ushort': case 'uint16': return view.getUint16(at, true);
    case 'int': case 'int32': return view.getInt32(at, true);
    case 'uint': case 'uint32': return view.getUint32(at, true);
    case 'float': case 'float32': return view.getFloat32(at, true);
    default: return view.getFloat64(at, true);
  }
}

function read_ply(file) {
  const bytes = fs.readFileSync(file);
  const end = bytes.indexOf('end_header\n');
  const header = bytes.subarray(0, end).toString('latin1').split('\n');
  if (!header.includes('format binary_little_endian 1.0')) throw new Error('mock: binary PLY only');
  let n = 0;
  const props = [];
  let in_vertex = false;
  for (const line of header) {
    const w = line.trim().split(/\s+/);
    if (w[0] === 'element') { in_vertex = w[1] === 'vertex'; if (in_vertex) n = Number(w[2]); }
    if (w[0] === 'property' && in_vertex) props.push({type: w[1], name: w[2]});
  }
  const stride = props.reduce((s, p) => s + SIZES[p.type], 0);
  const view = new DataView(bytes.buffer, bytes.byteOffset + end + 11);
  const column = {};
  for (const p of props) column[p.name] = new Float64Array(n);
  for (let i = 0; i < n; ++i) {
    let at = i * stride;
    for (const p of props) { column[p.name][i] = read_value(view, at, p.type); at += SIZES[p.type]; }
  }
  const has = (...names) => names.every((x) => x in column);
  const P = [], C = [], N = [];
  for (let i = 0; i < n; ++i) {
    P.push([column.x[i], column.y[i], column.z[i]]);
    if (has('red', 'green', 'blue')) C.push([column.red[i], column.green[i], column.blue[i]]);
    if (has('nx', 'ny', 'nz')) N.push([column.nx[i], column.ny[i], column.nz[i]]);
  }
  return {positions: P, colors: C.length ? C : null, normals: N.length ? N : null};
}

// ---------------------------------------------------------------- vectors

const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.hypot(...a);
const unit = (a) => scale(a, 1 / norm(a));
const centroid = (ps) => scale(ps.reduce(add, [0, 0, 0]), 1 / ps.length);

function frame_of(hole) {
  const w = unit(hole.normal);
  const helper = Math.abs(w[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
  const u = unit(cross(helper, w));
  return {origin: hole.center, u, v: cross(w, u), w};
}

// ---------------------------------------------------------------- the state

// A sphere of n points (golden-angle spiral) with a cap cut out around +z; its rim is the
// points within 1.5 spacings of the cut.
function synthetic_cloud(n) {
  const r = 50;
  const cut = Math.cos(0.25);
  const positions = [], colors = [], normals = [];
  const golden = Math.PI * (3 - Math.sqrt(5));
  for (let i = 0; i < n; ++i) {
    const z = 1 - (2 * (i + 0.5)) / n;
    if (z > cut) continue;
    const rho = Math.sqrt(1 - z * z);
    const n3 = [rho * Math.cos(golden * i), rho * Math.sin(golden * i), z];
    positions.push(scale(n3, r));
    normals.push(n3);
    colors.push([128 + 100 * n3[0], 128 + 100 * n3[1], 128 + 100 * n3[2]].map(Math.round));
  }
  const spacing = r * Math.sqrt((4 * Math.PI) / n);
  const boundary = [];
  positions.forEach((p, i) => { if (p[2] > r * cut - 1.5 * spacing) boundary.push(i); });
  const hole_radius = r * Math.sin(0.25);
  const holes = {points: positions.length, spacing, cell_size: 0, border: [],
                 holes: [{id: 0, center: [0, 0, r * cut], radius: hole_radius, normal: [0, 0, 1],
                          area: Math.PI * hole_radius ** 2, confidence: 1, closed: false, boundary}]};
  return {cloud: {positions, colors, normals}, holes};
}

const made = synthetic > 0 ? synthetic_cloud(synthetic) : null;
const cloud = made ? made.cloud : read_ply(cloud_path);
const holes_json = made ? made.holes : JSON.parse(fs.readFileSync(holes_path, 'utf8'));
const file_name = made ? `sphere_${synthetic}.ply` : path.basename(cloud_path);
const N = cloud.positions.length;
const holes = holes_json.holes;
const spacing = holes_json.spacing;
let center = [0, 0, 0];
for (const p of cloud.positions) center = add(center, p);
center = scale(center, 1 / N);
let radius = 0;
for (const p of cloud.positions) radius = Math.max(radius, norm(sub(p, center)));
const budget_default = budget_option;
let undo_stack = [[]];  // each entry: the list of applied {choice, result}
let redo_stack = [];
const current = () => undo_stack[undo_stack.length - 1];

class BadRequest extends Error { constructor(m, status = 400) { super(m); this.status = status; } }

function hole_by_id(id) {
  const hole = holes.find((h) => h.id === id);
  if (!hole) throw new BadRequest(`no hole ${id}`);
  return hole;
}

const candidate_cache = new Map();
function candidates_of(hole) {
  if (candidate_cache.has(hole.id)) return candidate_cache.get(hole.id);
  const context_radius = hole.radius * 1.5;
  const far = [];
  for (let i = 0; i < N && far.length < 12; i += 97) {
    if (holes.every((h) => norm(sub(cloud.positions[i], h.center)) > h.radius + 2 * context_radius)) far.push(i);
  }
  const make = (i, rank) => ({rank, center: cloud.positions[i], center_index: i, rotation: 15 * rank,
                              mirrored: rank % 3 === 2, score: 0.9 / (1 + rank),
                              patch_points: patch_of(cloud.positions[i], hole.radius).length});
  const answer = {hole_id: hole.id, context_radius,
                  geometry: far.map((i, r) => make(i, r)),
                  color: cloud.colors ? far.slice().reverse().map((i, r) => make(i, r)) : []};
  candidate_cache.set(hole.id, answer);
  return answer;
}

function patch_of(c, r) {
  const out = [];
  for (let i = 0; i < N; ++i) if (norm(sub(cloud.positions[i], c)) < r) out.push(i);
  return out;
}

function check_indices(list, what) {
  if (!Array.isArray(list)) throw new BadRequest(`${what} must be an array`);
  for (const i of list) if (!Number.isInteger(i) || i < 0 || i >= N) throw new BadRequest(`${what}: index ${i} out of range`);
}

function parse_choice(body) {
  if (!body || typeof body !== 'object' || !Number.isInteger(body.hole_id)) throw new BadRequest('hole_id must be an integer');
  const hole = hole_by_id(body.hole_id);
  const g = body.geometry ?? {};
  check_indices(g.source_region ?? [], 'source_region');
  const adjust = {mirror: false, rotate_degrees: 0, translate: [0, 0, 0], ...(g.adjust ?? {})};
  return {hole, rank: g.candidate_rank ?? 0, region: g.source_region ?? [], adjust,
          method: body.method ?? 'context'};
}

// The placement: source centroid to the hole centre, then the adjustment in the hole frame.
function place(choice) {
  const {hole, rank, region, adjust} = choice;
  let source = region;
  if (source.length === 0) {
    const list = candidates_of(hole).geometry;
    if (rank < 0 || rank >= list.length) throw new BadRequest(`candidate_rank ${rank} out of range`);
    source = patch_of(list[rank].center, hole.radius);
  }
  const c = centroid(source.map((i) => cloud.positions[i]));
  const f = frame_of(hole);
  const theta = (adjust.rotate_degrees * Math.PI) / 180;
  const m = adjust.mirror ? -1 : 1;
  // A = F · (R M | t) · F⁻¹ as a function; transform = A · translate(hole.center − c).
  const local_to_world = (l) => add(f.origin, add(add(scale(f.u, l[0]), scale(f.v, l[1])), scale(f.w, l[2])));
  const adjust_point = (p) => {
    const d = sub(p, f.origin);
    const l = [dot(d, f.u), m * dot(d, f.v), dot(d, f.w)];
    const r = [Math.cos(theta) * l[0] - Math.sin(theta) * l[1], Math.sin(theta) * l[0] + Math.cos(theta) * l[1], l[2]];
    return local_to_world(add(r, adjust.translate));
  };
  const shift = sub(hole.center, c);
  const placed = (p) => adjust_point(add(p, shift));
  const o = placed([0, 0, 0]);
  const ex = sub(placed([1, 0, 0]), o), ey = sub(placed([0, 1, 0]), o), ez = sub(placed([0, 0, 1]), o);
  const transform = [ex[0], ey[0], ez[0], o[0], ex[1], ey[1], ez[1], o[1], ex[2], ey[2], ez[2], o[2], 0, 0, 0, 1];
  const positions = [], colors = [];
  for (const i of source) {
    positions.push(...placed(cloud.positions[i]));
    if (cloud.colors) colors.push(...cloud.colors[i]);
  }
  return {hole_id: hole.id, transform, positions, colors, source_indices: source};
}

function state() {
  const applied = current().map((a) => ({hole_id: a.hole_id, method: a.method, points_added: a.points_added}));
  return {applied, can_undo: undo_stack.length > 1, can_redo: redo_stack.length > 0,
          total_added: applied.reduce((s, a) => s + a.points_added, 0)};
}

function added() {
  const out = {positions: [], colors: [], normals: [], hole_ids: []};
  for (const a of current()) {
    out.positions.push(...a.added.positions);
    out.colors.push(...a.added.colors);
    out.normals.push(...a.added.normals);
    for (let i = 0; i < a.points_added; ++i) out.hole_ids.push(a.hole_id);
  }
  return out;
}

function plan() {
  return {format: 'scanmend-plan', version: 1, input: {file: file_name, points: N},
          holes: holes_json, method: 'context', choices: current().map((a) => a.choice)};
}

function points_binary(budget) {
  const b = Math.min(Math.max(budget, 1000), N);
  const idx = [];
  for (let i = 0; i < b; ++i) idx.push(Math.floor((i * N) / b));
  const n = idx.length;
  const buffer = Buffer.alloc(n * 31);
  idx.forEach((k, i) => {
    for (let d = 0; d < 3; ++d) {
      buffer.writeFloatLE(cloud.positions[k][d], 12 * i + 4 * d);
      buffer.writeUInt8(cloud.colors ? cloud.colors[k][d] : 180, 12 * n + 3 * i + d);
      buffer.writeFloatLE(cloud.normals ? cloud.normals[k][d] : 0, 15 * n + 12 * i + 4 * d);
    }
    buffer.writeUInt32LE(k, 27 * n + 4 * i);
  });
  return {buffer, n};
}

function select(body) {
  if (!body || !Array.isArray(body.curve) || body.curve.length < 3) throw new BadRequest('curve needs at least 3 points');
  const combine = body.combine ?? 'replace';
  if (!['replace', 'union', 'subtract'].includes(combine)) throw new BadRequest(`bad combine "${combine}"`);
  const previous = body.selection ?? [];
  check_indices(previous, 'selection');
  const c = centroid(body.curve);
  const r = Math.max(...body.curve.map((p) => norm(sub(p, c))));
  const inside = new Set(patch_of(c, r));
  let result;
  if (combine === 'replace') result = [...inside];
  else if (combine === 'union') result = [...new Set([...previous, ...inside])];
  else result = previous.filter((i) => !inside.has(i));
  result.sort((a, b) => a - b);
  return {selection: result, components: 1, band_points: body.curve.length * 3};
}

// ---------------------------------------------------------------- HTTP

const MIME = {'.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
              '.css': 'text/css; charset=utf-8'};
function static_file(url_path) {
  let file = null;
  if (url_path === '/' || url_path === '/index.html') file = path.join(web, 'index.html');
  else if (url_path.startsWith('/three/addons/')) file = path.join(web, 'node_modules/three/examples/jsm', url_path.slice(14));
  else if (url_path.startsWith('/three/')) file = path.join(web, 'node_modules/three/build', url_path.slice(7));
  else if (/^\/(app\.js|style\.css|js\/[a-z_]+\.js)$/.test(url_path)) file = path.join(web, url_path);
  return file && fs.existsSync(file) ? file : null;
}

async function body_of(req) {
  let text = '';
  for await (const chunk of req) text += chunk;
  if (text === '') return undefined;
  try { return JSON.parse(text); } catch { throw new BadRequest('malformed JSON'); }
}

function route(method, url, body) {
  const p = url.pathname;
  const want = (m) => { if (method !== m) throw new BadRequest(`${method} not allowed on ${p}`, 405); };
  if (p === '/api/cloud') { want('GET'); return {file: file_name, points: N, has_colors: !!cloud.colors,
                                                  has_normals: !!cloud.normals, spacing, center, radius, budget: budget_default}; }
  if (p === '/api/holes') { want('GET'); const ids = new Set(current().map((a) => a.hole_id));
                            return {...holes_json, holes: holes.map((h) => ({...h, applied: ids.has(h.id)}))}; }
  const m = p.match(/^\/api\/holes\/(-?\d+)\/candidates$/);
  if (m) { want('GET'); const answer = candidates_of(hole_by_id(Number(m[1])));
           const top = Number(url.searchParams.get('top') ?? 8);
           return {...answer, geometry: answer.geometry.slice(0, top), color: answer.color.slice(0, top)}; }
  if (p === '/api/select') { want('POST'); return select(body); }
  if (p === '/api/preview') { want('POST'); return place(parse_choice(body)); }
  if (p === '/api/apply') {
    want('POST');
    const choice = parse_choice(body);
    if (fail_apply) throw new BadRequest(`fill of hole ${choice.hole.id} failed: mock failure`, 500);
    const placed = place(choice);
    const n = placed.positions.length / 3;
    const entry = {hole_id: choice.hole.id, method: choice.method, reason: '', points_added: n, choice: body,
                   added: {positions: placed.positions, colors: placed.colors, normals: new Array(3 * n).fill(0)}};
    undo_stack.push([...current().filter((a) => a.hole_id !== entry.hole_id), entry]);
    redo_stack = [];
    return {hole_id: entry.hole_id, method: entry.method, reason: entry.reason, points_added: n, added: entry.added, state: state()};
  }
  if (p === '/api/undo') { want('POST'); if (undo_stack.length < 2) throw new BadRequest('nothing to undo', 409);
                           redo_stack.push(undo_stack.pop()); return {state: state()}; }
  if (p === '/api/redo') { want('POST'); if (!redo_stack.length) throw new BadRequest('nothing to redo', 409);
                           undo_stack.push(redo_stack.pop()); return {state: state()}; }
  if (p === '/api/state') { want('GET'); return state(); }
  if (p === '/api/added') { want('GET'); return added(); }
  if (p === '/api/plan') { want('GET'); return plan(); }
  if (p === '/api/save') {
    want('POST');
    if (!output) throw new BadRequest('no --output given', 409);
    const plan_path = output.replace(/\.[^.\/]*$/, '') + '.plan.json';
    const a = added();
    fs.writeFileSync(output, `mock ply: ${N} input points + ${a.hole_ids.length} new\n`);
    fs.writeFileSync(plan_path, JSON.stringify(plan()));
    return {output, plan: plan_path, points: N + a.hole_ids.length};
  }
  throw new BadRequest(`no such path ${p}`, 404);
}

const server = http.createServer(async (req, res) => {
  const url = new URL(req.url, 'http://127.0.0.1');
  try {
    if (!url.pathname.startsWith('/api/')) {
      const file = static_file(url.pathname);
      if (!file) throw new BadRequest(`no such path ${url.pathname}`, 404);
      res.writeHead(200, {'Content-Type': MIME[path.extname(file)] ?? 'text/plain'});
      res.end(fs.readFileSync(file));
      return;
    }
    if (url.pathname === '/api/points') {
      const {buffer, n} = points_binary(Number(url.searchParams.get('budget') ?? budget_default));
      res.writeHead(200, {'Content-Type': 'application/octet-stream', 'X-Point-Count': String(n)});
      res.end(buffer);
      return;
    }
    const answer = route(req.method, url, await body_of(req));
    res.writeHead(200, {'Content-Type': 'application/json'});
    res.end(JSON.stringify(answer));
  } catch (e) {
    res.writeHead(e.status ?? 500, {'Content-Type': 'application/json'});
    res.end(JSON.stringify({error: e.message}));
  }
});

server.listen(port, '127.0.0.1', () => {
  console.log(`scanmend serve: http://127.0.0.1:${server.address().port}/`);
});
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => server.close(() => process.exit(0)));
