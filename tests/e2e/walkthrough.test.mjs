// What a new user's walk-through of the page found (issue 22, §5), end to end: the track
// panel's "Optimise for this track" shows its progress where it was pressed; the note
// after a track switch says in words whether the starter finishes within the rules, sits
// by the score, and stays after importing the same file (the picker naming it); a section
// added past the lap and a refused field say what is wrong and which value the lap uses;
// the optimiser's feasible share says of what; the glossary has the words the page uses;
// a flying logged lap is said to be one; a long link offers the design alone or the files;
// on a phone the score and the map come first and the how-to line shows. No test here
// depends on timing: a run may end before any click.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { setup, open, score, root, tracks } from './harness.mjs';

const browserOf = setup();
const text = (page, id) => page.textContent(id);
const box = (page, sel) => page.locator(sel).first().boundingBox();
async function setField(page, id, value) {
  await page.fill(id, String(value));
  await page.dispatchEvent(id, 'change');
  await page.locator(id).blur();
}
const silesiaFile = join(tracks, 'silesia_ring_2025.csv');

test('after a track switch the note says in words what the starter does, by the score, and stays after importing the same file', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  const note = await text(page, '#strategy-note');
  assert.match(note, /does not fit this track — section 3: start 1485 m is out of range: it must be at least 0 and less than 1319\.6 m/);
  // It finishes the lap, but not within the limit, as the score says.
  assert.match(note, /it finishes the lap, but not within the rules \(lap \d+ s, \d+ s over the 190\.9 s limit/);
  assert.doesNotMatch(note, /start_m|\[0, |`/);
  assert.match(await score(page), /^No valid lap: lap \d+ s, \d+ s over the 190\.9 s limit/);
  // Near the score and on the first screen.
  const [n, s] = [await box(page, '#strategy-note'), await box(page, '[data-key="score"]')];
  assert.ok(n.y >= 0 && n.y + n.height <= 768, `note at ${n.y}..${n.y + n.height}`);
  assert.ok(Math.abs(n.y - s.y) < 400, `note at ${n.y}, score at ${s.y}`);
  // The same file imported: the picker names it, the note stays.
  await page.setInputFiles('#track-file', silesiaFile);
  await page.waitForFunction(() => /imported file silesia_ring_2025\.csv/.test(document.getElementById('builtin').selectedOptions[0]?.textContent ?? ''));
  assert.equal(await page.$eval('#builtin', (e) => e.selectedOptions[0].textContent), 'imported file silesia_ring_2025.csv (the same track as silesia-ring-2025)');
  assert.equal(await text(page, '#strategy-note'), note);
  // Back to a built-in: the picker shows it, and the imported entry goes.
  await page.selectOption('#builtin', 'synthetic-london-2016');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('2204.7'));
  assert.equal(await page.$eval('#builtin', (e) => e.value), 'synthetic-london-2016');
  assert.equal(await page.locator('#builtin option[data-imported]').count(), 0);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('"Optimise for this track" shows its progress and an Apply where it was pressed, and a way to the optimiser', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => !document.getElementById('strategy-optimise').hidden);
  await page.click('#strategy-optimise');
  assert.ok(await page.isVisible('#strategy-progress-row'));
  // Its progress, in the core's words, under the button (the run may already be over).
  await page.waitForFunction(() => /generation \d+|converged|computing the bound/.test(document.getElementById('strategy-progress').textContent), null, { timeout: 60000 });
  await page.waitForFunction(() => /finished/.test(document.getElementById('strategy-progress').textContent), null, { timeout: 120000 });
  // (Both read at once: the bound's words may arrive between two reads.)
  const [here, there] = await page.evaluate(() => ['strategy-progress', 'opt-progress'].map((id) => document.getElementById(id).textContent));
  assert.equal(here, there);
  // Apply there applies: the note goes (the strategy is the optimiser's now) and the lap counts.
  await page.click('#strategy-apply');
  assert.match(await score(page), /km\/m³$/);
  assert.equal(await text(page, '#strategy-note'), '');
  assert.match(await text(page, '#results'), /1\d\d\.\d s of 190\.9 s, \d+\.\d s (margin kept|to spare)/);
  // "Go to the optimiser" brings the optimiser into view.
  await page.click('#strategy-goto');
  await page.waitForFunction(() => { const r = document.getElementById('opt-run').getBoundingClientRect(); return r.top >= 0 && r.bottom <= innerHeight; });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a section past the lap, a refused field and the optimiser\'s share are said in words', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  const before = await page.evaluate(() => window.studioTest.strategy());
  await page.fill('#add-start', '5000'); await page.fill('#add-length', '100'); await page.fill('#add-current', '25');
  await page.click('#add-section button[type=submit]');
  assert.equal(await text(page, '#strategy-error'), 'strategy: new section: a start of 5000 m is past the end of this 2204.7 m lap: give a start from 0 to 2199.7 m');
  assert.deepEqual(await page.evaluate(() => window.studioTest.strategy()), before);
  // A refused field: what is valid, and which value the lap goes on using.
  await setField(page, '#f-vehicle-vehicle_mass_kg', '-5');
  assert.equal(await text(page, '#f-vehicle-vehicle_mass_kg-error'), 'Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 100 kg.');
  await setField(page, '#f-vehicle-vehicle_mass_kg', '100');
  // The optimiser's share of what.
  await page.click('#opt-run');
  await page.waitForFunction(() => /finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 120000 });
  assert.match(await text(page, '#opt-progress'), /\d+ of this generation's 100 strategies \(\d+ %\) finish within the rules, keeping the 5\.0 s lap-time margin/);
  assert.doesNotMatch(await text(page, '#opt-progress'), /% feasible/);
  // The glossary has the words the page uses.
  const entries = await page.$$eval('#glossary-list dt', (d) => d.map((x) => x.textContent));
  for (const t of ['GA', 'C_rr', 'C_D·A', 'coast-down', 'seed', 'lap-time margin']) assert.ok(entries.includes(t), t);
  for (const id of ['ga', 'c-rr', 'cda', 'coast-down', 'seed']) assert.equal(await page.locator(`a.q[href="#g-${id}"]`).count() >= 1, true, id);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a flying logged lap is said to be one, laps count from 1, and each note shows once', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.selectOption('#builtin', 'silesia-ring-2025');
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  await page.setInputFiles('#log-file', join(root, 'tests', 'data', 'silesia_ring_2025_lap6_telemetry.csv'));
  await page.waitForFunction(() => document.getElementById('log-report').textContent.includes('614 samples'));
  const diff = await text(page, '#log-diff');
  assert.match(diff, /^logged lap 1 against the simulated lap/);
  assert.match(diff, /the log passes the line at speed \(32\.6 km\/h at the start, \d+\.\d km\/h at the end\) while the simulated lap starts from rest and stops at the line \(a flying lap against a standing one\)/);
  const report = await text(page, '#log-report');
  assert.doesNotMatch(report, /lap 0/);
  assert.ok((report.match(/skipped/g) ?? []).length <= 1, report);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a long link (an imported track) offers the design alone or the files', async () => {
  const ctx = await browserOf().newContext({ permissions: ['clipboard-read', 'clipboard-write'], acceptDownloads: true });
  const { page, errors } = await open(ctx);
  await page.click('#share');
  await page.waitForFunction(() => /^Link copied/.test(document.getElementById('share-note').textContent));
  assert.ok(await page.isHidden('#share-long'), 'a short link needs nothing else');
  await page.setInputFiles('#track-file', silesiaFile);
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  await page.click('#share');
  await page.waitForFunction(() => /^Link copied/.test(document.getElementById('share-note').textContent));
  assert.match(await text(page, '#share-note'), /Links over 8,000 characters are cut by many mail and chat apps/);
  assert.ok(await page.isVisible('#share-long'));
  await page.click('#share-design-only');
  await page.waitForFunction(() => /^Link to the design copied/.test(document.getElementById('share-note').textContent));
  assert.match(await text(page, '#share-note'), /the design on the built-in track silesia-ring-2025/);
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.ok(link.length < 3000, `${link.length} characters`);
  // Both files: the design's and the track's.
  const [design, track] = await Promise.all([
    page.waitForEvent('download', { predicate: (d) => d.suggestedFilename() === 'design.json' }),
    page.waitForEvent('download', { predicate: (d) => d.suggestedFilename() === 'silesia_ring_2025.csv' }),
    page.click('#share-files'),
  ]);
  assert.ok(design && track);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('on a 390 px phone the score and the map come first, the how-to line shows and "constant" fits', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true });
  const { page, errors } = await open(ctx);
  const [s, m, e] = [await box(page, '[data-key="score"]'), await box(page, '#map'), await box(page, '#editor')];
  assert.ok(s.y < m.y && m.y < e.y, `score at ${s.y}, map at ${m.y}, editor at ${e.y}`);
  assert.ok(s.y + s.height <= 844, `the score on the first screen (${s.y})`);
  assert.ok(m.y < 2 * 844, `the map within two screens (${m.y})`);
  assert.ok(await page.isVisible('.howto'));
  // The end current's placeholder is whole in its box.
  const fits = await page.$$eval('#sections input[placeholder="constant"]', (inputs) => inputs.map((i) => {
    const st = getComputedStyle(i, '::placeholder');
    const g = document.createElement('canvas').getContext('2d');
    g.font = `${st.fontWeight} ${st.fontSize} ${st.fontFamily}`;
    const room = i.clientWidth - parseFloat(getComputedStyle(i).paddingLeft) - parseFloat(getComputedStyle(i).paddingRight);
    return [g.measureText('constant').width, room];
  }));
  assert.ok(fits.length > 0);
  for (const [need, room] of fits) assert.ok(need <= room, `"constant" needs ${need} px, has ${room}`);
  await page.screenshot({ path: join(root, 'target', 'e2e', 'walkthrough-phone.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});
