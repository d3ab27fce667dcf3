// Mileage Studio page: wires the DOM to the wasm API. Every number shown is computed in
// Rust; the modules only move values between inputs, the core and the canvases:
// state.js (the core Studio and what the page keeps of it), editor.js (design fields and
// file), map.js (track, map, profile, strip, drags), sections.js (the strategy table),
// results.js (lap, traces, charts), logs.js (a logged lap and the calibration),
// optimiser.js and studies.js (the worker's jobs, messages in protocol.js), history.js
// (undo and redo over the core's history), offline.js (the service worker, sw.js),
// trust.js (the track's rules and notes, the baseline, the traces as CSV).
import { $, studio } from './state.js';
import { buildFields, showMigration } from './editor.js';
import { showSummary, drawMap, pagePixel } from './map.js';
import { drawSections } from './sections.js';
import { run, redraw, counters, drawTraces, drawLapCharts } from './results.js';
import { startOptimiser, memorySamples } from './optimiser.js';
import { drawStudyPlot } from './studies.js';
import { showLog } from './logs.js';
import { showHistory } from './history.js';
import './offline.js';
import { showTrackNotes, showBaseline } from './trust.js';
import './glossary.js';
import './attempt.js';
import './plan.js';
import './robustness.js';
import { send, on } from './jobs.js';
import { MSG, warm } from './protocol.js';

// A resize or a new devicePixelRatio (zoom, another screen): the core sizes every canvas
// again on the next draw.
let resizePending = false;
function onResize() {
  if (resizePending) return;
  resizePending = true;
  requestAnimationFrame(() => { resizePending = false; redraw(); drawStudyPlot(); });
}
addEventListener('resize', onResize);
(function watchDpr() {
  matchMedia(`(resolution: ${devicePixelRatio}dppx)`).addEventListener('change', () => { onResize(); watchDpr(); }, { once: true });
})();

// For the end-to-end tests: page pixels of a lap position, the strategy, and counters.
window.studioTest = {
  get runs() { return counters.runs; },
  set runs(n) { counters.runs = n; },
  pixel: pagePixel,
  strategy: () => studio.strategy(),
  designJson: () => studio.designJson(),
  optimiserOverlay: () => studio.hasOverlay(),
  logReport: () => studio.logReport(),
  // Milliseconds per call of each part of a redraw (for finding what a frame costs).
  timings() {
    const t = (f, n = 20) => { f(); const t0 = performance.now(); for (let i = 0; i < n; i++) f(); return (performance.now() - t0) / n; };
    return { simulate: t(() => studio.simulate()), map: t(drawMap), sections: t(drawSections), efficiency_map_and_sankey: t(drawLapCharts), traces: t(drawTraces), run: t(run) };
  },
};
// For the browser benchmark: the page's own lap and redraw, timed from outside.
window.studioBench = { lap: () => studio.simulate(), laps: (n, trace) => studio.benchLaps(n, trace), lapAndRedraw: () => run(), optimise: startOptimiser, memorySamples };

// Frames keep coming while the optimiser runs (shown so a test and a user can see it).
let frames = 0;
(function tick() { frames++; $('frames').textContent = `frames drawn: ${frames}`; requestAnimationFrame(tick); })(); // #frames is hidden: for tests only

buildFields();
showMigration();
showSummary();
drawSections();
run();
showLog();
showHistory();
showTrackNotes();
showBaseline();
window.studioReady = true;
// Once the page has drawn, start the workers and run their warm-up (a browser compiles
// WebAssembly for speed only after it has run a while): the first optimisation then runs
// at full speed. `studioWarm` tells the tests and the benchmark it is done.
on(MSG.WARMED, () => { window.studioWarm = true; });
(window.requestIdleCallback ?? ((f) => setTimeout(f, 200)))(() => send(warm()), { timeout: 2000 });
