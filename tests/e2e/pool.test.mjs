// The pool of workers: the optimiser (which says it computes the bound first) gives the
// same result bit for bit for 1 and 3 workers, and a running study can be cancelled, keeps its points done, and the next
// study runs on a fresh pool.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setup, open, score, strategy } from './harness.mjs';

const browserOf = setup();

async function optimiseWith(workers) {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.fill('#workers', String(workers));
  await page.dispatchEvent('#workers', 'change');
  assert.equal(await page.inputValue('#workers'), String(workers));
  await page.click('#opt-run');
  // The DP bound is solved first (to seed the search), and the page says so meanwhile.
  await page.waitForFunction(() => /computing the bound/.test(document.getElementById('opt-progress').textContent), null, { timeout: 30000 });
  await page.waitForFunction(() => /finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 180000 });
  const text = await page.textContent('#opt-progress');
  // Seeded from the bound, the search converges well before its 250 generations, says
  // so, and polishes.
  assert.match(text, /converged at generation \d+ of 250 \(the best stopped improving\)/);
  await page.click('#opt-apply');
  const result = { strategy: await strategy(page), score: await score(page), progress: text.split(' — ')[0] };
  assert.deepEqual(errors, []);
  await ctx.close();
  return result;
}

test('the optimiser gives the same best on 1 worker and on 3', async () => {
  const one = await optimiseWith(1);
  const three = await optimiseWith(3);
  assert.deepEqual(three.strategy, one.strategy);
  assert.equal(three.score, one.score);
  assert.equal(three.progress, one.progress);
});

test('a study can be cancelled and keeps its points; the next one runs in full', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.fill('#workers', '2');
  await page.dispatchEvent('#workers', 'change');
  // One seed per point: this test is not about the seeds' spread (tests/e2e/studies.test.mjs is), and CI stays quick.
  await page.fill('#study-seeds', '1');
  await page.selectOption('#study-name', 'sections');
  await page.click('#study-run');
  assert.equal(await page.isDisabled('#study-cancel'), false);
  // While it runs it says which points, by name, and the bar follows.
  await page.waitForFunction(() => /running point \d+ of \d+: /.test(document.getElementById('study-progress').textContent), null, { timeout: 60000 });
  await page.waitForFunction(() => /^[1-9]\d* of \d+ points done/.test(document.getElementById('study-progress').textContent), null, { timeout: 180000 });
  assert.ok(await page.evaluate(() => document.getElementById('study-bar').value >= 1));
  await page.click('#study-cancel');
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('study-progress').textContent), null, { timeout: 30000 });
  const text = await page.textContent('#study-progress');
  const kept = Number(text.match(/sections: (\d+) points?/)?.[1]);
  assert.ok(kept >= 1, text);
  assert.equal(await page.isDisabled('#study-run'), false);
  assert.equal(await page.isDisabled('#study-cancel'), true);
  // The next study runs to the end (the cancelled workers were replaced).
  await page.selectOption('#study-name', 'time-limit');
  await page.click('#study-run');
  await page.waitForFunction(() => /time-limit: 6 points/.test(document.getElementById('study-progress').textContent), null, { timeout: 180000 });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('without the bound the search starts at once (as --no-bound), and the choice is kept', async () => {
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  assert.equal(await page.isChecked('#opt-from-bound'), true);
  await page.uncheck('#opt-from-bound');
  await page.reload();
  await page.waitForFunction(() => window.studioReady === true);
  assert.equal(await page.isChecked('#opt-from-bound'), false);
  // Every text the progress line shows during the run.
  await page.evaluate(() => {
    window.seen = [];
    new MutationObserver(() => window.seen.push(document.getElementById('opt-progress').textContent))
      .observe(document.getElementById('opt-progress'), { childList: true, characterData: true, subtree: true });
  });
  await page.click('#opt-run');
  await page.waitForFunction(() => /finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 180000 });
  const seen = await page.evaluate(() => window.seen);
  assert.ok(seen.some((t) => /generation 1 of 250/.test(t)), 'it reports generations');
  assert.ok(!seen.some((t) => /computing the bound \(/.test(t)), 'no bound before the search');
  // The bound follows the search, said so while it runs, then in words.
  await page.waitForFunction(() => /finished · The DP estimates the least any strategy on this track can use at about/.test(document.getElementById('opt-progress').textContent), null, { timeout: 180000 });
  const after = await page.evaluate(() => window.seen);
  assert.ok(after.some((t) => /finished · computing the bound…$/.test(t)), 'computing the bound… after the search');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('once the page has drawn, its workers warm up; a run asked for at once (before or during the warm-up) gives the best one after it gives', async () => {
  // A run asked for as soon as the page is ready: the warm-up may not have started yet.
  const ctx = await browserOf().newContext();
  const { page, errors } = await open(ctx);
  await page.click('#opt-run');
  await page.waitForFunction(() => /finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 180000 });
  await page.waitForFunction(() => window.studioWarm === true, null, { timeout: 60000 });
  await page.click('#opt-apply');
  const early = { strategy: await strategy(page), score: await score(page) };
  assert.deepEqual(errors, []);
  await ctx.close();
  // The same run after the warm-up is over.
  const ctx2 = await browserOf().newContext();
  const second = await open(ctx2);
  await second.page.waitForFunction(() => window.studioWarm === true, null, { timeout: 60000 });
  await second.page.click('#opt-run');
  await second.page.waitForFunction(() => /finished/.test(document.getElementById('opt-progress').textContent), null, { timeout: 180000 });
  await second.page.click('#opt-apply');
  assert.deepEqual({ strategy: await strategy(second.page), score: await score(second.page) }, early);
  assert.deepEqual(second.errors, []);
  await ctx2.close();
});
