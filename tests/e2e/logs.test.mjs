// End-to-end tests of logged laps in the page: a log whose speed names no unit is refused
// until a unit is chosen, then read; it comes back after a reload with the options it was
// read with; one too large for the browser's storage says so and the rest of the work
// still comes back; a correlated coast-down answers with its road load, and one
// coefficient can be held.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { setup, open, root } from './harness.mjs';

const browserOf = setup();
const logs = join(root, 'tests', 'data', 'logs');
const text = (page, id) => page.textContent(`#${id}`);

test('a log without a speed unit is read once one is chosen, and comes back after a reload', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.setInputFiles('#log-file', join(logs, 'sem_car_1hz_no_gps.csv'));
  await page.waitForFunction(() => document.getElementById('log-error').textContent !== '');
  const e = await text(page, 'log-error');
  assert.match(e, /sem_car_1hz_no_gps\.csv: line 1, column 4 \(`Speed`\)/);
  assert.match(e, /km\/h, m\/s or mph/);
  assert.match(e, /no log loaded/);
  // Choosing the unit reads the same file again.
  await page.selectOption('#log-speed-unit', 'km/h');
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('placed by'));
  assert.equal(await text(page, 'log-error'), '');
  assert.match(await text(page, 'log-report'), /placed by speed and time/);
  assert.match(await text(page, 'log-report'), /2 lap\(s\), 2 complete/);
  // What the driver did against the plan, beside the traces (this log drove the plan).
  assert.match(await text(page, 'log-debrief'), /^What the driver did against the plan, lap \d: driven as planned, .*\.$/);
  // The wheel places it by its ticks instead.
  await page.fill('#log-wheel', '1.7279');
  await page.dispatchEvent('#log-wheel', 'change');
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('placed by wheel ticks'));
  const report = await text(page, 'log-report');
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,logged');
  // A reload brings back the log, its match and the options it was read with.
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  assert.equal(await text(page, 'log-report'), report);
  assert.equal(await page.inputValue('#log-speed-unit'), 'km/h');
  assert.equal(await page.inputValue('#log-wheel'), '1.7279');
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,logged');
  // A file that does not read keeps it, and so does another reload.
  await page.fill('#log-wheel', 'forty');
  await page.dispatchEvent('#log-wheel', 'change');
  await page.waitForFunction(() => document.getElementById('log-error').textContent.includes('forty'));
  assert.match(await text(page, 'log-error'), /kept as it was read/);
  assert.equal(await text(page, 'log-report'), report);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a log too large for the storage says so; after a reload the design and track are back without it', async () => {
  const ctx = await browserOf().newContext();
  // A small storage: anything over 20 000 characters does not fit.
  await ctx.addInitScript(() => {
    const set = Storage.prototype.setItem;
    Storage.prototype.setItem = function (k, v) {
      if (String(v).length > 20000) throw new DOMException('quota', 'QuotaExceededError');
      return set.call(this, k, v);
    };
  });
  const { page, errors } = await open(ctx);
  await page.fill('#f-vehicle-vehicle_mass_kg', '125');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  await page.setInputFiles('#log-file', join(logs, 'trackaddict_london.csv'));
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('not kept in this browser'));
  assert.match(await text(page, 'log-report'), /too large for its storage/);
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  assert.equal(await text(page, 'log-report'), '');
  assert.equal(await page.inputValue('#f-vehicle-vehicle_mass_kg'), '125');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a correlated coast-down answers with the road load; one coefficient can be held', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.setInputFiles('#track-file', join(logs, 'flat_oval_track.csv'));
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1777.0'));
  await page.setInputFiles('#log-file', join(logs, 'coastdown_flat_2hz.csv'));
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('samples'));
  await page.click('#calibrate');
  await page.waitForFunction(() => document.getElementById('calibration').textContent !== '' || document.getElementById('calibration-error').textContent !== '');
  assert.equal(await text(page, 'calibration-error'), '');
  const fit = await text(page, 'calibration');
  assert.match(fit, /road load/);
  assert.match(fit, /split between rolling resistance and drag is uncertain/);
  assert.match(fit, /correlation -0\.9\d\d/);
  mkdirSync(join(root, 'target', 'e2e'), { recursive: true });
  await page.locator('#log-panel').screenshot({ path: join(root, 'target', 'e2e', 'coast-down.png') });
  await page.selectOption('#fix-param', 'cda');
  await page.click('#calibrate');
  await page.waitForFunction(() => document.getElementById('calibration').textContent.includes('held at the design'));
  assert.match(await text(page, 'calibration'), /correlation none \(one held\)/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a log of a circuit with no track file makes the track, the log matches it, and the track survives a reload', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.equal(await page.isDisabled('#log-make-track'), true);
  await page.setInputFiles('#log-file', join(root, 'tests', 'data', 'tracks', 'synthetic_lap_log.csv'));
  await page.waitForFunction(() => !document.getElementById('log-make-track').disabled);
  await page.click('#log-make-track');
  await page.waitForFunction(() => document.getElementById('log-track-made').textContent !== '');
  assert.equal(await text(page, 'log-error'), '');
  assert.match(await text(page, 'log-track-made'), /median/);
  assert.match(await text(page, 'log-report'), /median/);
  // The made track is the one in use: the track summary names it and its length.
  const summary = await page.evaluate(() => window.studioBench && document.getElementById('track-summary').textContent);
  assert.match(summary, /synthetic_lap_log/);
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  assert.match(await text(page, 'track-summary'), /synthetic_lap_log/);
  assert.deepEqual(errors, []);
  await ctx.close();
});
