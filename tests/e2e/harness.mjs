// The shared harness of the end-to-end tests: a static server over www/, Debian's Chromium
// driven by playwright-core, and small helpers. Each `*.test.mjs` file calls `setup()` once.
import { before, after } from 'node:test';
import { spawn } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
/** The repository's root folder. */
export const root = join(here, '..', '..');
/** The shipped tracks. */
export const tracks = join(root, 'tracks');
const port = 18000 + Math.floor(Math.random() * 1000) + (process.pid % 997);
/** The page's address on the local server. */
export const url = `http://127.0.0.1:${port}/`;

/** Starts Debian's Chromium headless. */
export const launch = () => chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'],
});

const state = { server: null, browser: null };
/** Registers the before/after hooks (server + browser); returns a getter for the browser. */
export function setup() {
  before(async () => {
    state.server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', join(root, 'www')], { stdio: 'ignore' });
    for (let i = 0; i < 50; i++) {
      try { await fetch(url); break; } catch { await new Promise((r) => setTimeout(r, 100)); }
    }
    state.browser = await launch();
  });
  after(async () => { await state.browser?.close(); state.server?.kill(); });
  return () => state.browser;
}

/** Opens the page in a context, collecting console errors and off-origin requests. */
export async function open(context) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith(url)) errors.push(`request off origin: ${r.url()}`); });
  await page.goto(url);
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  return { page, errors };
}
/** The score's text as the page shows it. */
export const score = (page) => page.locator('[data-key="score"]').textContent();

// Page pixel of a lap position on the map or the strip (from the page's own transform).
export const at = (page, id, x_m) => page.evaluate(([id, x]) => window.studioTest.pixel(id, x), [id, x_m]);
export const strategy = (page) => page.evaluate(() => window.studioTest.strategy());
export async function drag(page, from, to, steps = 8, pauseMs = 0) {
  await page.mouse.move(from.x, from.y); await page.mouse.down();
  for (let k = 1; k <= steps; k++) {
    await page.mouse.move(from.x + (to.x - from.x) * k / steps, from.y + (to.y - from.y) * k / steps);
    if (pauseMs) await page.waitForTimeout(pauseMs);
  }
  await page.mouse.up();
}

