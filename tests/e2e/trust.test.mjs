// End-to-end tests of results a student can trust (issue 11, items 1, 2, 4, 6, 8, 13):
// an invalid lap shows what is wrong where the score was, a stale optimiser result is
// not applied, each track brings its rules and keeps its strategy (through a reload), a
// pinned baseline is compared and drawn, and the traces download as CSV.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { setup, open, score, strategy, root, tracks } from './harness.mjs';

const browserOf = setup();
const shots = join(root, 'target', 'e2e');

async function setField(page, id, value) {
  await page.fill(id, String(value));
  await page.dispatchEvent(id, 'change');
  // Leave the field, as a user does before picking something else.
  await page.locator(id).blur();
}
const text = (page, id) => page.textContent(id);
// Cancel the optimiser if it is still running: a disabled button ignores the click, so
// this holds whether or not the run has ended (it converges in about a second).
const cancelIfRunning = (page) => page.evaluate(() => document.getElementById('opt-cancel').click());

test('an invalid lap shows what is wrong where the score was', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.match(await score(page), /^\d+\.\d km\/m³$/);
  // Drag coefficient 0.35: the lap takes too long.
  await setField(page, '#f-vehicle-drag_coefficient', '0.35');
  const slow = await score(page);
  assert.match(slow, /^No valid lap: lap 459 s, 137 s over the 322\.5 s limit/);
  assert.doesNotMatch(slow, /km\/m³/);
  assert.equal(await page.getAttribute('[data-key="score"]', 'data-invalid'), 'true');
  assert.doesNotMatch(await text(page, '#results'), /km\/kWh/);
  // Silesia: the design's strategy does not fit, and the starter put in its place finishes
  // the lap but over Silesia's own limit.
  await setField(page, '#f-vehicle-drag_coefficient', '0.18');
  await page.setInputFiles('#track-file', join(tracks, 'silesia_ring_2025.csv'));
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.match(await score(page), /^No valid lap: lap \d+ s, \d+ s over the 190\.9 s limit/);
  // Without its second section (the one-section starter of before) the car stops.
  const rows = await page.locator('#sections tbody tr').count();
  // (from the keyboard: the table's last column is partly under the next panel at this size)
  await page.locator('#sections tbody tr').nth(1).locator('button').focus();
  await page.keyboard.press('Enter');
  assert.equal(await page.locator('#sections tbody tr').count(), rows - 1);
  assert.match(await score(page), /^No valid lap: the car stops at 1202 m — add a motoring section before it/);
  assert.match(await text(page, '#results'), /lap time\??\s*none: stopped at 1202 m/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a result found for a changed design is not applied: the page says what changed and re-runs', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const s0 = await strategy(page);
  await page.click('#opt-run');
  await page.waitForFunction(() => /generation [1-9]/.test(document.getElementById('opt-progress').textContent), null, { timeout: 30000 });
  // The design changes while the optimiser runs.
  await setField(page, '#f-vehicle-drag_coefficient', '0.35');
  // The run may already have ended (it converges in about a second): cancel only one still going.
  await cancelIfRunning(page);
  await page.waitForFunction(() => !document.getElementById('opt-apply').disabled, null, { timeout: 60000 });
  // The finished result is judged on the current design.
  assert.equal(await page.getAttribute('#opt-progress', 'data-valid'), 'false');
  assert.match(await text(page, '#opt-progress'), /on the current design: No valid lap/);
  await page.click('#opt-apply');
  assert.match(await text(page, '#opt-stale'), /The design changed since this optimiser run started \(drag coefficient 0\.18 → 0\.35\)/);
  assert.deepEqual(await strategy(page), s0, 'nothing applied');
  assert.ok(await page.isVisible('#opt-rerun'));
  // Re-run for the current design: the message goes, and Apply applies.
  await page.click('#opt-rerun');
  assert.equal(await text(page, '#opt-stale'), '');
  await page.waitForFunction(() => /generation [1-9]/.test(document.getElementById('opt-progress').textContent), null, { timeout: 120000 });
  // The run may already have ended (it converges in about a second): cancel only one still going.
  await cancelIfRunning(page);
  await page.waitForFunction(() => !document.getElementById('opt-apply').disabled, null, { timeout: 120000 });
  await page.click('#opt-apply');
  assert.equal(await text(page, '#opt-stale'), '');
  assert.notDeepEqual(await strategy(page), s0);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('each track brings its own rules; an edit of them stays with its track', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const limit = '#f-event-lap_time_limit_s';
  assert.equal(await page.inputValue(limit), '322.5');
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.equal(await page.inputValue(limit), '190.9');
  assert.equal(await page.inputValue('#f-event-laps'), '11');
  assert.match(await text(page, '#track-rules'), /lap-time limit 190\.9 s, 11 laps.*schto173/);
  assert.match(await text(page, '#results'), /of 190\.9 s|limit 190\.9 s/);
  await setField(page, limit, '200');
  assert.match(await text(page, '#track-rules'), /200\.0 s.*edited on this page/);
  await page.selectOption('#builtin', 'synthetic-london-2016');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('2204.7'));
  assert.equal(await page.inputValue(limit), '322.5');
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.equal(await page.inputValue(limit), '200');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('each track keeps its own strategy, through a reload; a strategy that does not fit says so', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const london = await strategy(page);
  await page.setInputFiles('#track-file', join(tracks, 'silesia_ring_2025.csv'));
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.match(await text(page, '#strategy-note'), /does not fit this track.*A starter strategy is in place: it finishes the lap, but not within the rules.*Run the optimiser/);
  assert.ok(await page.isVisible('#strategy-optimise'));
  const starter = (await strategy(page)).length;
  // The optimiser is offered: it runs for this track.
  await page.click('#strategy-optimise');
  await page.waitForFunction(() => /generation [1-9]/.test(document.getElementById('opt-progress').textContent), null, { timeout: 60000 });
  // The run may already have ended (it converges in about a second): cancel only one still going.
  await cancelIfRunning(page);
  // A section of Silesia's own, from the keyboard.
  await page.fill('#add-start', '400'); await page.fill('#add-length', '150'); await page.fill('#add-current', '30');
  await page.click('#add-section button[type=submit]');
  const silesia = await strategy(page);
  assert.equal(silesia.length, starter + 1);
  assert.equal(await text(page, '#strategy-note'), '');
  // Back to London: the original strategy, not the starter.
  await page.selectOption('#builtin', 'synthetic-london-2016');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('2204.7'));
  assert.deepEqual(await strategy(page), london);
  // Reload, then Silesia again: its own strategy comes back.
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.deepEqual(await strategy(page), london);
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.deepEqual(await strategy(page), silesia);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a pinned baseline is drawn beneath the lap and the results show the differences', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.equal(await text(page, '#baseline-rows'), '');
  await page.click('#pin-baseline');
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,baseline');
  const mass = Number(await page.inputValue('#f-vehicle-vehicle_mass_kg'));
  await setField(page, '#f-vehicle-vehicle_mass_kg', String(mass + 5));
  const rows = await text(page, '#baseline-rows');
  assert.match(rows, /Δ score[+−-]\d+\.\d km\/m³ \([+−-]\d+\.\d %\) against \d+\.\d km\/m³/);
  assert.match(rows, /Δ lap time[+−-]\d+\.\d s against \d+\.\d s/);
  assert.match(rows, /Δ hydrogen[+−-]\d\.\d{3} g\/lap/);
  mkdirSync(shots, { recursive: true });
  await page.locator('#results-panel').screenshot({ path: join(shots, 'trust-baseline.png') });
  await page.click('#clear-baseline');
  assert.equal(await text(page, '#baseline-rows'), '');
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the lap traces download as the core\'s CSV', async () => {
  const ctx = await browserOf().newContext({ acceptDownloads: true });
  const { page, errors } = await open(ctx);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#traces-csv')]);
  assert.equal(dl.suggestedFilename(), 'lap-traces.csv');
  const csv = readFileSync(await dl.path(), 'utf8').trim().split('\n');
  assert.match(csv[0], /^position_m,time_s,.*speed_kmh/);
  assert.ok(csv.length > 2000, `${csv.length} lines`);
  const last = csv[csv.length - 1].split(',').map(Number);
  assert.ok(Math.abs(last[0] - 2204.7) < 1, `last position ${last[0]}`);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('screenshots of an invalid lap with a baseline at four screen sizes', async () => {
  mkdirSync(shots, { recursive: true });
  for (const [name, opts] of [
    ['1366x768', { viewport: { width: 1366, height: 768 } }],
    ['1920x1080', { viewport: { width: 1920, height: 1080 } }],
    ['dpr2', { viewport: { width: 1366, height: 768 }, deviceScaleFactor: 2 }],
    ['390', { viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true }],
  ]) {
    const ctx = await browserOf().newContext(opts);
    const { page, errors } = await open(ctx);
    await page.click('#pin-baseline');
    await setField(page, '#f-vehicle-drag_coefficient', '0.35');
    assert.match(await score(page), /^No valid lap/);
    await page.locator('#results').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, `trust-${name}.png`) });
    await page.screenshot({ path: join(shots, `trust-${name}-full.png`), fullPage: true });
    assert.deepEqual(errors, []);
    await ctx.close();
  }
});

