// The page of `scanmend serve` (paper §5.3 and §6.1: the user chooses the holes, the source
// patches and their placement). It holds the interactive state — the current hole, the choices,
// the hand-drawn selection — and sends it with each request to the server, which keeps only the
// fill state (docs/web.md; the HTTP API in docs/serve.md).

import * as THREE from 'three';

import {api, ApiError, on_busy_change, while_busy} from './js/api.js';
import {decode_points} from './js/points_format.js';
import {Viewer, COLORS, make_points} from './js/viewer.js';
import {hole_rings, candidate_markers, curve_shape} from './js/overlays.js';
import {PatchEditor, identity_adjust} from './js/patch_editor.js';
import {frame_of_preview} from './js/hole_frame.js';

const $ = (id) => document.getElementById(id);

const page = {
  cloud: null,        // /api/cloud
  holes: [],          // /api/holes .holes
  spacing: 1,
  budget: 1000000,
  current: null,      // id of the hole in the side panel
  candidates: new Map(),  // hole id → /api/holes/{id}/candidates answer
  choices: new Map(),     // hole id → choice being edited (the HoleChoice JSON)
  frames: new Map(),      // hole id → {origin, u, v, w}
  state: {applied: [], can_undo: false, can_redo: false, total_added: 0},
  selection: [],      // sorted input indices of the hand-drawn region
  curve: {drawing: false, points: [], seed: null},
  preview_count: 0,
};

let viewer = null;
let editor = null;

// ---------------------------------------------------------------- messages

function show_message(text, kind = 'info') {
  const box = $('message');
  box.textContent = text;
  box.className = kind;
  box.hidden = false;
  box.dataset.kind = kind;
}

function clear_message() {
  const box = $('message');
  box.hidden = true;
  box.textContent = '';
  box.dataset.kind = '';
}

/// Runs an action; any failure becomes the page's error message (never an unhandled rejection).
async function run(label, action) {
  try {
    return await while_busy(action);
  } catch (e) {
    const text = e instanceof ApiError || e instanceof Error ? e.message : String(e);
    show_message(`${label} failed: ${text}`, 'error');
    console.warn(label, e);
    return undefined;
  }
}

// ---------------------------------------------------------------- choices

function new_choice(hole_id) {
  return {
    hole_id,
    method: null,
    geometry: {candidate_rank: 0, source_region: [], adjust: identity_adjust()},
    color: null,
  };
}

function choice_of(id) {
  if (!page.choices.has(id)) page.choices.set(id, new_choice(id));
  return page.choices.get(id);
}

function hole_of(id) { return page.holes.find((h) => h.id === id) ?? null; }

function applied_entry(id) { return page.state.applied.find((a) => a.hole_id === id) ?? null; }

// ---------------------------------------------------------------- holes panel

function render_holes() {
  const body = $('holes').querySelector('tbody');
  body.replaceChildren();
  for (const hole of page.holes) {
    const row = document.createElement('tr');
    row.dataset.testid = `hole-row-${hole.id}`;
    row.dataset.holeId = hole.id;
    if (hole.id === page.current) row.classList.add('current');
    const check = document.createElement('input');
    check.type = 'checkbox';
    check.dataset.testid = `hole-check-${hole.id}`;
    check.checked = hole.checked ?? true;
    check.addEventListener('click', (e) => e.stopPropagation());
    check.addEventListener('change', () => { hole.checked = check.checked; });
    const applied = applied_entry(hole.id);
    const cells = [check, String(hole.id), hole.radius.toPrecision(3), String(hole.boundary.length),
                   applied ? `filled (${applied.method}, +${applied.points_added})` : 'open'];
    cells.forEach((content, i) => {
      const td = document.createElement('td');
      if (typeof content === 'string') td.textContent = content; else td.append(content);
      if (i === 4) {
        td.dataset.testid = `hole-state-${hole.id}`;
        if (applied) td.classList.add('applied');
      }
      row.append(td);
    });
    row.addEventListener('click', () => select_hole(hole.id));
    body.append(row);
  }
}

