// End-to-end test of `scanmend serve` in headless chromium (issue 5): on the sample, select a
// hole, pick a candidate, mirror it, apply, undo, apply, save; the saved PLY has more points than
// the input, and `scanmend fill --plan` replays the saved plan to the same points. Then the other
// interactions: the keys and the handles move the patch, a curve drawn on the surface selects a
// region (replace, union, subtract) that serves as a source, and an error answer shows in the
// page. Screenshots go to $SCANMEND_E2E_ARTIFACTS.
//   node serve_e2e.mjs --cli build/apps/scanmend/scanmend --sample samples/chameleon_holes.ply
//        --holes samples/chameleon_holes.json --work <scratch folder>

import {spawnSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import * as b from './browser.mjs';
import {read_ply} from './ply.mjs';

function arg(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`missing ${name}`);
  return process.argv[i + 1];
}

const playwright = b.playwright_or_skip();
const cli = arg('--cli');
const sample = arg('--sample');
const holes = arg('--holes');
const work = arg('--work');
const shots = b.artifacts_dir();
fs.rmSync(work, {recursive: true, force: true});
fs.mkdirSync(work, {recursive: true});
const out = path.join(work, 'out.ply');
const plan = path.join(work, 'out.plan.json');
const replay = path.join(work, 'replay.ply');

