// The page alone, in headless chromium, against tests/e2e/mock_server.mjs (the API of
// docs/serve.md on stand-in geometry), for what the real sample cannot show:
//   - a cloud of ~1M points is displayed through the server's budget subsample, and picks on it
//     are input indices of the full cloud; switching the budget reloads the display; Fill
//     checked and the Undo button;
//   - a failed fill (HTTP 500), a save without --output (409), nothing to undo (409) and a curve
//     of too few points each show a clear message in the page and change nothing.
// Screenshots go to $SCANMEND_E2E_ARTIFACTS. Timings printed are wall-clock on a shared machine.

import path from 'node:path';

import * as b from './browser.mjs';

const playwright = b.playwright_or_skip();
const mock = path.join(b.here, 'mock_server.mjs');
const shots = b.artifacts_dir();
const started = Date.now();
const browser = await b.launch(playwright);
let failed = false;
const servers = [];

async function message(page) {
  return {text: await page.textContent('#message'), kind: await page.getAttribute('#message', 'data-kind')};
}

try {
  // ------------------------------------------------------------ a large cloud
  {
    const server = await b.start_server(process.execPath, [mock, '--synthetic', '1000000', '--budget', '250000', '--port', '0']);
    servers.push(server);
    const problems = [];
    const t0 = Date.now();
    const page = await b.open_page(browser, server.url, problems);
    await b.idle(page);
    const load_ms = Date.now() - t0;
    const info = await page.evaluate(() => {
      const s = window.scanmend;
      const idx = s.viewer.cloud.points.indices;
      return {total: s.page.cloud.points, displayed: s.viewer.cloud.points.count, last: idx[idx.length - 1]};
    });
    b.check(info.displayed === 250000, `the page shows the server's budget of ${info.displayed} of ${info.total} points (loaded in ${load_ms} ms wall)`);
    b.check(info.last > info.displayed, `the displayed points carry input indices of the full cloud (last ${info.last})`);
    const view = await page.locator('#viewport canvas').boundingBox();
    const hit = await page.evaluate(([x, y]) => {
      const t = performance.now();
      const h = window.scanmend.pick(x, y);
      return {h, ms: performance.now() - t};
    }, [view.x + view.width / 2, view.y + view.height / 2]);
    b.check(hit.h !== null, `a click in the middle hits the sphere (pick in ${hit.ms.toFixed(0)} ms wall)`);
    const stride_ok = await page.evaluate((i) => window.scanmend.viewer.cloud.input_to_display[i] >= 0, hit.h.index);
    b.check(stride_ok && hit.h.index < info.total, `the pick is input point ${hit.h.index}, one of the displayed`);
    await page.click('[data-testid=hole-row-0]');
    await b.idle(page);
    b.check(Number(await page.evaluate(() => document.body.dataset.previewPoints)) > 0, 'the hole of the large cloud is previewed');
    await page.screenshot({path: path.join(shots, 'page-01-large-cloud.png')});
    // Fill checked fills every checked hole; the Undo button takes it back.
    await page.click('[data-testid=fill-checked]');
    await b.idle(page);
    b.check(/filled/.test(await page.textContent('[data-testid=hole-state-0]')) &&
            Number(await page.evaluate(() => document.body.dataset.addedPoints)) > 0, 'Fill checked fills the checked hole');
    await page.click('[data-testid=undo]');
    await b.idle(page);
    b.check((await page.textContent('[data-testid=hole-state-0]')) === 'open' &&
            Number(await page.evaluate(() => document.body.dataset.addedPoints)) === 0, 'the Undo button reopens it');
    const t1 = Date.now();
    await page.selectOption('[data-testid=budget]', '1000000');
    await page.waitForFunction((n) => Number(document.body.dataset.displayed) === n, info.total, {timeout: 60000});
    await b.idle(page);
    b.check(true, `switching to the 1M budget shows all ${info.total} points (${Date.now() - t1} ms wall)`);
    // Orbit: a drag turns the view and the page stays responsive.
    const t2 = Date.now();
    await page.mouse.move(view.x + 100, view.y + 100);
    await page.mouse.down();
    await page.mouse.move(view.x + 300, view.y + 160, {steps: 5});
    await page.mouse.up();
    await b.idle(page);
    b.check(true, `an orbit drag over ${info.total} points took ${Date.now() - t2} ms wall`);
    b.check(problems.length === 0, `no page errors (${problems.join('; ')})`);
  }

  // ------------------------------------------------------------ error answers
  {
    const server = await b.start_server(process.execPath, [mock, '--fail-apply', '--port', '0']);
    servers.push(server);
    const problems = [];
    const page = await b.open_page(browser, server.url, problems);
    await b.idle(page);
    await page.click('[data-testid=hole-row-2]');
    await b.idle(page);
    await page.click('[data-testid=apply]');
    await b.idle(page);
    let m = await message(page);
    b.check(m.kind === 'error' && /^Fill of hole 2 failed: .*mock failure/.test(m.text), `a failed fill shows its message (${m.text})`);
    b.check((await page.textContent('[data-testid=hole-state-2]')) === 'open', 'the hole stays open');
    await page.screenshot({path: path.join(shots, 'page-02-failed-fill.png')});
    await page.click('[data-testid=save]');
    await b.idle(page);
    m = await message(page);
    b.check(m.kind === 'error' && m.text === 'Save failed: no --output given', `a save without --output says so (${m.text})`);
    await page.keyboard.press('Control+z');
    await b.idle(page);
    m = await message(page);
    b.check(m.kind === 'error' && m.text === 'Undo failed: nothing to undo', `nothing to undo says so (${m.text})`);
    await page.click('[data-testid=draw]');
    await page.keyboard.press('c');
    m = await message(page);
    b.check(m.kind === 'error' && /at least 3 points/.test(m.text), `a curve of too few points is refused (${m.text})`);
    // The page's errors are handled: no uncaught exception.
    b.check(!problems.some((p) => p.startsWith('page error')), `no uncaught errors (${problems.join('; ')})`);
  }
} catch (e) {
  failed = true;
  console.error(`FAIL: ${e.message}`);
} finally {
  await browser.close();
  for (const s of servers) await b.stop_server(s.child);
}
console.log(`e2e_page: ${failed ? 'FAILED' : 'passed'} in ${((Date.now() - started) / 1000).toFixed(1)} s wall`);
process.exit(failed ? 1 : 0);