function refresh_hole_overlays() {
  const all_rims = [];
  let current_rim = [];
  for (const hole of page.holes) {
    if (hole.id === page.current) current_rim = hole.boundary; else all_rims.push(...hole.boundary);
  }
  viewer.highlight('rims', all_rims, COLORS.rim, 1.5);
  viewer.highlight('rim-current', current_rim, COLORS.rim_current, 2.0);
  viewer.set_layer('rings', hole_rings(page.holes, page.current, COLORS));
}

function render_state() {
  $('undo').disabled = !page.state.can_undo;
  $('redo').disabled = !page.state.can_redo;
  for (const hole of page.holes) hole.applied = applied_entry(hole.id) !== null;
  document.body.dataset.applied = page.state.applied.map((a) => a.hole_id).join(',');
  document.body.dataset.totalAdded = page.state.total_added;
  render_holes();
}

// ---------------------------------------------------------------- candidates

function render_candidates() {
  const id = page.current;
  const answer = page.candidates.get(id);
  const choice = choice_of(id);
  for (const channel of ['geometry', 'color']) {
    const list = $(`${channel}-candidates`);
    list.replaceChildren();
    const items = answer ? answer[channel] : [];
    const patch = channel === 'geometry' ? choice.geometry : choice.color;
    // The colour channel follows the automatic choice until the user picks.
    const picked = patch && patch.source_region.length === 0 ? patch.candidate_rank : null;
    for (const c of items) {
      const li = document.createElement('li');
      li.dataset.testid = `${channel}-candidate-${c.rank}`;
      li.textContent = `#${c.rank} · score ${c.score.toFixed(3)} · ${c.patch_points} pts · ` +
                       `${c.rotation.toFixed(0)}°${c.mirrored ? ' · mirrored' : ''}`;
      if (c.rank === picked) li.classList.add('picked');
      li.addEventListener('click', () => pick_candidate(channel, c.rank));
      list.append(li);
    }
    if (answer && items.length === 0) {
      const li = document.createElement('li');
      li.textContent = channel === 'color' && !page.cloud.has_colors ? 'none (the scan has no colours)' : 'none';
      list.append(li);
    }
  }
  const g = choice.geometry;
  const source = (p) => (p === null ? 'automatic'
      : p.source_region.length > 0 ? `drawn region (${p.source_region.length} points)`
      : `candidate #${p.candidate_rank}`);
  $('source-summary').textContent = `Geometry: ${source(g)} · colour: ${source(choice.color)}`;
  render_adjust();
  refresh_candidate_markers();
}

function refresh_candidate_markers() {
  const answer = page.candidates.get(page.current);
  const hole = hole_of(page.current);
  if (!answer || !hole) {
    viewer.set_layer('geometry-candidates', null);
    viewer.set_layer('color-candidates', null);
    return;
  }
  const choice = choice_of(page.current);
  const size = Math.max(1.2 * viewer.cloud.display_spacing, 0.08 * hole.radius);
  // The candidate's own normal when its centre is displayed, else the hole's.
  const normal_of = (c) => viewer.normal_of(c.center_index) ?? hole.normal;
  const g_rank = choice.geometry.source_region.length === 0 ? choice.geometry.candidate_rank : -1;
  viewer.set_layer('geometry-candidates',
                   candidate_markers(answer.geometry, g_rank, size, COLORS.geometry_candidate,
                                     COLORS.picked, answer.context_radius, normal_of));
  const c_rank = choice.color && choice.color.source_region.length === 0 ? choice.color.candidate_rank : -1;
  viewer.set_layer('color-candidates',
                   candidate_markers(answer.color, c_rank, 0.8 * size, COLORS.color_candidate,
                                     COLORS.picked, 0, normal_of));
}

async function select_hole(id) {
  page.current = id;
  $('hole-section').hidden = false;
  $('hole-id').textContent = String(id);
  document.body.dataset.currentHole = id;
  const choice = choice_of(id);
  $('method').value = choice.method ?? '';
  editor.hide();
  render_holes();
  refresh_hole_overlays();
  render_candidates();
  if (!page.candidates.has(id)) {
    $('activity').textContent = `ranking the candidates of hole ${id}…`;
    const answer = await run(`Candidates of hole ${id}`, () => api.candidates(id));
    $('activity').textContent = '';
    if (!answer) return;
    page.candidates.set(id, answer);
    if (page.current !== id) return;
    render_candidates();
  }
  await request_preview();
}

