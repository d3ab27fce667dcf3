// Offline use and installability: the web app manifest, and the service worker (www/sw.js)
// that keeps the page, its modules and the wasm so the studio works with no network.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { setup, open, score, root, url } from './harness.mjs';

const browserOf = setup();
const precache = join(root, 'www', 'pkg', 'precache.js');

/** Waits until the page is controlled by the service worker (its first install claims it). */
const controlled = (page) => page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 30000 });
const cacheNames = (page) => page.evaluate(() => caches.keys());
const buildOf = (text) => /self\.BUILD = '([^']+)'/.exec(text)[1];

test('the manifest is linked, parses and names icons that the server has', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const m = await page.evaluate(async () => {
    const link = document.querySelector('link[rel="manifest"]');
    const res = await fetch(link.href);
    const json = JSON.parse(await res.text());
    const icons = [];
    for (const i of json.icons) {
      const r = await fetch(new URL(i.src, link.href));
      icons.push({ ...i, ok: r.ok, type_served: r.headers.get('content-type') });
    }
    return { json, icons };
  });
  assert.equal(m.json.name, 'Mileage Studio');
  assert.equal(m.json.display, 'standalone');
  assert.equal(m.json.start_url, './');
  assert.ok(m.icons.some((i) => i.sizes === '512x512'), 'a 512 px icon');
  assert.ok(m.icons.some((i) => i.sizes === '192x192'), 'a 192 px icon');
  for (const i of m.icons) {
    assert.ok(i.ok, `icon ${i.src} served`);
    assert.equal(i.type_served.split(';')[0], i.type, `icon ${i.src} type`);
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('once opened, the studio opens and simulates with no network', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await controlled(page);
  // One cache, named after this build's id.
  assert.deepEqual(await cacheNames(page), [`mileage-studio-${buildOf(readFileSync(precache, 'utf8'))}`]);
  await ctx.setOffline(true);
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  // An address the cache does not hold (a query) still opens the page offline.
  await page.goto(`${url}?from=home-screen`);
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  const before = await score(page);
  assert.match(before, /km\/m³/);
  // A mass edit simulates a lap (in wasm, from the cache).
  await page.evaluate(() => { window.studioTest.runs = 0; });
  await page.fill('#f-vehicle-vehicle_mass_kg', '131');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  assert.ok(await page.evaluate(() => window.studioTest.runs) >= 1, 'a lap was simulated');
  assert.notEqual(await score(page), before);
  // The worker (its script and the wasm it imports) runs offline too: a study finishes.
  // One seed per point: this test is not about the seeds' spread (tests/e2e/studies.test.mjs is), and CI stays quick.
  await page.fill('#study-seeds', '1');
  await page.selectOption('#study-name', 'breakdown');
  await page.click('#study-run');
  await page.waitForSelector('#study-csv:not([disabled])', { timeout: 120000 });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a new build replaces the cache: the page offers it and the old cache is deleted', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await controlled(page);
  const original = readFileSync(precache, 'utf8');
  const oldBuild = buildOf(original);
  const newBuild = `${oldBuild.slice(0, 8)}00000000`;
  try {
    // What scripts/web-version writes after a file changed: another build id.
    writeFileSync(precache, original.replace(oldBuild, newBuild));
    await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update());
    await page.waitForSelector('#update:not([hidden])', { timeout: 30000 });
    mkdirSync(join(root, 'target', 'e2e'), { recursive: true });
    await page.screenshot({ path: join(root, 'target', 'e2e', 'offline-update.png') });
    // Until the user chooses, the page keeps its build's cache (the new one is filled).
    assert.deepEqual((await cacheNames(page)).sort(), [`mileage-studio-${oldBuild}`, `mileage-studio-${newBuild}`].sort());
    await Promise.all([page.waitForNavigation(), page.click('#update-use')]);
    await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
    assert.deepEqual(await cacheNames(page), [`mileage-studio-${newBuild}`]);
    assert.equal(await page.isHidden('#update'), true);
  } finally {
    writeFileSync(precache, original);
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});