test('compare at the optimum: the baseline and the design each re-optimised, with the difference in words', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.ok(await page.isDisabled('#compare-optimum'));
  assert.match(await page.getAttribute('#compare-optimum', 'title'), /pin a baseline first/);
  await page.click('#pin-baseline');
  await setField(page, '#f-vehicle-drag_coefficient', '0.12');
  assert.match(await text(page, '#baseline-rows'), /Δ score\+0\.9 km\/m³ \(\+0\.4 %\)/);
  await page.click('#compare-optimum');
  await page.waitForFunction(() => document.getElementById('compare-sentence').textContent !== '', null, { timeout: 240000 });
  const sentence = await text(page, '#compare-sentence');
  assert.match(sentence, /^At the same strategy the change \(drag coefficient 0\.18 → 0\.12\) shows \+0\.4 %, because the lap got 29\.6 s faster instead of more economical; re-optimised, it is worth \+\d+\.\d %: the optimiser turns the slack into score\.$/);
  const worth = Number(sentence.match(/worth \+(\d+\.\d) %/)[1]);
  assert.ok(worth > 5, `${worth} %`);
  const rows = await text(page, '#compare-rows');
  assert.match(rows, /Δ as driven\+0\.9 km\/m³ \(\+0\.4 %\), lap -29\.6 s \(at the same strategy\)/);
  assert.match(rows, /Δ at the optimum\+\d+\.\d km\/m³ \(\+\d+\.\d %\)/);
  // Both optima keep the margin below the limit.
  assert.match(rows, /baseline's optimum\d+\.\d km\/m³, lap 317\.5 s of 322\.5 s, 5\.0 s margin kept/);
  assert.match(rows, /this design's optimum\d+\.\d km\/m³, lap 317\.5 s of 322\.5 s, 5\.0 s margin kept/);
  assert.equal(await text(page, '#compare-progress'), '');
  // The Optimise button is free again, and an edit clears the comparison.
  assert.ok(await page.isEnabled('#opt-run'));
  await setField(page, '#f-vehicle-drag_coefficient', '0.13');
  assert.equal(await text(page, '#compare-sentence'), '');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the lap time says how much of the margin it keeps, and Apply keeps it', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.match(await text(page, '#results'), /lap time\??310\.0 s of 322\.5 s, 12\.5 s to spare \(the 5\.0 s margin kept\)/);
  assert.equal(await page.inputValue('#f-event-lap_time_margin_s'), '5');
  assert.match(await text(page, '#track-rules'), /aim at 317\.5 s, keeping a 5\.0 s margin/);
  await page.click('#opt-run');
  await page.waitForFunction(() => !document.getElementById('opt-apply').disabled, null, { timeout: 120000 });
  await page.click('#opt-apply');
  assert.match(await text(page, '#results'), /lap time\??317\.5 s of 322\.5 s, 5\.0 s margin kept/);
  // A refused margin says what would be valid, in the field's words.
  await setField(page, '#f-event-lap_time_margin_s', '400');
  assert.match(await text(page, '#f-event-lap_time_margin_s-error'), /at least 0 and less than 322\.5 s/);
  assert.deepEqual(errors, []);
  await ctx.close();
});