async function pick_candidate(channel, rank) {
  const choice = choice_of(page.current);
  if (channel === 'geometry') {
    // The adjustment is relative to that source's alignment: a new source starts from zero.
    choice.geometry = {candidate_rank: rank, source_region: [], adjust: identity_adjust()};
  } else {
    choice.color = {candidate_rank: rank, source_region: [], adjust: identity_adjust()};
  }
  render_candidates();
  if (channel === 'geometry') await request_preview();
}

// ---------------------------------------------------------------- preview and placement

function render_adjust() {
  const a = choice_of(page.current).geometry.adjust;
  const t = a.translate.map((x) => x.toFixed(2)).join(', ');
  $('adjust-summary').textContent =
      `turn ${a.rotate_degrees.toFixed(1)}° · move (${t}) · ${a.mirror ? 'mirrored' : 'not mirrored'}`;
  $('mirror').classList.toggle('active', a.mirror);
  $('mode-translate').classList.toggle('active', editor.mode === 'translate');
  $('mode-rotate').classList.toggle('active', editor.mode === 'rotate');
  document.body.dataset.adjust = JSON.stringify(a);
}

// Only the newest request matters: while one preview is on its way, later changes wait and
// only the last of them is sent.
let preview_running = false;
let preview_again = false;

async function request_preview() {
  if (page.current === null) return;
  if (preview_running) {
    preview_again = true;
    return;
  }
  preview_running = true;
  await while_busy(async () => {
    do {
      preview_again = false;
      const id = page.current;
      const choice = structuredClone(choice_of(id));
      if ((choice.method ?? '') === 'smooth') {
        editor.hide();
        break;
      }
      const answer = await run(`Preview of hole ${id}`, async () => {
        if (!page.frames.has(id)) page.frames.set(id, await frame_of_preview(api, choice, hole_of(id)));
        return api.preview(choice);
      });
      if (!answer || page.current !== id) continue;
      // A preview that works now makes an earlier preview's error stale.
      if ($('message').dataset.kind === 'error' && $('message').textContent.startsWith('Preview of hole')) {
        clear_message();
      }
      if (answer.frame) page.frames.set(id, answer.frame);
      editor.set_frame(page.frames.get(id));
      editor.show(answer, choice_of(id).geometry.adjust, 1.6 * page.spacing);
      page.preview_count += 1;
      document.body.dataset.previews = page.preview_count;
      document.body.dataset.previewPoints = answer.positions.length / 3;
    } while (preview_again);
  }).finally(() => {
    preview_running = false;
  });
}

function change_adjust(update) {
  if (page.current === null) return;
  const adjust = choice_of(page.current).geometry.adjust;
  Object.assign(adjust, update);
  adjust.rotate_degrees = Math.round((((adjust.rotate_degrees + 540) % 360) - 180) * 1000) / 1000;
  if (editor.visible) editor.set_pose(adjust);
  render_adjust();
  request_preview();
}

function toggle_mirror() {
  if (page.current === null) return;
  const adjust = choice_of(page.current).geometry.adjust;
  editor.mirror_locally();
  change_adjust({mirror: !adjust.mirror});
}

function step_adjust(du, dv, dw, ddeg) {
  if (page.current === null) return;
  const a = choice_of(page.current).geometry.adjust;
  const s = page.spacing;
  change_adjust({
    translate: [a.translate[0] + du * s, a.translate[1] + dv * s, a.translate[2] + dw * s],
    rotate_degrees: a.rotate_degrees + ddeg,
  });
}

// ---------------------------------------------------------------- apply, undo, redo, save

function show_added(hole_id, added) {
  const name = `added-${hole_id}`;
  if (!added || added.positions.length === 0) {
    viewer.set_layer(name, null);
    return;
  }
  const object = make_points(added.positions, added.colors, 1.4 * page.spacing, null);
  viewer.set_layer(name, object);
}

