// Share links: "Copy link" puts a compressed link (design and track, an imported track's
// file too) on the clipboard; opening it loads its design once, then the address no
// longer overrides later edits; a cut or garbled link says so and keeps the work.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { setup, open, score, root, tracks, url } from './harness.mjs';

const browserOf = setup();
const shots = join(root, 'target', 'e2e');
const clipboard = { permissions: ['clipboard-read', 'clipboard-write'] };
const mass = (page) => page.inputValue('#f-vehicle-vehicle_mass_kg');
async function setMass(page, kg) {
  await page.fill('#f-vehicle-vehicle_mass_kg', String(kg));
  await page.dispatchEvent('#f-vehicle-vehicle_mass_kg', 'change');
}
/** Presses Copy link; returns the link from the clipboard (the box shows the same). */
async function copyLink(page) {
  await page.click('#share');
  await page.waitForFunction(() => /^Link copied/.test(document.getElementById('share-note').textContent));
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(link, await page.inputValue('#share-link'));
  return link;
}
async function openLink(ctx, link) {
  const page = await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(link);
  await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
  return { page, errors };
}

test('Copy link gives a short link; opening it loads the design once, then a reload keeps later edits', async () => {
  const a = await browserOf().newContext(clipboard);
  const { page, errors } = await open(a);
  await setMass(page, 110);
  const s = await score(page);
  const link = await copyLink(page);
  assert.match(link, /#z=[A-Za-z0-9_-]+$/);
  console.log(`default design (mass 110 kg) link: ${link.length} characters`);
  assert.ok(link.length < 2600, `${link.length} characters`);
  assert.match(await page.textContent('#share-note'), new RegExp(`^Link copied \\(${link.length.toLocaleString('en')} characters\\): it carries the design and the built-in track synthetic-london-2016\\.$`));
  assert.deepEqual(errors, []);
  await a.close();

  const b = await browserOf().newContext();
  const { page: p2, errors: e2 } = await openLink(b, link);
  assert.equal(await score(p2), s);
  assert.equal(await mass(p2), '110');
  assert.match(await p2.textContent('#link-note'), /^Opened the shared design on the built-in track synthetic-london-2016\./);
  assert.equal(await p2.isVisible('#link-note'), true);
  // The link has left the address; an edit after it survives a reload.
  assert.equal(p2.url(), url);
  await setMass(p2, 115);
  await p2.reload();
  await p2.waitForFunction(() => window.studioReady === true);
  assert.equal(await mass(p2), '115');
  assert.equal(await p2.isHidden('#link-note'), true);
  assert.deepEqual(e2, []);
  await b.close();
});

test('a cut or garbled link says so on the page and keeps the current work', async () => {
  const a = await browserOf().newContext(clipboard);
  const { page } = await open(a);
  await setMass(page, 120);
  const link = await copyLink(page);
  await a.close();

  const b = await browserOf().newContext();
  const { page: p2, errors } = await open(b);
  await setMass(p2, 123);
  const kept = await score(p2);
  for (const bad of [link.slice(0, link.length - 37), link.slice(0, link.indexOf('#') + 200), link.replace(/#z=(.{30})./, '#z=$1!')]) {
    await p2.goto(bad);
    await p2.waitForFunction(() => window.studioReady === true);
    assert.equal(await mass(p2), '123');
    assert.equal(await score(p2), kept);
    assert.match(await p2.textContent('#link-note'), /^This share link cannot be opened: .*Your current work is kept\.$/);
    assert.equal(await p2.getAttribute('#link-note', 'class'), 'refused');
    assert.equal(p2.url(), url);
  }
  mkdirSync(shots, { recursive: true });
  await p2.screenshot({ path: join(shots, 'share-refused.png') });
  // An anchor in the page is no link: no note, no reload, the address keeps it.
  await p2.reload();
  await p2.waitForFunction(() => window.studioReady === true);
  await p2.evaluate(() => { window.notReloaded = true; location.hash = 'results-panel'; });
  await p2.goto(`${url}#editor`);
  await p2.waitForFunction(() => window.studioReady === true);
  assert.equal(p2.url(), `${url}#editor`);
  assert.equal(await p2.evaluate(() => window.notReloaded), true);
  assert.equal(await p2.isHidden('#link-note'), true);
  assert.equal(await mass(p2), '123');
  assert.deepEqual(errors, []);
  await b.close();
});

test('the work a link replaced comes back with Undo', async () => {
  const a = await browserOf().newContext(clipboard);
  const { page } = await open(a);
  await setMass(page, 110);
  const link = await copyLink(page);
  await a.close();

  const b = await browserOf().newContext();
  const { page: p2, errors } = await open(b);
  await setMass(p2, 123);
  await p2.goto(link);
  await p2.waitForFunction(() => window.studioReady === true);
  assert.equal(await mass(p2), '110');
  assert.match(await p2.textContent('#link-note'), /It replaces the work this browser had: Undo \(top right, or Ctrl\+Z\) brings that back\./);
  await p2.click('#undo');
  assert.equal(await mass(p2), '123');
  assert.deepEqual(errors, []);
  await b.close();
});

test('an imported track travels in the link, compressed', async () => {
  const a = await browserOf().newContext(clipboard);
  const { page, errors } = await open(a);
  await page.setInputFiles('#track-file', join(tracks, 'silesia_ring_2025.csv'));
  await page.waitForFunction(() => document.getElementById('track-summary').textContent.includes('1319.6'));
  await setMass(page, 112);
  const s = await score(page);
  const link = await copyLink(page);
  console.log(`design with the imported Silesia Ring file: ${link.length} characters`);
  assert.match(await page.textContent('#share-note'), /it carries the design and the imported track silesia_ring_2025\.csv \(its file, compressed, in the link\)\./);
  assert.deepEqual(errors, []);
  await a.close();

  const b = await browserOf().newContext();
  const { page: p2, errors: e2 } = await openLink(b, link);
  assert.match(await p2.textContent('#track-summary'), /1319\.6/);
  assert.equal(await score(p2), s);
  assert.match(await p2.textContent('#link-note'), /the imported track silesia_ring_2025\.csv/);
  assert.deepEqual(e2, []);
  await b.close();
});

test('the link notes fit the screen at 1366×768, 1920×1080, 2× and 390 px (screenshots)', async () => {
  const a = await browserOf().newContext(clipboard);
  const { page } = await open(a);
  const link = await copyLink(page);
  await a.close();
  mkdirSync(shots, { recursive: true });
  const sizes = [
    ['1366', { viewport: { width: 1366, height: 768 } }],
    ['1920', { viewport: { width: 1920, height: 1080 } }],
    ['2x', { viewport: { width: 1366, height: 768 }, deviceScaleFactor: 2 }],
    ['390', { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true }],
  ];
  for (const [name, options] of sizes) {
    const ctx = await browserOf().newContext({ ...options, ...clipboard });
    const { page: p, errors } = await openLink(ctx, link);
    // The note on opening is in the header, within the screen's width.
    const width = await p.evaluate(() => document.documentElement.clientWidth);
    const r = await p.locator('#link-note').boundingBox();
    assert.ok(r.x >= 0 && r.x + r.width <= width + 0.5, `#link-note at ${name}: ${JSON.stringify(r)} in ${width}`);
    await p.screenshot({ path: join(shots, `share-${name}.png`) });
    // The copy note wraps within its panel.
    await p.click('#share');
    await p.waitForFunction(() => /^Link copied/.test(document.getElementById('share-note').textContent));
    const [note, panel] = await Promise.all([p.locator('#share-note').boundingBox(), p.locator('#editor').boundingBox()]);
    assert.ok(note.x + note.width <= panel.x + panel.width + 0.5, `#share-note at ${name}: ${JSON.stringify(note)} in ${JSON.stringify(panel)}`);
    await p.locator('#share-note').scrollIntoViewIfNeeded();
    await p.screenshot({ path: join(shots, `share-copy-${name}.png`) });
    assert.deepEqual(errors, []);
    await ctx.close();
  }
});
