// The studies in the page: every point searched from three seeds (the table's ranges, the
// same table on 1 and on 2 workers), the plot exported at a size that reads with the
// design's own value marked, "Use this point" as one edit that Undo takes back (a section
// count as the optimiser's setting), the offer to sweep further when a best is on the
// edge, and "Is the choice robust?".
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { setup, open } from './harness.mjs';

const browserOf = setup();

async function withWorkers(workers) {
  const ctx = await browserOf().newContext({ acceptDownloads: true });
  const { page, errors } = await open(ctx);
  await page.fill('#workers', String(workers));
  await page.dispatchEvent('#workers', 'change');
  return { ctx, page, errors };
}

// Run a study from the page and wait for its summary ("regen: 2 points (…)").
async function runStudy(page, name) {
  await page.selectOption('#study-name', name);
  await page.click('#study-run');
  await page.waitForFunction((n) => new RegExp(`^${n}: \\d+ points`).test(document.getElementById('study-progress').textContent), name, { timeout: 300000 });
}

async function download(page, id) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(id)]);
  return readFile(await d.path());
}

test('each point is searched from three seeds: the range in the table, the same table on 1 and on 2 workers; the PNG reads', async () => {
  const tables = [];
  for (const workers of [1, 2]) {
    const { ctx, page, errors } = await withWorkers(workers);
    assert.equal(await page.inputValue('#study-seeds'), '3');
    // Every progress line, to see the seeds' jobs named.
    await page.evaluate(() => {
      window.seen = [];
      new MutationObserver(() => window.seen.push(document.getElementById('study-progress').textContent))
        .observe(document.getElementById('study-progress'), { childList: true, characterData: true, subtree: true });
    });
    await runStudy(page, 'regen');
    const seen = await page.evaluate(() => window.seen);
    assert.ok(seen.some((t) => /running point \d of 2: .*\(its bound\)/.test(t)), seen.join('\n'));
    assert.ok(seen.some((t) => /seeds? [1-3](, [1-3])* of 3\)/.test(t)), seen.join('\n'));
    const csv = String(await download(page, '#study-csv'));
    tables.push(csv);
    const header = csv.split('\n')[0];
    for (const c of ['hydrogen_g_min', 'hydrogen_g_max', 'km_per_m3_min', 'km_per_m3_max']) assert.ok(header.includes(c), header);
    const findings = await page.textContent('#study-findings');
    assert.match(findings, /each point is the best of 3 searches from different random seeds \(the GA's seeds 1–3\)/);
    if (workers === 2) {
      // Exported afresh at the core's size (800 × 450 CSS pixels, twice over): 1600 × 900.
      const png = await download(page, '#study-png');
      assert.equal(png.toString('ascii', 1, 4), 'PNG');
      const [w, h] = [png.readUInt32BE(16), png.readUInt32BE(20)];
      assert.deepEqual([w, h], [1600, 900]);
      // The design's own braking is marked, and each bar has its whisker.
      const svg = String(await download(page, '#study-svg'));
      assert.match(svg, /mechanical braking \(this design\)/);
    }
    assert.deepEqual(errors, []);
    await ctx.close();
  }
  assert.equal(tables[1], tables[0], 'the same table on 1 and 2 workers');
});

test('"Use this point" writes a point into the design as one edit that Undo takes back; "Is the choice robust?" answers in a table', async () => {
  const { ctx, page, errors } = await withWorkers(2);
  // One seed per point keeps the check (2 points × 7 variations) quick in CI.
  await page.fill('#study-seeds', '1');
  await runStudy(page, 'regen');
  assert.equal(await page.isVisible('#study-choice'), true);
  await page.selectOption('#study-point', { label: 'regenerative braking' });
  await page.click('#study-use');
  const note = await page.textContent('#study-use-note');
  assert.match(note, /^Used regenerative braking: .*regenerative braking on.*Undo takes it back\.$/);
  const regen = async () => JSON.parse(await page.evaluate(() => window.studioTest.designJson())).powertrain.regeneration;
  assert.equal(await regen(), true);
  assert.match(await page.getAttribute('#undo', 'title'), /use study point regenerative braking/);
  await page.click('#undo');
  assert.equal(await regen(), false);

  // The robustness check: both points with mass, rolling resistance and drag area ±20 %.
  assert.equal(await page.isVisible('#study-robust'), true);
  await page.click('#study-robust');
  await page.waitForFunction(() => !document.getElementById('study-robustness').hidden, null, { timeout: 400000 });
  const rows = await page.$$eval('#study-robust-table tr', (trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
  assert.equal(rows.length, 1 + 7, JSON.stringify(rows));
  // The candidates, the best first.
  assert.equal(rows[0][0], 'variation');
  assert.deepEqual(rows[0].slice(1).sort(), ['mechanical braking, km/m³', 'regenerative braking, km/m³']);
  assert.equal(rows[1][0], 'as designed');
  assert.equal(rows[7][0], 'drag area C_D·A +20 %');
  assert.ok(rows.slice(1).every((r) => r.slice(1).some((c) => c.endsWith('(best)'))), JSON.stringify(rows));
  assert.match(await page.textContent('#study-robust-findings'), /(stays the best under every variation|is the best as designed and in \d of 6 variations)/);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a sections point becomes the optimiser\'s setting (Undo takes it back); a best on the edge offers a wider sweep', async () => {
  const { ctx, page, errors } = await withWorkers(2);
  assert.equal(await page.inputValue('#opt-sections'), '4');
  await page.fill('#study-seeds', '1');
  await runStudy(page, 'sections');
  const findings = await page.textContent('#study-findings');
  await page.selectOption('#study-point', { label: '5 sections' });
  await page.click('#study-use');
  assert.match(await page.textContent('#study-use-note'), /the optimiser searches 5 sections \(was 4\)/);
  assert.equal(await page.inputValue('#opt-sections'), '5');
  await page.click('#undo');
  assert.equal(await page.inputValue('#opt-sections'), '4');
  // The offer to sweep further is there exactly when the core warns of a best on the edge.
  const edge = /is at the edge of the swept range/.test(findings);
  assert.equal(await page.isVisible('#study-extend'), edge, findings);
  if (edge) {
    assert.match(await page.textContent('#study-extend'), /^Sweep section counts from 3 sections to 12 sections and run again$/);
    await page.click('#study-extend');
    await page.waitForFunction(() => / of 10 points done/.test(document.getElementById('study-progress').textContent), null, { timeout: 60000 });
    await page.click('#study-cancel');
    await page.waitForFunction(() => /cancelled/.test(document.getElementById('study-progress').textContent), null, { timeout: 60000 });
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});