async function redraw_added() {
  const all = await api.added();
  const by_hole = new Map();
  const n = all.hole_ids.length;
  for (let i = 0; i < n; ++i) {
    const id = all.hole_ids[i];
    if (!by_hole.has(id)) by_hole.set(id, {positions: [], colors: []});
    const entry = by_hole.get(id);
    entry.positions.push(all.positions[3 * i], all.positions[3 * i + 1], all.positions[3 * i + 2]);
    if (all.colors.length === 3 * n) entry.colors.push(all.colors[3 * i], all.colors[3 * i + 1], all.colors[3 * i + 2]);
  }
  for (const name of [...viewer.layers.keys()]) {
    if (name.startsWith('added-') && !by_hole.has(Number(name.slice(6)))) viewer.set_layer(name, null);
  }
  for (const [id, entry] of by_hole) show_added(id, entry);
  document.body.dataset.addedPoints = n;
}

async function apply_choice(choice) {
  const answer = await api.apply(choice);
  page.state = answer.state;
  show_added(answer.hole_id, answer.added);
  document.body.dataset.addedPoints = answer.state.total_added;
  render_state();
  const how = answer.reason ? ` (${answer.reason})` : '';
  if (answer.points_added === 0) {
    show_message(`Hole ${answer.hole_id}: the ${answer.method} fill added no points${how}.`, 'error');
  } else {
    show_message(`Hole ${answer.hole_id} filled by the ${answer.method} method: ` +
                 `${answer.points_added} points added${how}.`);
  }
  return answer;
}

async function apply_current() {
  if (page.current === null) return;
  const choice = structuredClone(choice_of(page.current));
  await run(`Fill of hole ${page.current}`, async () => {
    await apply_choice(choice);
    editor.hide();
  });
}

async function fill_checked() {
  const ids = page.holes.filter((h) => h.checked ?? true).map((h) => h.id);
  if (ids.length === 0) {
    show_message('No hole is checked.', 'error');
    return;
  }
  for (const id of ids) {
    const ok = await run(`Fill of hole ${id}`, () => apply_choice(structuredClone(choice_of(id))));
    if (!ok) return;
  }
  editor.hide();
  show_message(`Filled holes ${ids.join(', ')}: ${page.state.total_added} points added in all.`);
}

async function undo_redo(which) {
  await run(which === 'undo' ? 'Undo' : 'Redo', async () => {
    const answer = which === 'undo' ? await api.undo() : await api.redo();
    page.state = answer.state;
    render_state();
    await redraw_added();
    show_message(which === 'undo' ? 'Undone.' : 'Redone.');
  });
}

async function save() {
  await run('Save', async () => {
    const answer = await api.save();
    show_message(`Saved ${answer.output} (${answer.points} points) and the plan ${answer.plan}.`);
    document.body.dataset.saved = answer.output;
  });
}

