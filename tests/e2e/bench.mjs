// Browser benchmark (not a test): the release wasm build in headless Chromium, beside
// the native figures. Usage: scripts/build-web && node tests/e2e/bench.mjs
import { spawn, execFileSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const port = 19000 + Math.floor(Math.random() * 500);
const url = `http://127.0.0.1:${port}/`;
const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', join(root, 'www')], { stdio: 'ignore' });
for (let i = 0; i < 50; i++) { try { await fetch(url); break; } catch { await new Promise((r) => setTimeout(r, 100)); } }
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'] });
const page = await browser.newPage();
await page.goto(url);
await page.waitForFunction(() => window.studioReady === true, null, { timeout: 30000 });
const fig = await page.evaluate(async () => {
  const time = (f, n) => { for (let i = 0; i < 5; i++) f(); const t0 = performance.now(); for (let i = 0; i < n; i++) f(); return (performance.now() - t0) / n; };
  const lap = time(window.studioBench.lap, 200);
  // The lap alone inside wasm (no JS result object), without and with its trace.
  const inWasm = (trace) => { window.studioBench.laps(20, trace); const t0 = performance.now(); window.studioBench.laps(500, trace); return (performance.now() - t0) / 500; };
  const lap_in_wasm_ms = inWasm(false), lap_with_trace_in_wasm_ms = inWasm(true);
  const redraw = time(window.studioBench.lapAndRedraw, 50);
  const t0 = performance.now();
  document.getElementById('opt-run').click();
  await new Promise((resolve) => { const id = setInterval(() => { if (/finished|cancelled/.test(document.getElementById('opt-progress').textContent)) { clearInterval(id); resolve(); } }, 20); });
  const optimisation_s = (performance.now() - t0) / 1000;
  // Memory of the worker's wasm instance over a long run (2000 generations).
  window.studioBench.optimise({ generations: 2000, polish_evaluations: 0 });
  await new Promise((resolve) => { const id = setInterval(() => { if (/finished|cancelled/.test(document.getElementById('opt-progress').textContent) && window.studioBench.memorySamples.length > 1900) { clearInterval(id); resolve(); } }, 50); });
  const m = window.studioBench.memorySamples;
  const at = (g) => m.find(([gen]) => gen >= g)?.[1];
  return { lap_in_wasm_ms, lap_with_trace_in_wasm_ms, lap_with_trace_and_js_result_ms: lap, simulate_and_redraw_ms: redraw, optimisation_s, wasm_memory_bytes_at_generation: { 10: at(10), 100: at(100), 1000: at(1000), 2000: at(2000) } };
});
await browser.close();
server.kill();
console.log(JSON.stringify(fig, null, 1));
// Native, same machine: the lap with trace (the page simulates with its trace).
const native = execFileSync(join(root, 'target', 'release', 'mileage'), ['optimize', '--json', '--no-bound'], { encoding: 'utf8' });
console.log(`native whole default optimisation: ${JSON.parse(native).seconds.toFixed(2)} s`);
