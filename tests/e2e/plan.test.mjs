// The driver plan's page (`mileage plan --out plan.html`) in Chromium: printed to PDF it
// fills one A4 landscape sheet per lap plan (one for a car whose laps start at rest, two for
// a flying Prototype: the grid's lap and the flying lap) and one more for the ahead-or-behind
// table, and on a phone's width its rows become cards that need no sideways scrolling.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { setup, root } from './harness.mjs';

const browserOf = setup();
// The native command line as the test command builds it (debug), or a release build.
const built = ['debug', 'release'].map((p) => join(root, 'target', p, 'mileage')).filter(existsSync);
const bin = built[0] ?? join(root, 'target', 'debug', 'mileage');

function planFile(design) {
  const out = join(mkdtempSync(join(tmpdir(), 'plan-')), 'plan.html');
  const args = ['plan', '--out', out];
  if (design) args.push('--design', join(root, 'assets', 'designs', design));
  execFileSync(bin, args, { stdio: 'ignore' });
  return out;
}

const pages = (pdf) => (pdf.toString('latin1').match(/\/Type\s*\/Page(?![s\w])/g) || []).length;

test('the driver plan prints one A4 landscape sheet per lap plan and reads on a phone', async () => {
  assert.ok(existsSync(bin), `${bin}: build the command line first (cargo build)`);
  for (const [design, laps] of [[null, 1], ['battery_prototype.json', 2]]) {
    const ctx = await browserOf().newContext();
    const page = await ctx.newPage();
    await page.goto(`file://${planFile(design)}`);
    assert.equal(await page.locator('section.lap').count(), laps);
    assert.ok(await page.locator('td.what').count() >= 4, 'the actions are rows');
    assert.equal(await page.locator('section.checkpoints').count(), 1, 'the ahead-or-behind table');
    assert.ok(await page.locator('table.checks tbody tr').count() >= 9, 'three checkpoints, three cases each');
    const pdf = await page.pdf({ preferCSSPageSize: true, printBackground: false });
    assert.equal(pages(pdf), laps + 1, `${design ?? 'the default design'}: one sheet per lap plan and one for the table`);
    // A phone on the dashboard: 390 px wide, no sideways scroll.
    await page.setViewportSize({ width: 390, height: 800 });
    const wide = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(wide <= 390, `${wide} px wide on a 390 px screen`);
    await ctx.close();
  }
});