async function download_plan() {
  await run('Plan download', async () => {
    const plan = await api.plan();
    const blob = new Blob([JSON.stringify(plan, null, 1)], {type: 'application/json'});
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    const base = (page.cloud?.file ?? 'scan').replace(/\.[^.]*$/, '');
    a.download = `${base}.plan.json`;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
}

// ---------------------------------------------------------------- hand-drawn region (§5.3)

function render_curve() {
  const c = page.curve;
  viewer.set_layer('curve', curve_shape(c.points, false, COLORS.curve, c.seed, COLORS.seed, viewer.cloud.display_spacing));
  // While drawing, clicks are for the curve: the patch's handles rest.
  editor.controls.enabled = !c.drawing;
  editor.helper.visible = editor.visible && !c.drawing;
  $('draw').classList.toggle('active', c.drawing);
  $('viewport').classList.toggle('drawing', c.drawing);
  $('close-curve').disabled = c.points.length < 3;
  $('cancel-curve').disabled = !c.drawing && c.points.length === 0;
  document.body.dataset.curvePoints = c.points.length;
}

function start_drawing() {
  page.curve = {drawing: true, points: [], seed: null};
  render_curve();
  show_message('Click points on the surface around the region; Shift+click marks a point inside; Close when done.');
}

function cancel_curve() {
  page.curve = {drawing: false, points: [], seed: null};
  render_curve();
}

function render_selection() {
  const n = page.selection.length;
  viewer.highlight('selection', page.selection, COLORS.selection, 1.3);
  $('use-region-geometry').disabled = n === 0 || page.current === null;
  $('use-region-color').disabled = n === 0 || page.current === null;
  $('clear-selection').disabled = n === 0;
  document.body.dataset.selection = n;
}

async function close_curve() {
  const c = page.curve;
  if (c.points.length < 3) {
    show_message('A curve needs at least 3 points.', 'error');
    return;
  }
  const combine = $('combine').value;
  await run('Selection', async () => {
    const answer = await api.select({curve: c.points, seed: c.seed, combine,
                                     selection: combine === 'replace' ? [] : page.selection});
    page.selection = answer.selection;
    cancel_curve();
    render_selection();
    $('selection-summary').textContent =
        `${answer.selection.length} points selected (${combine}; ${answer.components} components, ` +
        `band ${answer.band_points} points).`;
    if (answer.selection.length === 0) show_message('The curve selected no points.', 'error');
    else clear_message();
  });
}

async function use_region(channel) {
  if (page.current === null || page.selection.length === 0) return;
  const choice = choice_of(page.current);
  const patch = {candidate_rank: 0, source_region: [...page.selection], adjust: identity_adjust()};
  if (channel === 'geometry') choice.geometry = patch; else choice.color = patch;
  render_candidates();
  if (channel === 'geometry') await request_preview();
}

// Clicks (not drags) on the cloud add curve points.
function install_picking() {
  const canvas = viewer.renderer.domElement;
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = {x: e.clientX, y: e.clientY}; });
  canvas.addEventListener('pointerup', (e) => {
    if (!down || e.button !== 0) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    down = null;
    if (moved > 4 || !page.curve.drawing || editor.dragging) return;
    const hit = viewer.pick(e.clientX, e.clientY);
    if (!hit) return;
    if (e.shiftKey) page.curve.seed = hit.position; else page.curve.points.push(hit.position);
    render_curve();
  });
}

// ---------------------------------------------------------------- keys and buttons

function install_keys() {
  window.addEventListener('keydown', (e) => {
    const tag = e.target.tagName;
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
    const ctrl = e.ctrlKey || e.metaKey;
    let handled = true;
    if (ctrl && (e.key === 'z' || e.key === 'Z')) undo_redo(e.shiftKey ? 'redo' : 'undo');
    else if (ctrl && (e.key === 'y' || e.key === 'Y')) undo_redo('redo');
    else if (ctrl) handled = false;
    else if (e.key === 'r') step_adjust(0, 0, 0, 5);
    else if (e.key === 'R') step_adjust(0, 0, 0, -5);
    else if (e.key === 'm' || e.key === 'M') toggle_mirror();
    else if (e.key === 'ArrowLeft') step_adjust(-1, 0, 0, 0);
    else if (e.key === 'ArrowRight') step_adjust(1, 0, 0, 0);
    else if (e.key === 'ArrowUp') step_adjust(0, 1, 0, 0);
    else if (e.key === 'ArrowDown') step_adjust(0, -1, 0, 0);
    else if (e.key === 'PageUp') step_adjust(0, 0, 1, 0);
    else if (e.key === 'PageDown') step_adjust(0, 0, -1, 0);
    else if (e.key === 't' || e.key === 'T') set_mode('translate');
    else if (e.key === 'e' || e.key === 'E') set_mode('rotate');
    else if (e.key === '0') change_adjust(identity_adjust());
    else if (e.key === 'Enter') apply_current();
    else if (e.key === 'd' || e.key === 'D') start_drawing();
    else if (e.key === 'c' || e.key === 'C') close_curve();
    else if (e.key === 'Escape') cancel_curve();
    else handled = false;
    if (handled) e.preventDefault();
  });
}

function set_mode(mode) {
  editor.set_mode(mode);
  if (page.current !== null) render_adjust();
}

