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
  assert.equal(await msg.textContent(), 'Vehicle mass must be more than 0 and at most 2000 kg');
  assert.doesNotMatch(await page.textContent('#editor'), /vehicle_mass_kg|file's units|design:/);
  // The message sits just under the field, not far down the panel.
  const box = await page.locator(f).boundingBox();
  const mbox = await msg.boundingBox();
  assert.ok(mbox.y >= box.y && mbox.y - (box.y + box.height) < 40, `message at ${mbox.y}, field at ${box.y}`);
  assert.equal(await score(page), before);
  // Text that is not a number (the browser hands the core an empty value).
  await page.focus(f); await page.keyboard.press('Control+A'); await page.keyboard.type('abc');
  await page.dispatchEvent(f, 'change');
  assert.equal(await msg.textContent(), 'Vehicle mass: not a number; type a number in kg');
  assert.doesNotMatch(await msg.textContent(), /NaN/);
  // A kept draft shows its message again after a reload.
  await page.fill(f, '2500'); await page.dispatchEvent(f, 'change');
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.equal(await page.locator(`${f}-error`).textContent(), 'Vehicle mass must be more than 0 and at most 2000 kg');
  await page.fill(f, '110'); await page.dispatchEvent(f, 'change');
  assert.equal(await page.locator(`${f}-error`).textContent(), '');
  assert.notEqual(await score(page), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});