const started = Date.now();
if (!fs.existsSync(cli)) {
  console.error(`FAIL: ${cli} does not exist (build the scanmend target first)`);
  process.exit(1);
}
let server;
try {
  server = await b.start_server(cli, ['serve', sample, '--holes', holes, '--port', '0', '--output', out]);
} catch (e) {
  console.error(`FAIL: scanmend serve did not start: ${e.message}`);
  process.exit(1);
}
const browser = await b.launch(playwright);
const problems = [];
let failed = false;
try {
  const page = await b.open_page(browser, server.url, problems);
  await b.idle(page);
  const data = () => page.evaluate(() => ({...document.body.dataset}));
  const message = async () => ({text: await page.textContent('#message'),
                                kind: await page.getAttribute('#message', 'data-kind')});
  const input = read_ply(sample);
  b.check((await page.locator('#holes tbody tr').count()) === 3, 'the page lists the 3 holes of the sample');
  b.check(Number((await data()).displayed) === input.vertices, 'all points of the small sample are displayed');
  await page.screenshot({path: path.join(shots, 'serve-01-loaded.png')});

  // Select a hole: its candidates are ranked, listed and previewed. The sample's holes differ:
  // work on the first with at least two geometry candidates; one with none says so.
  const with_candidates = [];
  const without = [];
  for (let id = 0; id < 3; ++id) {
    await page.click(`[data-testid=hole-row-${id}]`);
    await b.idle(page, 60000);
    const n = await page.locator('#geometry-candidates li[data-testid]').count();
    if (n >= 2) with_candidates.push(id);
    if (n === 0) {
      without.push(id);
      const m0 = await message();
      b.check(m0.kind === 'error' && /no geometry candidate/.test(m0.text),
              `hole ${id} has no geometry candidate, and the page says so (${m0.text})`);
    }
  }
  b.check(with_candidates.length > 0, `some hole has ranked geometry candidates (holes ${with_candidates})`);
  const hole = with_candidates[0];
  await page.click(`[data-testid=hole-row-${hole}]`);
  await b.idle(page, 60000);
  b.check(Number((await data()).previewPoints) > 0, `the aligned patch of hole ${hole} is previewed`);
  b.check(await page.isVisible('[data-testid=geometry-candidate-0].picked'), 'the best candidate is picked by default');

  // Pick the second candidate, mirror it (key M).
  const previews_before = Number((await data()).previews);
  await page.click('[data-testid=geometry-candidate-1]');
  await b.idle(page);
  b.check(await page.isVisible('[data-testid=geometry-candidate-1].picked'), 'candidate #1 is picked');
  b.check(Number((await data()).previews) > previews_before, 'picking a candidate re-requests the preview');
  await page.keyboard.press('m');
  await b.idle(page);
  b.check(JSON.parse((await data()).adjust).mirror === true, 'M mirrors the patch');
  await page.screenshot({path: path.join(shots, 'serve-02-mirrored-preview.png')});

  // Apply, undo, apply.
  await page.click('[data-testid=apply]');
  await b.idle(page, 60000);
  let m = await message();
  b.check(m.kind === 'info' && new RegExp(`Hole ${hole} filled`).test(m.text), `apply fills hole ${hole} (${m.text})`);
  b.check(/filled/.test(await page.textContent(`[data-testid=hole-state-${hole}]`)), 'the hole is listed as filled');
  const added_first = Number((await data()).addedPoints);
  b.check(added_first > 0, `the fill added points (${added_first})`);
  await page.click('[data-testid=undo]');
  await b.idle(page);
  b.check((await page.textContent(`[data-testid=hole-state-${hole}]`)) === 'open', 'undo reopens the hole');
  b.check(Number((await data()).addedPoints) === 0, 'undo removes the added points');
  b.check(!(await page.isDisabled('[data-testid=redo]')), 'redo is possible after undo');
  await page.click('[data-testid=apply]');
  await b.idle(page, 60000);
  b.check(Number((await data()).addedPoints) === added_first, 'applying the same choice again adds the same points');
  b.check(await page.isDisabled('[data-testid=redo]'), 'a new apply clears redo');
  await page.screenshot({path: path.join(shots, 'serve-03-applied.png')});

  // Save, then the CLI replays the plan to the same points.
  await page.click('[data-testid=save]');
  await b.idle(page);
  m = await message();
  b.check(/^Saved/.test(m.text), `save reports the files (${m.text})`);
  b.check(fs.existsSync(out) && fs.existsSync(plan), 'the PLY and the plan are written');
  const saved = read_ply(out);
  b.check(saved.vertices === input.vertices + added_first,
          `the saved PLY has the input's ${input.vertices} points and the ${added_first} new ones`);
  const plan_json = JSON.parse(fs.readFileSync(plan, 'utf8'));
  const choice = plan_json.choices.find((c) => c.hole_id === hole);
  b.check(plan_json.choices.length === 1 && choice.geometry.candidate_rank === 1 &&
          choice.geometry.adjust.mirror === true, `the plan records candidate #1, mirrored, for hole ${hole}`);
  const run = spawnSync(cli, ['fill', sample, '--plan', plan, '-o', replay], {encoding: 'utf8', timeout: 60000});
  b.check(run.status === 0, `scanmend fill --plan replays the plan (exit ${run.status} ${run.stderr.trim()})`);
  const replayed = read_ply(replay);
  b.check(replayed.vertices === saved.vertices, `the replay has the same vertex count (${replayed.vertices})`);
  b.check(replayed.data_header.join('\n') === saved.data_header.join('\n'), 'the replay has the same properties');
  b.check(replayed.body.equals(saved.body), `the replay's ${replayed.body.length} bytes of points are the saved ones, byte for byte`);

  // Download plan gives the same plan in the browser.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid=download-plan]')]);
  const downloaded = path.join(work, 'downloaded.plan.json');
  await download.saveAs(downloaded);
  b.check(JSON.stringify(JSON.parse(fs.readFileSync(downloaded, 'utf8'))) === JSON.stringify(plan_json),
          `Download plan gives the saved plan (${download.suggestedFilename()})`);

  // The keys and the handles, on another hole with candidates (not applied) if there is one.
  const other = with_candidates.find((id) => id !== hole) ?? hole;
  await page.click(`[data-testid=hole-row-${other}]`);
  await b.idle(page, 60000);
  for (const key of ['r', 'r', 'Shift+R', 'ArrowRight', 'ArrowUp', 'PageUp']) await page.keyboard.press(key);
  await b.idle(page);
  let adjust = JSON.parse((await data()).adjust);
  const s = await page.evaluate(() => window.scanmend.page.spacing);
  const near = (a, x) => Math.abs(a - x) < 1e-4 * Math.max(1, Math.abs(x));
  b.check(near(adjust.rotate_degrees, 5) && near(adjust.translate[0], s) && near(adjust.translate[1], s) &&
          near(adjust.translate[2], s), `R, R, Shift+R and the arrows turn by 5° and move by a spacing (${JSON.stringify(adjust)})`);
  const previews_keys = Number((await data()).previews);
  const handle = await page.evaluate(() => window.scanmend.handle_screen());
  b.check(handle !== null, 'the handles are shown on the patch');
  // The centre of the move handle drags the patch in the view plane.
  await page.mouse.move(handle.x, handle.y);
  await page.mouse.down();
  await page.mouse.move(handle.x + 20, handle.y + 10, {steps: 4});
  await page.mouse.move(handle.x + 40, handle.y + 20, {steps: 4});
  await page.mouse.up();
  await b.idle(page);
  adjust = JSON.parse((await data()).adjust);
  b.check(Math.hypot(adjust.translate[0] - s, adjust.translate[1] - s, adjust.translate[2] - s) > 0.5 * s,
          `dragging the handle moves the patch (${JSON.stringify(adjust.translate)})`);
  b.check(Number((await data()).previews) > previews_keys, 'releasing the handle re-requests the preview');
  await page.keyboard.press('0');
  await b.idle(page);
  b.check(JSON.parse((await data()).adjust).rotate_degrees === 0, '0 resets the adjustment');

  // A region drawn by hand: replace, union, subtract; then the source of a hole without
  // candidates when there is one (the case the paper's manual selection is for).
  const view = await page.locator('#viewport canvas').boundingBox();
  const centre = {x: view.x + view.width / 2, y: view.y + view.height / 2};
  // A circle of 24 clicks on the surface around c, and a Shift+click at c for the inside.
  const circle = async (c, r, combine) => {
    await page.selectOption('[data-testid=combine]', combine);
    await page.click('[data-testid=draw]');
    let hits = 0;
    for (let k = 0; k < 24; ++k) {
      const a = (2 * Math.PI * k) / 24;
      const x = c.x + r * Math.cos(a);
      const y = c.y + r * Math.sin(a);
      if (await page.evaluate(([x, y]) => window.scanmend.pick(x, y) !== null, [x, y])) {
        await page.mouse.click(x, y);
        hits += 1;
      }
    }
    await page.keyboard.down('Shift');
    await page.mouse.click(c.x, c.y);
    await page.keyboard.up('Shift');
    b.check(Number((await data()).curvePoints) === hits && hits >= 12, `${hits} curve points clicked on the surface`);
    await page.click('[data-testid=close-curve]');
    await b.idle(page);
    return Number((await data()).selection);
  };
  // Circles about a point of the surface near the middle of the view.
  let on_surface = null;
  for (let dy = 0; dy < 200 && !on_surface; dy += 10) {
    for (const y of [centre.y + dy, centre.y - dy]) {
      if (!on_surface && await page.evaluate(([x, y]) => window.scanmend.pick(x, y) !== null, [centre.x, y])) on_surface = {x: centre.x, y};
    }
  }
  b.check(on_surface !== null, 'a point of the surface is found in the view');
  const first = await circle(on_surface, 40, 'replace');
  b.check(first > 0 && first < input.vertices / 4, `a closed curve selects a region (${first} points)`);
  await page.screenshot({path: path.join(shots, 'serve-04-region.png')});
  // The second circle overlaps the first, towards the head (below it the legs leave gaps in
  // the surface that a curve would have to cross).
  const united = await circle({x: on_surface.x, y: on_surface.y - 30}, 40, 'union');
  b.check(united > first && united < input.vertices / 4, `union grows the selection (${first} → ${united})`);
  const cut = await circle({x: on_surface.x, y: on_surface.y - 30}, 30, 'subtract');
  b.check(cut < united, `subtract shrinks it (${united} → ${cut})`);
  const target = without[0] ?? other;
  await page.click(`[data-testid=hole-row-${target}]`);
  await b.idle(page, 60000);
  await page.click('[data-testid=use-region-geometry]');
  await b.idle(page, 60000);
  b.check(/drawn region/.test(await page.textContent('[data-testid=source-summary]')), 'the region is the geometry source');
  m = await message();
  b.check(m.kind !== 'error' && Number((await data()).previewPoints) > 0,
          `the region's patch is previewed on hole ${target} (${m.text})`);
  await page.screenshot({path: path.join(shots, 'serve-05-region-preview.png')});

  // The smooth method on hole 0, undone with Ctrl+Z, redone with Ctrl+Y.
  await page.click('[data-testid=hole-row-0]');
  await b.idle(page, 60000);
  await page.selectOption('[data-testid=method]', 'smooth');
  await page.click('[data-testid=apply]');
  await b.idle(page, 60000);
  m = await message();
  b.check(/^Hole 0 filled by the smooth method/.test(m.text), `the smooth method fills hole 0 (${m.text})`);
  await page.keyboard.press('Control+z');
  await b.idle(page);
  b.check((await page.textContent('[data-testid=hole-state-0]')) === 'open', 'Ctrl+Z undoes it');
  await page.keyboard.press('Control+y');
  await b.idle(page);
  b.check(/filled \(smooth/.test(await page.textContent('[data-testid=hole-state-0]')), 'Ctrl+Y redoes it');

  b.check(problems.length === 0, `no page errors (${problems.join('; ')})`);

  // An error answer shows in the page: nothing to redo (409).
  await page.keyboard.press('Control+y');
  await b.idle(page);
  m = await message();
  b.check(m.kind === 'error' && /^Redo failed: /.test(m.text), `a 409 answer shows as an error (${m.text})`);
  await page.screenshot({path: path.join(shots, 'serve-06-error.png')});
} catch (e) {
  failed = true;
  console.error(`FAIL: ${e.message}`);
  if (problems.length) console.error(problems.join('\n'));
} finally {
  await browser.close();
  const code = await b.stop_server(server.child);
  console.log(`server exited with ${code}; stderr: ${server.stderr().trim().slice(-500)}`);
}
console.log(`e2e_serve: ${failed ? 'FAILED' : 'passed'} in ${((Date.now() - started) / 1000).toFixed(1)} s wall`);
process.exit(failed ? 1 : 0);