function install_buttons() {
  $('undo').addEventListener('click', () => undo_redo('undo'));
  $('redo').addEventListener('click', () => undo_redo('redo'));
  $('save').addEventListener('click', save);
  $('download-plan').addEventListener('click', download_plan);
  $('fill-checked').addEventListener('click', fill_checked);
  $('preview').addEventListener('click', request_preview);
  $('mode-translate').addEventListener('click', () => set_mode('translate'));
  $('mode-rotate').addEventListener('click', () => set_mode('rotate'));
  $('mirror').addEventListener('click', toggle_mirror);
  $('reset-adjust').addEventListener('click', () => change_adjust(identity_adjust()));
  $('apply').addEventListener('click', apply_current);
  $('draw').addEventListener('click', start_drawing);
  $('close-curve').addEventListener('click', close_curve);
  $('cancel-curve').addEventListener('click', cancel_curve);
  $('use-region-geometry').addEventListener('click', () => use_region('geometry'));
  $('use-region-color').addEventListener('click', () => use_region('color'));
  $('clear-selection').addEventListener('click', () => {
    page.selection = [];
    render_selection();
    $('selection-summary').textContent = 'No region selected.';
  });
  $('method').addEventListener('change', () => {
    if (page.current === null) return;
    choice_of(page.current).method = $('method').value || null;
    request_preview();
  });
  $('budget').addEventListener('change', () => run('Loading the points', () => load_points(Number($('budget').value))));
}

// ---------------------------------------------------------------- loading

async function load_points(budget) {
  const {buffer, headers} = await api.points(budget);
  const points = decode_points(buffer, headers.get('X-Point-Count'));
  const first = viewer.cloud === null;
  viewer.set_cloud(points, page.spacing, page.cloud.points, first);
  document.body.dataset.displayed = points.count;
  $('status').textContent = `${points.count.toLocaleString('en')} of ` +
                            `${page.cloud.points.toLocaleString('en')} points shown`;
  refresh_hole_overlays();
  render_selection();
  if (page.current !== null) refresh_candidate_markers();
}

function choose_budget(cloud_budget) {
  const select = $('budget');
  const wanted = Math.min(cloud_budget, 1000000);
  if (![...select.options].some((o) => Number(o.value) === wanted)) {
    const option = document.createElement('option');
    option.value = String(wanted);
    option.textContent = wanted.toLocaleString('en');
    select.append(option);
  }
  select.value = String(wanted);
  return wanted;
}

async function main() {
  on_busy_change((busy) => { document.body.dataset.busy = busy ? '1' : '0'; });
  viewer = new Viewer($('viewport'));
  editor = new PatchEditor(viewer, (pose) => change_adjust(pose));
  install_buttons();
  install_keys();
  install_picking();
  const loaded = await run('Loading the scan', async () => {
    page.cloud = await api.cloud();
    page.spacing = page.cloud.spacing;
    $('file-name').textContent = `${page.cloud.file} · ${page.cloud.points.toLocaleString('en')} points`;
    document.title = `scanmend · ${page.cloud.file}`;
    const budget = choose_budget(page.cloud.budget);
    const holes = await api.holes();
    page.holes = holes.holes;
    page.state = await api.state();
    await load_points(budget);
    render_state();
    await redraw_added();
    return true;
  });
  if (loaded && page.holes.length === 0) show_message('No holes were detected in this scan.');
  document.body.dataset.ready = loaded ? '1' : 'failed';
  document.body.dataset.busy = '0';
}

// Hooks for the end-to-end tests (tests/e2e): where an input point is on the screen, and the
// page's state.
window.scanmend = {
  page,
  get viewer() { return viewer; },
  screen_of_index(index) {
    const p = viewer.position_of(index);
    return p ? viewer.screen_of(p) : null;
  },
  screen_of(p) { return viewer.screen_of(p); },
  pick(x, y) { return viewer.pick(x, y); },
  handle_screen() {
    if (!editor.visible) return null;
    const p = editor.pivot.getWorldPosition(new THREE.Vector3());
    return viewer.screen_of([p.x, p.y, p.z]);
  },
};

main();
