// End-to-end tests of the studio page, served on localhost, in Debian's Chromium driven
// by playwright-core. Run by scripts/check after scripts/build-web (every *.test.mjs here).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { setup, open, score, at, strategy, drag, root, tracks } from './harness.mjs';

const browserOf = setup();
test('loads with no console error, shows the lap, and a mass change changes it', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const before = await score(page);
  assert.match(before, /km\/m³/);
  await page.fill('#f-vehicle-vehicle_mass_kg', '130');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  const afterMass = await score(page);
  assert.notEqual(afterMass, before);
  // An invalid value is refused at the field with the core's message; the lap stays.
  await page.fill('#f-vehicle-vehicle_mass_kg', '-5');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  assert.equal(await page.textContent('#f-vehicle-vehicle_mass_kg-error'), 'Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 130 kg.');
  assert.equal(await score(page), afterMass);
  mkdirSync(join(root, 'target', 'e2e'), { recursive: true });
  await page.screenshot({ path: join(root, 'target', 'e2e', 'main.png'), fullPage: true });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('dragging along the map adds a section and the lap changes', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const before = await score(page);
  // Free lap between 895 m and 1485 m on the default strategy.
  await drag(page, await at(page, 'map', 1000), await at(page, 'map', 1100));
  const s = await strategy(page);
  assert.equal(s.length, 5);
  const added = s[2];
  assert.equal(added.kind, 'motor');
  assert.ok(Math.abs(added.start_m - 1000) <= 3 && Math.abs(added.length_m - 100) <= 6, JSON.stringify(added));
  assert.notEqual(await score(page), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('dragging a section end on the strip resizes it, its middle moves it, and nothing overlaps', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const s0 = await strategy(page); // motors 0–250, 560–895, 1485–1830
  const before = await score(page);
  // Count redraws while dragging: the traces follow the pointer, not only the release.
  await page.evaluate(() => { window.studioTest.runs = 0; });
  await drag(page, await at(page, 'strip', 895), await at(page, 'strip', 1000), 12, 40);
  const runs = await page.evaluate(() => window.studioTest.runs);
  assert.ok(runs >= 3, `lap re-simulated ${runs} times during one drag`);
  let s = await strategy(page);
  assert.equal(s[1].start_m, 560);
  assert.ok(Math.abs(s[1].length_m - 440) <= 6, JSON.stringify(s[1]));
  assert.notEqual(await score(page), before);
  // Past the next section: it stops where section 3 starts.
  await drag(page, await at(page, 'strip', 560 + s[1].length_m), await at(page, 'strip', 1700));
  s = await strategy(page);
  assert.equal(s[1].start_m + s[1].length_m, 1485);
  // Its middle dragged back moves it whole, stopping at section 1's end.
  await drag(page, await at(page, 'strip', 900), await at(page, 'strip', 300));
  s = await strategy(page);
  assert.equal(s[1].start_m, 250);
  assert.equal(s[1].length_m, 925);
  assert.equal(s.length, s0.length);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('fields show user units and provenance; a refused value is kept across a reload', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const f = '#f-powertrain-dcdc_efficiency';
  assert.equal(await page.inputValue(f), '90');
  assert.match(await page.locator(f).locator('xpath=..').textContent(), /DC-DC efficiency \(%\).*seed Table 4\.1/);
  assert.equal(await page.inputValue('#f-environment-hydrogen-reference_pressure_pa'), '101.325');
  const before = await score(page);
  await page.fill(f, '80'); await page.dispatchEvent(f, 'change');
  const worse = await score(page);
  assert.notEqual(worse, before);
  assert.match(await page.locator(f).locator('xpath=..').textContent(), /edited/);
  await page.fill(f, '120'); await page.dispatchEvent(f, 'change');
  assert.equal(await page.textContent('#f-powertrain-dcdc_efficiency-error'), 'DC-DC efficiency must be more than 0 and at most 100 %. The lap uses the last valid value, 80 %.');
  assert.equal(await score(page), worse);
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.equal(await page.inputValue(f), '120');
  assert.match(await page.getAttribute(f, 'class'), /invalid/);
  assert.equal(await score(page), worse);
  await page.fill(f, '85'); await page.dispatchEvent(f, 'change');
  assert.equal(await page.textContent('#design-error'), '');
  // Traces against time, and the efficiency map with the lap's operating points.
  await page.selectOption('#trace-x', 'time_s');
  await page.hover('#traces');
  assert.match(await page.textContent('#readout'), / s: .*km\/h/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a schema-1 design file is migrated on import and says so', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const text = await page.evaluate(() => window.studioTest.designJson());
  const d = JSON.parse(text);
  d.schema = 1; delete d.provenance; d.vehicle.vehicle_mass_kg = 120;
  const dir = mkdtempSync(join(tmpdir(), 'mileage-e2e-'));
  writeFileSync(join(dir, 'old.json'), JSON.stringify(d));
  d.schema = 7;
  writeFileSync(join(dir, 'future.json'), JSON.stringify(d));
  await page.setInputFiles('#design-file', join(dir, 'old.json'));
  await page.waitForFunction(() => /schema 1 .*migrated to schema 3/.test(document.getElementById('design-note').textContent));
  assert.equal(await page.inputValue('#f-vehicle-vehicle_mass_kg'), '120');
  await page.setInputFiles('#design-file', join(dir, 'future.json'));
  // The refusal is said right under the import control (not under the fields).
  await page.waitForFunction(() => /newer Mileage Studio/.test(document.getElementById('design-file-error').textContent));
  const [control, message] = await Promise.all(['#design-file', '#design-file-error'].map((s) => page.locator(s).boundingBox()));
  assert.ok(message.y - (control.y + control.height) < 40, `message ${message.y - control.y - control.height} px below the control`);
  assert.equal(await page.inputValue('#f-vehicle-vehicle_mass_kg'), '120');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('importing the organisers file replaces the track; a bad file keeps it', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.setInputFiles('#track-file', join(tracks, 'silesia_ring_2025.csv'));
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  const dir = mkdtempSync(join(tmpdir(), 'mileage-e2e-'));
  const bad = join(dir, 'broken.csv');
  writeFileSync(bad, 'Distance from Lap Line (m),Elevation (m),UTMX,UTMY\n0,1,2\n');
  await page.setInputFiles('#track-file', bad);
  await page.waitForFunction(() => document.getElementById('track-error').textContent.includes('broken.csv'));
  assert.match(await page.textContent('#track-summary'), /1319\.6/);
  // The state survives a reload.
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.match(await page.textContent('#track-summary'), /1319\.6/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the optimiser runs in a worker while frames keep coming, cancels and applies', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  // Unseeded, so that it runs every planned generation (about 3 s): seeded from the bound
  // it converges in about 1.6 s, which can end it before the test gets to cancel.
  await page.uncheck('#opt-from-bound');
  await page.click('#opt-run');
  await page.waitForFunction(() => /generation [1-9]/.test(document.getElementById('opt-progress').textContent), null, { timeout: 30000 });
  // The best strategy so far is drawn over the traces while it runs.
  await page.waitForFunction(() => window.studioTest.optimiserOverlay(), null, { timeout: 30000 });
  const f0 = await page.evaluate(() => Number(document.getElementById('frames').textContent.match(/\d+/)[0]));
  await page.waitForTimeout(500);
  const f1 = await page.evaluate(() => Number(document.getElementById('frames').textContent.match(/\d+/)[0]));
  assert.ok(f1 - f0 > 5, `frames while optimising: ${f1 - f0} in 0.5 s`);
  await page.click('#opt-cancel');
  await page.waitForFunction(() => /cancelled|finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 30000 });
  await page.waitForFunction(() => !document.getElementById('opt-apply').disabled, null, { timeout: 30000 });
  await page.click('#opt-apply');
  assert.match(await score(page), /km\/m³/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a share link opened in a fresh browser context gives the same km/m³', async () => {
  const a = await browserOf().newContext();
  const { page } = await open(a);
  await page.fill('#f-vehicle-vehicle_mass_kg', '110');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  const s = await score(page);
  await page.click('#share');
  const link = await page.inputValue('#share-link');
  assert.match(link, /#z=/);
  await a.close();
  const b = await browserOf().newContext();
  const page2 = await b.newPage();
  await page2.goto(link);
  await page2.waitForFunction(() => window.studioReady === true);
  assert.equal(await score(page2), s);
  assert.equal(await page2.inputValue('#f-vehicle-vehicle_mass_kg'), '110');
  await b.close();
});

test('motor picked from the catalogue with provenance; a violation points to its place', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.match(await page.textContent('#fields'), /provenance: .*estimated|fitted/i);
  const before = await score(page);
  await page.selectOption('#pick-motor', 'koford-129h169t');
  assert.notEqual(await score(page), before);
  // Make the lap infeasible, then click the violation.
  await page.fill('#f-event-lap_time_limit_s', '200');
  await page.dispatchEvent('#f-event-lap_time_limit_s', 'change');
  await page.locator('#violations button').first().click();
  await page.hover('#traces');
  assert.match(await page.textContent('#readout'), /km\/h/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a study runs in the worker from the page and its table can be saved', async () => {
  const ctx = await browserOf().newContext({ acceptDownloads: true });
  const { page, errors } = await open(ctx);
  // One seed per point: this test is not about the seeds' spread (tests/e2e/studies.test.mjs is), and CI stays quick.
  await page.fill('#study-seeds', '1');
  await page.selectOption('#study-name', 'time-limit');
  await page.click('#study-run');
  await page.waitForFunction(() => /time-limit: 6 points/.test(document.getElementById('study-progress').textContent), null, { timeout: 120000 });
  await page.locator('#study-plot').screenshot({ path: join(root, 'target', 'e2e', 'study.png') });
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#study-csv')]);
  assert.equal(dl.suggestedFilename(), 'time-limit.csv');
  // Each point's bound came back from the pool worker that searched it, with the gap of
  // its best to it: never below the bound beyond its discretisation.
  const [head, ...lines] = readFileSync(await dl.path(), 'utf8').trim().split('\n');
  assert.ok(head.endsWith(',bound_km_per_m3,gap_to_bound_pct,floor_km_per_m3'), head);
  assert.equal(lines.length, 6);
  for (const line of lines) {
    const cells = line.split(',');
    const [km, bound, gap, floor] = [cells[3], cells.at(-3), cells.at(-2), cells.at(-1)].map(Number);
    // The proven floor: no point scores above it.
    assert.ok(floor > km && floor > bound, line);
    assert.ok(bound > 0 && gap > -0.1 && Math.abs(100 * (bound / km - 1) - gap) < 0.05 * Math.max(Math.abs(gap), 0.1), line);
  }
  // The bound and the gap are reported after an optimisation.
  await page.click('#opt-run');
  await page.waitForFunction(() => /The DP estimates the least any strategy on this track can use at about \d+\.\d+ g of hydrogen per lap.*\d+\.\d+ % (more|less) energy than the DP/.test(document.getElementById('opt-progress').textContent), null, { timeout: 120000 });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a section can be added from the keyboard', async () => {
  const ctx = await browserOf().newContext();
  const { page } = await open(ctx);
  const rows = await page.locator('#sections tbody tr').count();
  await page.focus('#add-start');
  await page.keyboard.type('1000');
  await page.keyboard.press('Tab');
  await page.keyboard.type('60');
  await page.keyboard.press('Tab');
  await page.keyboard.press('Control+A');
  await page.keyboard.type('30');
  await page.keyboard.press('Enter');
  assert.equal(await page.locator('#sections tbody tr').count(), rows + 1);
  await ctx.close();
});

test('at devicePixelRatio 2 every canvas has a backing store twice its CSS size and the pointer still maps', async () => {
  const ctx = await browserOf().newContext({ deviceScaleFactor: 2 });
  const { page, errors } = await open(ctx);
  assert.equal(await page.evaluate(() => devicePixelRatio), 2);
  const sizes = await page.evaluate(() => ['map', 'profile', 'strip', 'traces', 'effmap', 'effmap-points', 'sankey'].map((id) => {
    const c = document.getElementById(id);
    return { id, width: c.width, height: c.height, css: c.clientWidth, cssHeight: c.clientHeight };
  }));
  for (const s of sizes) {
    assert.ok(s.css > 0, JSON.stringify(s));
    assert.equal(s.width, 2 * s.css, JSON.stringify(s));
    assert.ok(Math.abs(s.height - 2 * s.cssHeight) <= 2, JSON.stringify(s));
  }
  // The hover read-out and a drag on the map work in CSS pixels.
  await page.hover('#traces');
  assert.match(await page.textContent('#readout'), /km\/h/);
  await drag(page, await at(page, 'map', 1000), await at(page, 'map', 1100));
  const added = (await strategy(page))[2];
  assert.ok(Math.abs(added.start_m - 1000) <= 3 && Math.abs(added.length_m - 100) <= 6, JSON.stringify(added));
  // A narrower window: the canvases follow their CSS size.
  await page.setViewportSize({ width: 700, height: 900 });
  await page.waitForTimeout(300);
  const t = await page.evaluate(() => { const c = document.getElementById('traces'); return [c.width, c.clientWidth]; });
  assert.equal(t[0], 2 * t[1]);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a logged lap is overlaid on the simulated one; a bad log shows its line and keeps the previous', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated');
  await page.setInputFiles('#log-file', join(root, 'tests', 'data', 'silesia_ring_2025_lap6_telemetry.csv'));
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('614 samples'));
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,logged');
  assert.match(await page.textContent("#log-diff"), /they differ most over \d+–\d+ m/);
  const report = await page.evaluate(() => window.studioTest.logReport());
  assert.equal(report.samples, 614);
  assert.equal(report.complete_laps, 1);
  // A design change keeps the log.
  await page.fill('#f-vehicle-vehicle_mass_kg', '120');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,logged');
  // A log that does not parse: its line and why; the previous log stays.
  const dir = mkdtempSync(join(tmpdir(), 'mileage-e2e-'));
  const bad = join(dir, 'broken-log.csv');
  writeFileSync(bad, 'time_s,lat,lon,speed_kmh\n' + Array.from({ length: 12 }, (_, k) => `${k},50.5292,18.0960,${k === 4 ? 'x' : '30'}`).join('\n') + '\n');
  await page.setInputFiles('#log-file', bad);
  await page.waitForFunction(() => document.getElementById('log-error').textContent.includes('broken-log.csv'));
  const e = await page.textContent('#log-error');
  assert.match(e, /line 6/);
  assert.match(e, /previous log is kept/);
  assert.match(await page.textContent('#log-report'), /614 samples/);
  assert.equal(await page.getAttribute('#traces', 'data-series'), 'simulated,logged');
  // The fit on this log (the seed's car is not that team's car) answers with values or
  // with the core's refusal in words; either way nothing breaks.
  await page.click('#calibrate');
  await page.waitForFunction(() => document.getElementById('calibration').textContent !== '' || document.getElementById('calibration-error').textContent !== '');
  mkdirSync(join(root, 'target', 'e2e'), { recursive: true });
  await page.screenshot({ path: join(root, 'target', 'e2e', 'log.png'), fullPage: true });
  await page.locator('#traces').screenshot({ path: join(root, 'target', 'e2e', 'log-traces.png') });
  await page.locator('#map').screenshot({ path: join(root, 'target', 'e2e', 'log-map.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('Ctrl+Z undoes a mass change, Shift+Ctrl+Z and Ctrl+Y redo it, and the buttons follow', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const f = '#f-vehicle-vehicle_mass_kg';
  const mass0 = await page.inputValue(f);
  const before = await score(page);
  assert.ok(await page.isDisabled('#undo'));
  assert.ok(await page.isDisabled('#redo'));
  await page.fill(f, '130');
  await page.dispatchEvent(f, 'change');
  const after = await score(page);
  assert.notEqual(after, before);
  assert.ok(!(await page.isDisabled('#undo')));
  assert.equal(await page.getAttribute('#undo', 'title'), 'undo: vehicle mass 130 kg');
  // The keys act on the page, not while typing in a field.
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press('Control+z');
  assert.equal(await page.inputValue(f), mass0);
  assert.equal(await score(page), before);
  assert.ok(await page.isDisabled('#undo'));
  assert.ok(!(await page.isDisabled('#redo')));
  assert.equal(await page.getAttribute('#redo', 'title'), 'redo: vehicle mass 130 kg');
  await page.keyboard.press('Shift+Control+Z');
  assert.equal(await page.inputValue(f), '130');
  assert.equal(await score(page), after);
  assert.ok(await page.isDisabled('#redo'));
  // The buttons and Ctrl+Y do the same.
  await page.click('#undo');
  assert.equal(await score(page), before);
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press('Control+y');
  assert.equal(await score(page), after);
  assert.equal(await page.inputValue(f), '130');
  // An undone state is what the page saves.
  await page.click('#undo');
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.equal(await page.inputValue(f), mass0);
  assert.equal(await score(page), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a shipped battery design scores in km/kWh with its pack fields, and the powertrain switch shows the right fields', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const options = await page.$$eval('#design-builtin option', (os) => os.map((o) => o.value));
  for (const id of ['seed_urban_concept', 'battery_urban_concept', 'battery_prototype', 'hydrogen_prototype']) assert.ok(options.includes(id), options.join());
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  assert.match(await score(page), /km\/kWh/);
  assert.equal(await page.inputValue('#configuration'), 'battery_electric');
  assert.ok(await page.$('#f-battery-cells_series'), 'the pack fields are shown');
  const legends = await page.$$eval('#fields legend', (ls) => ls.map((l) => l.textContent));
  assert.ok(legends.includes('Battery pack') && !legends.includes('Fuel cell'), legends.join());
  const results = await page.textContent('#results');
  assert.match(results, /joulemeter/);
  assert.match(results, /flying lap/);
  // Back to the fuel cell with the supercapacitor: the pack fields go and the lap is a
  // hydrogen car's (its fixed 43.2 V bus holds the small motor below what the strategy
  // asks on one stretch, so the lap may not count; no km/kWh either way).
  await page.selectOption('#configuration', 'parallel_hybrid');
  await page.waitForFunction(() => document.querySelector('#f-battery-cells_series') === null);
  assert.doesNotMatch(await score(page), /km\/kWh/);
  assert.match(await page.textContent('#results'), /hydrogen/);
  assert.ok((await page.$$eval('#fields legend', (ls) => ls.map((l) => l.textContent))).includes('Fuel cell'));
  // Undo brings the battery car back.
  await page.click('#undo');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the whole attempt: a row per lap from the grid, the totals against the attempt limit, updated after an edit', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#attempt-panel summary');
  // 11 laps in 35 minutes: a header and 11 rows.
  await page.waitForFunction(() => document.querySelectorAll('#attempt-table tr').length === 12);
  const rows = await page.$$eval('#attempt-table tr', (trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
  assert.equal(rows[1][0], '1');
  assert.match(rows[1][3], /^0\.0 → /, 'lap 1 starts from rest on the grid');
  assert.match(rows[2][3], /^2\d\.\d → /, 'lap 2 starts at the speed lap 1 ended');
  assert.match(rows[1][2], / Wh$/);
  assert.match(rows[11][4], / %$/, 'the charge carried to the last lap');
  const total = await page.textContent('#attempt-total');
  assert.match(total, /^11 laps in \d+\.\d s of the attempt's 2100\.0 s/);
  assert.match(total, /km\/kWh over the attempt$/);
  assert.equal(await page.getAttribute('#attempt-total', 'data-valid'), 'true');
  assert.match(await page.textContent('#attempt-strategies'), /first-lap strategy/);
  // A heavier car: the open panel runs the attempt again.
  await page.fill('#f-vehicle-vehicle_mass_kg', '60');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  await page.waitForFunction((t) => document.getElementById('attempt-total').textContent !== t, total);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the driver plan: the sheet in a frame, styled by plan.css under the page\'s policy, updated after an edit', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#plan-panel summary');
  await page.waitForFunction(() => !document.getElementById('plan-frame').hidden);
  const frame = page.frameLocator('#plan-frame');
  await frame.locator('section.lap').first().waitFor();
  assert.equal(await frame.locator('section.lap').count(), 2, 'lap 1 and the flying laps');
  assert.match(await frame.locator('h2').first().textContent(), /^lap 1 \(from rest on the grid\)/);
  // The sheet's style applied (A4 sheets, 15 pt table): the linked plan.css, not refused.
  const size = await frame.locator('table').first().evaluate((t) => getComputedStyle(t).fontSize);
  assert.equal(size, '20px', '15 pt');
  assert.equal(await page.isDisabled('#plan-print'), false);
  const before = await frame.locator('body').innerHTML();
  await page.fill('#f-vehicle-vehicle_mass_kg', '60');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  await page.waitForFunction(async (b) => {
    const d = document.getElementById('plan-frame').contentDocument;
    return d && d.body && d.body.innerHTML !== b && d.querySelector('section.lap');
  }, before);
  // Ahead or behind: the core's re-plans from three checkpoints on their own sheet.
  assert.equal(await frame.locator('section.checkpoints').count(), 0);
  await page.check('#plan-ahead');
  await page.waitForFunction(() => document.getElementById('plan-frame').contentDocument?.querySelector('section.checkpoints'));
  assert.ok(await frame.locator('table.checks tbody tr').count() >= 9, 'three checkpoints, three cases each');
  // They are made on a worker: after an edit the sheet is there at once, and the re-plans of
  // the edited design follow.
  await page.fill('#f-vehicle-vehicle_mass_kg', '62');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  await page.fill('#f-vehicle-vehicle_mass_kg', '64');
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
  assert.equal(await page.textContent('#plan-ahead-status'), 'Re-planning from the checkpoints…');
  await page.waitForFunction(() => document.getElementById('plan-ahead-status').textContent === '' && document.getElementById('plan-frame').contentDocument?.querySelector('section.checkpoints'), null, { timeout: 60000 });
  assert.ok(await frame.locator('table.checks tbody tr').count() >= 9);
  assert.equal(await page.textContent('#plan-error'), '');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('how sure the plan is: the attempt drawn with the driver\'s tolerances on a worker, the finding, table and histograms the core\'s; a field refused in words keeps its text across a reload; Cancel stops a long check', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#robust-panel summary');
  assert.equal(await page.inputValue('#robust-switch-m'), '10', 'the core\'s defaults');
  assert.equal(await page.inputValue('#robust-wind-m-s'), '', 'the design\'s gusts');
  await page.fill('#robust-samples', '60');
  await page.click('#robust-run');
  await page.waitForFunction(() => /would run out of time|ran out of time/.test(document.getElementById('robust-finding').textContent), null, { timeout: 120000 });
  assert.match(await page.textContent('#robust-finding'), /in 9 attempts of 10 \(the plan as planned: \d+\.\d km\/kWh\)/);
  assert.equal(await page.locator('#robust-table tr').count(), 7);
  assert.match(await page.textContent('#robust-table'), /60 attempts \(seed 1\)/);
  assert.equal(await page.isVisible('#robust-chart'), true);
  assert.equal(await page.isVisible('#robust-csv'), true);
  assert.equal(await page.isVisible('#robust-stale'), false);
  // A field that is not a number: refused in words, naming it, and kept as typed.
  await page.fill('#robust-current-a', 'lots');
  await page.click('#robust-run');
  await page.waitForFunction(() => document.getElementById('robust-finding').className === 'error');
  const refusal = await page.textContent('#robust-finding');
  assert.match(refusal, /current tolerance/);
  assert.match(refusal, /is not a number/);
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  await page.click('#robust-panel summary');
  assert.equal(await page.inputValue('#robust-current-a'), 'lots');
  assert.equal(await page.inputValue('#robust-samples'), '60');
  // A long check stops on Cancel.
  await page.fill('#robust-current-a', '0.5');
  await page.fill('#robust-samples', '100000');
  await page.click('#robust-run');
  assert.equal(await page.isVisible('#robust-cancel'), true);
  await page.click('#robust-cancel');
  await page.waitForFunction(() => /^Cancelled/.test(document.getElementById('robust-finding').textContent));
  assert.equal(await page.isDisabled('#robust-run'), false);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the robust plan in the page: a share refused in words, then the seed car planned for 95 % on time keeps its margin and its plan can be used', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.click('#robust-panel summary');
  assert.equal(await page.inputValue('#robust-hold'), '0.95');
  await page.fill('#robust-samples', '40');
  await page.fill('#robust-hold', '2');
  await page.click('#robust-plan');
  await page.waitForFunction(() => document.getElementById('robust-finding').className === 'error');
  assert.match(await page.textContent('#robust-finding'), /share of attempts on time: “2” is not a share to plan for/);
  await page.fill('#robust-hold', '95 %');
  await page.click('#robust-plan');
  await page.waitForFunction(() => /no more margin is needed/.test(document.getElementById('robust-finding').textContent), null, { timeout: 180000 });
  assert.match(await page.textContent('#robust-plan-rows'), /5\.0 s a lap \(chosen\)/);
  assert.equal(await page.isVisible('#robust-plan-use'), true);
  await page.click('#robust-plan-use');
  await page.waitForFunction(() => /use the robust plan/.test(document.getElementById('undo').title + document.getElementById('undo').textContent));
  assert.equal(await page.isVisible('#robust-plan-use'), false);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a plan a person can follow in the page: a field refused in words and kept across a reload, then the battery Prototype\'s attempt made drivable and used as one edit', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#plan-panel summary');
  assert.equal(await page.inputValue('#plan-levels'), '2');
  await page.fill('#plan-levels', 'two');
  await page.click('#plan-drivable');
  await page.waitForFunction(() => document.getElementById('plan-drivable-text').className === 'error');
  assert.match(await page.textContent('#plan-drivable-text'), /number of current levels: “two” is not a whole number/);
  await page.reload();
  await page.waitForFunction(() => document.getElementById('plan-levels')?.value === 'two');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#plan-panel summary');
  await page.fill('#plan-levels', '2');
  await page.click('#plan-drivable');
  await page.waitForFunction(() => /^At most 2 currents/.test(document.getElementById('plan-drivable-text').textContent));
  assert.match(await page.textContent('#plan-drivable-text'), /km\/kWh/);
  const rows = await page.textContent('#plan-drivable-rows');
  assert.match(rows, /lap 1/);
  assert.match(rows, /the repeated laps/);
  assert.match(rows, /motor on at \d+\.\d A/);
  assert.equal(await page.isVisible('#plan-drivable-use'), true);
  await page.click('#plan-drivable-use');
  await page.waitForFunction(() => /make the plan drivable/.test(document.getElementById('undo').title + document.getElementById('undo').textContent));
  assert.equal(await page.isVisible('#plan-drivable-use'), false);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('planning the attempt in the page: Cancel stops it, then the core\'s summary against its estimate, and "Use this plan" gives the design its own first and last laps', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#design-builtin', 'battery_prototype');
  await page.waitForFunction(() => /km\/kWh/.test(document.querySelector('#results [data-key="score"]')?.textContent ?? ''));
  await page.click('#attempt-panel summary');
  await page.waitForFunction(() => document.querySelectorAll('#attempt-table tr').length === 12);
  // Cancel stops a plan under way and changes nothing; the next plan runs on a new planner.
  const before = await page.evaluate(() => document.getElementById('attempt-strategies').textContent);
  await page.click('#attempt-plan');
  assert.equal(await page.isVisible('#attempt-plan-cancel'), true);
  await page.click('#attempt-plan-cancel');
  await page.waitForFunction(() => /^Planning cancelled/.test(document.getElementById('attempt-plan-text').textContent));
  assert.equal(await page.isDisabled('#attempt-plan'), false);
  assert.equal(await page.isVisible('#attempt-plan-cancel'), false);
  assert.equal(await page.isVisible('#attempt-plan-use'), false);
  assert.equal(await page.evaluate(() => document.getElementById('attempt-strategies').textContent), before);
  await page.click('#attempt-plan');
  assert.equal(await page.isDisabled('#attempt-plan'), true, 'one plan at a time');
  await page.waitForFunction(() => /^Planned: /.test(document.getElementById('attempt-plan-text').textContent), null, { timeout: 240000 });
  const text = await page.textContent('#attempt-plan-text');
  assert.match(text, /^Planned: 11 laps in \d+\.\d s of the attempt's 2100\.0 s/);
  assert.match(text, /not a proven bound/);
  assert.match(text, /own first and last laps/);
  assert.equal(await page.isVisible('#attempt-plan-use'), true);
  await page.click('#attempt-plan-use');
  await page.waitForFunction(() => /last-lap strategy/.test(document.getElementById('attempt-strategies').textContent));
  assert.equal(await page.getAttribute('#attempt-total', 'data-valid'), 'true');
  assert.equal(await page.isVisible('#attempt-plan-use'), false);
  assert.deepEqual(errors, []);
  await ctx.close();
});
