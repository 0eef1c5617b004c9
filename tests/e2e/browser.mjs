// Shared pieces of the end-to-end tests: Debian's chromium driven by playwright-core (from
// web/node_modules), a server process started and awaited on its "scanmend serve: URL" line,
// waits on the page's idle flag, and the SKIP exit code CTest maps to a skipped test.

import {spawn} from 'node:child_process';
import fs from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

export const here = path.dirname(fileURLToPath(import.meta.url));
export const root = path.resolve(here, '../..');
export const SKIP = 77;  // SKIP_RETURN_CODE in tests/e2e/tests.cmake

export const chromium_path = process.env.SCANMEND_CHROMIUM ?? '/usr/bin/chromium';

/// playwright-core's chromium launcher, or exits with SKIP (with the reason) when chromium or
/// web/node_modules is missing.
export function playwright_or_skip() {
  if (!fs.existsSync(chromium_path)) {
    console.log(`SKIP: ${chromium_path} is not installed (run scripts/install-deps)`);
    process.exit(SKIP);
  }
  const require = createRequire(path.join(root, 'web/package.json'));
  try {
    return require('playwright-core');
  } catch {
    console.log('SKIP: web/node_modules has no playwright-core (run scripts/install-deps)');
    process.exit(SKIP);
  }
}

/// Starts `command args` and resolves with {child, url} once it prints its serve line; rejects
/// when it exits first or takes longer than `timeout_ms`.
export function start_server(command, args, timeout_ms = 30000) {
  return new Promise((resolve, reject) => {
    const child = spawn(command, args, {stdio: ['ignore', 'pipe', 'pipe']});
    let out = '';
    let err = '';
    const timer = setTimeout(() => {
      child.kill('SIGTERM');
      reject(new Error(`no serve line within ${timeout_ms} ms; stdout: ${out} stderr: ${err}`));
    }, timeout_ms);
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/scanmend serve: (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) {
        clearTimeout(timer);
        resolve({child, url: m[1], stderr: () => err});
      }
    });
    child.stderr.on('data', (chunk) => { err += chunk; });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`server exited (${code}) before serving; stderr: ${err}`));
    });
  });
}

/// Stops the server (SIGTERM, then SIGKILL after 10 s) and resolves with its exit code or signal.
export function stop_server(child) {
  return new Promise((resolve) => {
    if (child.exitCode !== null || child.signalCode !== null) return resolve(child.exitCode ?? child.signalCode);
    const timer = setTimeout(() => child.kill('SIGKILL'), 10000);
    child.once('exit', (code, signal) => {
      clearTimeout(timer);
      resolve(code ?? signal);
    });
    child.kill('SIGTERM');
  });
}

export async function launch(playwright) {
  return playwright.chromium.launch({
    executablePath: chromium_path,
    headless: true,
    // CI runs as root; WebGL through SwiftShader, as headless has no GPU.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--ignore-gpu-blocklist'],
  });
}

/// Opens `url` in a fresh page; collects console errors and failed requests into `problems`.
export async function open_page(browser, url, problems) {
  const context = await browser.newContext({viewport: {width: 1280, height: 800}, acceptDownloads: true});
  const page = await context.newPage();
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  // The browser logs every error answer as a failed resource; the tests provoke some (400,
  // 409, 500) and check the page's message instead. A missing file (404) stays a problem.
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (/Failed to load resource: the server responded with a status of (400|405|409|500)/.test(m.text())) return;
    problems.push(`console: ${m.text()}`);
  });
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready !== '0', null, {timeout: 30000});
  const ready = await page.evaluate(() => document.body.dataset.ready);
  if (ready !== '1') throw new Error(`the page did not load: ${await page.textContent('#message')}`);
  return page;
}

/// Waits until no API call is in flight and the page has had a frame to draw.
export async function idle(page, timeout = 30000) {
  await page.waitForFunction(() => document.body.dataset.busy === '0', null, {timeout});
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

export function check(condition, what) {
  if (!condition) throw new Error(`check failed: ${what}`);
  console.log(`ok - ${what}`);
}

export function artifacts_dir() {
  const dir = process.env.SCANMEND_E2E_ARTIFACTS ?? path.join(root, 'build/test-artifacts/e2e');
  fs.mkdirSync(dir, {recursive: true});
  return dir;
}
