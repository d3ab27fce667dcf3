// Browser benchmark (not a test): the release wasm build in headless Chromium, beside
// the native figures of the same build. Reports, in one run: one lap (in wasm, and with
// the JS result), edit → lap → every chart redrawn, the whole default optimisation (DP
// bound first, then the GA) as the first run after the page's warm-up, on 1 worker and
// on the page's default pool (and without the bound first), the DP bound
// alone, and the largest study (motors × gear ratios) and the sensitivity study at full
// quality on the default pool. Usage: scripts/build-web && cargo build --release &&
// node tests/e2e/bench.mjs [--no-studies]
import { spawn, execFileSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const studies = !process.argv.includes('--no-studies');
const port = 19000 + Math.floor(Math.random() * 500);
const url = `http://127.0.0.1:${port}/`;
const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', join(root, 'www')], { stdio: 'ignore' });
for (let i = 0; i < 50; i++) { try { await fetch(url); break; } catch { await new Promise((r) => setTimeout(r, 100)); } }
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'] });
const page = await browser.newPage();
await page.goto(url);
await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
const laps = await page.evaluate(() => {
  const time = (f, n) => { for (let i = 0; i < 5; i++) f(); const t0 = performance.now(); for (let i = 0; i < n; i++) f(); return (performance.now() - t0) / n; };
  const lap = time(window.studioBench.lap, 200);
  // The lap alone inside wasm (no JS result object), without and with its trace.
  const inWasm = (trace) => { window.studioBench.laps(20, trace); const t0 = performance.now(); window.studioBench.laps(500, trace); return (performance.now() - t0) / 500; };
  const lap_in_wasm_ms = inWasm(false), lap_with_trace_in_wasm_ms = inWasm(true);
  const redraw = time(window.studioBench.lapAndRedraw, 50);
  return { lap_in_wasm_ms, lap_with_trace_in_wasm_ms, lap_with_trace_and_js_result_ms: lap, simulate_and_redraw_ms: redraw };
});
const defaultWorkers = await page.evaluate(() => Math.max(1, Math.min(8, navigator.hardwareConcurrency || 1)));
async function optimise(workers) {
  await page.fill('#workers', String(workers));
  await page.dispatchEvent('#workers', 'change');
  const t0 = Date.now();
  await page.click('#opt-run');
  // Polled every 5 ms (the default polls once a frame, which rounds the time to 17 ms).
  await page.waitForFunction(() => /finished|cancelled/.test(document.getElementById('opt-progress').textContent), null, { timeout: 900000, polling: 5 });
  const s = (Date.now() - t0) / 1000;
  const text = await page.textContent('#opt-progress');
  return { seconds: s, km_per_m3: Number(text.match(/best (\d+\.\d) km/)?.[1]) };
}
// The user's first run: after the page's workers have warmed up (within a second or two
// of the first draw), as a first click would find them.
await page.waitForFunction(() => window.studioWarm === true, null, { timeout: 60000 });
const optFirst = await optimise(defaultWorkers);
const opt1 = await optimise(1);
const optN = await optimise(defaultWorkers);
// Without the bound first (as --no-bound): timed to "finished", before the bound after it.
await page.uncheck('#opt-from-bound');
const optNoBound = await optimise(defaultWorkers);
await page.check('#opt-from-bound');
await page.waitForFunction(() => /The DP estimates the least any strategy on this track/.test(document.getElementById('opt-progress').textContent), null, { timeout: 900000 });
// The DP bound alone, on the page's thread (the worker solves the same before the GA).
const bound_s = await page.evaluate(async () => {
  const m = await import('./pkg/mileage_studio.js');
  const t0 = performance.now();
  m.solveBound(window.studioTest.designJson(), 'synthetic-london-2016', '', undefined);
  return (performance.now() - t0) / 1000;
});
const study = async (name) => {
  await page.selectOption('#study-name', name);
  const t0 = Date.now();
  await page.click('#study-run');
  await page.waitForFunction((n) => new RegExp(`^${n}: \\d+ points`).test(document.getElementById('study-progress').textContent), name, { timeout: 1800000, polling: 5 });
  return (Date.now() - t0) / 1000;
};
const studyFigures = studies ? { gear_study_s: await study('gear'), sensitivity_study_s: await study('sensitivity') } : {};
await browser.close();
server.kill();
const fig = { ...laps, workers_default: defaultWorkers, optimisation_first_run_default_workers: optFirst, optimisation_1_worker: opt1, optimisation_default_workers: optN, optimisation_default_workers_without_bound: optNoBound, bound_s, ...studyFigures };
console.log(JSON.stringify(fig, null, 1));
// Native, same machine and build: the optimisation (bound first) on 1 thread and on all.
const native = (threads) => JSON.parse(execFileSync(join(root, 'target', 'release', 'mileage'), ['optimize', '--json', '--threads', String(threads)], { encoding: 'utf8' }));
const n1 = native(1), nN = native(defaultWorkers);
console.log(`native whole default optimisation (GA only; the bound before it is not in "seconds"): ${n1.seconds.toFixed(2)} s on 1 thread, ${nN.seconds.toFixed(2)} s on ${defaultWorkers}; best ${n1.result.km_per_m3.toFixed(1)} km/m³`);
