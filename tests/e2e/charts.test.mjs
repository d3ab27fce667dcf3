// Charts that read at a glance, words next to the field and a layout that fits the screen
// (issue 11, items 9, 10, 11, 14, 15, 16).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { setup, open, score, root } from './harness.mjs';

const browserOf = setup();
const shots = join(root, 'target', 'e2e');
mkdirSync(shots, { recursive: true });

test('a refused entry is explained in plain words right under its field', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  const f = '#f-vehicle-vehicle_mass_kg';
  const before = await score(page);
  await page.fill(f, '-5'); await page.dispatchEvent(f, 'change');
  const msg = page.locator(`${f}-error`);
  assert.equal(await msg.textContent(), 'Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 100 kg.');
  assert.doesNotMatch(await page.textContent('#editor'), /vehicle_mass_kg|file's units|design:/);
  // The message sits just under the field, not far down the panel.
  const box = await page.locator(f).boundingBox();
  const mbox = await msg.boundingBox();
  assert.ok(mbox.y >= box.y && mbox.y - (box.y + box.height) < 40, `message at ${mbox.y}, field at ${box.y}`);
  assert.equal(await score(page), before);
  // Text that is not a number (the browser hands the core an empty value).
  await page.focus(f); await page.keyboard.press('Control+A'); await page.keyboard.type('abc');
  await page.dispatchEvent(f, 'change');
  assert.equal(await msg.textContent(), 'Vehicle mass: not a number; type a number in kg. The lap uses the last valid value, 100 kg.');
  assert.doesNotMatch(await msg.textContent(), /NaN/);
  // A kept draft shows its message again after a reload.
  await page.fill(f, '2500'); await page.dispatchEvent(f, 'change');
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.equal(await page.locator(`${f}-error`).textContent(), 'Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 100 kg.');
  await page.fill(f, '110'); await page.dispatchEvent(f, 'change');
  assert.equal(await page.locator(`${f}-error`).textContent(), '');
  assert.notEqual(await score(page), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a study plot has one unit per axis, human names and filled findings', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 }, acceptDownloads: true });
  const { page, errors } = await open(ctx);
  // One seed per point: this test is not about the seeds' spread (tests/e2e/studies.test.mjs is), and CI stays quick.
  await page.fill('#study-seeds', '1');
  await page.selectOption('#study-name', 'supercap');
  await page.click('#study-run');
  await page.waitForFunction(() => !document.getElementById('study-svg').disabled, null, { timeout: 240000 });
  const findings = await page.textContent('#study-findings');
  assert.match(findings, /the lap needs \d+ J of usable storage: a supercapacitor of at least [\d.]+ F|the supercapacitor is never charged or drawn on in this lap/);
  assert.doesNotMatch(findings, /_|FuelCellActive|ParallelHybrid/);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#study-svg')]);
  const svg = await (await import('node:fs/promises')).readFile(await download.path(), 'utf8');
  // The chart shows the energies in J only (not farads and watts on the same axis).
  assert.match(svg, /energy, J/);
  assert.match(svg, /usable capacity needed/);
  assert.doesNotMatch(svg, /required capacitance|fuel cell power|_j|_f\b|_w\b/);
  // The PNG is drawn large (the core's size), not the column-wide canvas: 1600 × 900 px.
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#study-png')]);
  const bytes = await (await import('node:fs/promises')).readFile(await png.path());
  assert.equal(bytes.subarray(1, 4).toString(), 'PNG');
  assert.deepEqual([bytes.readUInt32BE(16), bytes.readUInt32BE(20)], [1600, 900]);
  await page.locator('#study-plot').screenshot({ path: join(shots, 'study-supercap.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

// Text and bar boxes of an SVG as Chromium renders them; pairs that overlap.
async function overlapsIn(ctx, svg) {
  const p = await ctx.newPage();
  await p.setContent(`<!doctype html><body style="margin:0">${svg}</body>`);
  const found = await p.evaluate(() => {
    const boxes = [];
    for (const t of document.querySelectorAll('text')) {
      const b = t.getBBox();
      if (t.textContent.trim()) boxes.push({ what: `text "${t.textContent}"`, x: b.x, y: b.y, w: b.width, h: b.height });
    }
    for (const r of document.querySelectorAll('rect')) {
      const b = r.getBBox();
      const fill = (r.getAttribute('fill') ?? '').toLowerCase();
      if (fill === '#0f3d5e') boxes.push({ what: 'bar', x: b.x, y: b.y, w: b.width, h: b.height });
    }
    const hit = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
    const out = [];
    for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) {
      if (boxes[i].what === 'bar' && boxes[j].what === 'bar') continue;
      if (hit(boxes[i], boxes[j])) out.push(`${boxes[i].what} × ${boxes[j].what} at ${[boxes[j].x, boxes[j].y].map(Math.round)}`);
    }
    return { out, texts: boxes.filter((b) => b.what !== 'bar').length };
  });
  await p.close();
  return found;
}

test('the energy Sankey has no label over another label or a bar', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 }, acceptDownloads: true });
  const { page, errors } = await open(ctx);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#sankey-svg')]);
  const svg = await (await import('node:fs/promises')).readFile(await download.path(), 'utf8');
  assert.match(svg, />\s*motor( loss)?\s*</);
  // A long name may be wrapped at a hyphen to fit between the columns (transmiss- / ion).
  assert.match(svg, /transmiss/);
  assert.match(svg, /freewheel/);
  const { out, texts } = await overlapsIn(ctx, svg);
  assert.ok(texts > 14, `${texts} labels`);
  assert.deepEqual(out, []);
  await page.locator('#sankey').screenshot({ path: join(shots, 'sankey-1366.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the map has a colour scale, distance marks, the direction of travel and its own motoring colour', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  assert.match(await page.textContent('#map-scale-title'), /^speed, km\/h:$/);
  assert.match(await page.textContent('#map-scale-low'), /^[\d.]+ km\/h$/);
  assert.match(await page.textContent('#map-scale-high'), /^[\d.]+ km\/h$/);
  const bg = await page.$eval('#map-scale-bar', (e) => getComputedStyle(e).backgroundImage);
  assert.match(bg, /linear-gradient/);
  const motoring = await page.$eval('#map-motoring-swatch', (e) => getComputedStyle(e).backgroundColor);
  assert.equal(motoring, 'rgba(190, 0, 190, 0.5)');
  assert.match(await page.textContent('#map-motoring-text'), /motoring section.*100 m.*direction of travel/);
  await page.selectOption('#colour-by', 'elevation_m');
  assert.match(await page.textContent('#map-scale-title'), /^elevation, m:$/);
  await page.locator('#map').screenshot({ path: join(shots, 'map-1366.png') });
  await page.locator('#traces').screenshot({ path: join(shots, 'traces-1366.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

// Page boxes, for the layout tests.
const box = (page, sel) => page.locator(sel).first().boundingBox();

test('at 1366×768 the score and the map are in view together, and the sections table fits', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  const s = await box(page, '[data-key="score"]');
  const m = await box(page, '#map');
  for (const [name, b] of [['score', s], ['map', m]]) {
    assert.ok(b.y >= 0 && b.y + b.height <= 768, `${name} at ${b.y}..${b.y + b.height}`);
  }
  // The track summary (its corner list) is folded away.
  assert.equal(await page.$eval('#track-details', (d) => d.open), false);
  // Every cell of the sections table inside its panel; the Delete button's text whole.
  const panel = await box(page, '#track-panel');
  const table = await box(page, '#sections');
  assert.ok(table.x + table.width <= panel.x + panel.width, `table to ${table.x + table.width}, panel to ${panel.x + panel.width}`);
  const cut = await page.$$eval('#sections button', (bs) => bs.filter((b) => b.scrollWidth > b.clientWidth).map((b) => b.textContent));
  assert.deepEqual(cut, []);
  const last = await box(page, '#sections tbody tr td:last-child button');
  assert.ok(last.x + last.width <= panel.x + panel.width, 'the Delete button inside the panel');
  await page.screenshot({ path: join(shots, 'layout-1366.png') });
  // While dragging on the map, both stay in view.
  const a = await page.evaluate(() => window.studioTest.pixel('map', 700));
  await page.mouse.move(a.x, a.y); await page.mouse.down();
  await page.mouse.move(a.x + 20, a.y + 10);
  for (const sel of ['[data-key="score"]', '#map']) {
    const b = await box(page, sel);
    assert.ok(b.y >= 0 && b.y + b.height <= 768, `${sel} at ${b.y}..${b.y + b.height} while dragging`);
  }
  await page.mouse.up();
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('on a 390 px phone nothing scrolls sideways and the score comes first', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true, acceptDownloads: true });
  const { page, errors } = await open(ctx);
  const over = await page.evaluate(() => [...document.querySelectorAll('body *')].filter((e) => { const r = e.getBoundingClientRect(); return r.width > 0 && r.right > 390.5; }).map((e) => `${e.tagName}#${e.id}.${e.className} ${Math.round(e.getBoundingClientRect().right)}`).slice(0, 12));
  assert.deepEqual(over, []);
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(wide <= 390, `page is ${wide} px wide`);
  const s = await box(page, '[data-key="score"]');
  const editor = await box(page, '#editor');
  const map = await box(page, '#map');
  assert.ok(s.y < editor.y && s.y < map.y, `score at ${s.y}, editor at ${editor.y}, map at ${map.y}`);
  assert.ok(s.y + s.height <= 844, 'the score is on the first screen');
  await page.screenshot({ path: join(shots, 'phone-390.png') });
  // The Sankey at the phone's width: still no label over another or over a bar.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#sankey-svg')]);
  const svg = await (await import('node:fs/promises')).readFile(await download.path(), 'utf8');
  const width = Number(svg.match(/<svg width="(\d+)"/)[1]);
  assert.ok(width < 380, `the Sankey is ${width} px wide`);
  assert.deepEqual((await overlapsIn(ctx, svg)).out, []);
  await page.locator('#sankey').screenshot({ path: join(shots, 'sankey-390.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('screenshots at 1920×1080 and at 2×', async () => {
  for (const [name, opts] of [['layout-1920.png', { viewport: { width: 1920, height: 1080 } }], ['layout-1366-2x.png', { viewport: { width: 1366, height: 768 }, deviceScaleFactor: 2 }]]) {
    const ctx = await browserOf().newContext(opts);
    const { page, errors } = await open(ctx);
    // No developer leftovers in view.
    assert.doesNotMatch(await page.innerText('main'), /frames drawn/);
    await page.screenshot({ path: join(shots, name) });
    assert.deepEqual(errors, []);
    await ctx.close();
  }
});

test('a glossary reached from ? marks, sources as tags, no developer leftovers', async () => {
  const ctx = await browserOf().newContext({ viewport: { width: 1366, height: 768 } });
  const { page, errors } = await open(ctx);
  const entries = await page.$$eval('#glossary-list dt', (d) => d.map((x) => x.textContent));
  for (const t of ['km/m³', 'feasible', 'DP bound', 'power cycles', 'Adaptive Sections']) assert.ok(entries.includes(t), t);
  // A ? next to a term leads to its entry.
  const q = page.locator('a.q[href="#g-dp-bound"]');
  assert.equal(await q.count(), 1);
  assert.match(await q.getAttribute('title'), /^DP bound: An estimate of the least energy/);
  await q.click();
  assert.equal(await page.evaluate(() => location.hash), '', 'the address (a share link) is left alone');
  assert.match(await page.getAttribute('#g-dp-bound', 'class'), /current/);
  const dt = await box(page, '#g-dp-bound');
  assert.ok(dt.y >= 0 && dt.y < 768, 'the entry is scrolled into view');
  await page.evaluate(() => scrollTo(0, 0));
  // The score's unit has its ? right beside the score (on the score's row).
  const sq = page.locator('#results a.q[href="#g-km-per-m3"]');
  assert.equal(await sq.count(), 1);
  const [qb, sb] = [await sq.boundingBox(), await box(page, '[data-key="score"]')];
  assert.ok(Math.abs(qb.y - sb.y) < 30 && qb.x < sb.x, 'the ? sits on the score\'s row, before it');
  // Provenance is a small "source" tag with the details on hover, not text under the field.
  const field = page.locator('#f-powertrain-dcdc_efficiency').locator('xpath=..');
  const tag = field.locator('.source-tag');
  assert.equal(await tag.textContent(), 'source');
  assert.equal(await tag.getAttribute('title'), 'seed Table 4.1');
  // The details are for hover and screen readers only (a 1 px clipped span).
  const visible = await field.evaluate((e) => { const c = e.cloneNode(true); c.querySelectorAll('.sr-only').forEach((x) => x.remove()); return c.textContent; });
  assert.doesNotMatch(visible, /seed Table|MODEL\.md|§/);
  assert.ok((await field.locator('.sr-only').boundingBox()).width <= 1);
  assert.doesNotMatch(await page.innerText('#editor'), /MODEL\.md §|provenance:/);
  // No developer leftovers.
  assert.doesNotMatch(await page.innerText('body'), /frames drawn/);
  assert.deepEqual(errors, []);
  await ctx.close();
});
