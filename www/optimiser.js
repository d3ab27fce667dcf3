// The optimiser, run in the worker: progress in the core's words, the best strategy's
// traces dashed over the lap as it improves, Cancel, Apply (the core applies the result
// to the design), and the DP bound with the gap to it. The core knows the design a run
// started from: a result found for another design is not applied (the core's message and
// a Re-run button instead), and the finished result is judged on the current design.
import { $, studio, view, changed, onChange, messageOf } from './state.js';
import { MSG, run as runMessage, cancel } from './protocol.js';
import { send, on } from './jobs.js';
import { drawTraces } from './results.js';

let best = null;
// (generation, wasm memory of the worker in bytes) as the optimiser runs, for the benchmark.
export const memorySamples = [];

on(MSG.BEST_TRACES, (m) => { studio.setOverlay(m.traces); drawTraces(); });
on(MSG.PROGRESS, (m) => {
  memorySamples.push([m.progress.generation, m.memory_bytes]);
  $('opt-progress').textContent = m.progress.text;
});
on(MSG.DONE, (m) => {
  best = m.best; studio.setOverlay(null); drawTraces();
  $('opt-run').disabled = false; $('opt-cancel').disabled = true; $('opt-apply').disabled = !m.best;
  $('opt-progress').textContent += m.cancelled ? ' — cancelled (best so far kept)' : ' — finished';
  if (m.best) showVerdict();
  showStale();
});
// The best's lap on the design now on the page (the core simulates it): an invalid one
// is said so next to the optimiser's own figure.
function showVerdict() {
  let v;
  try { v = studio.resultVerdict(best); } catch (e) { v = { valid: false, text: messageOf(e) }; }
  $('opt-progress').dataset.valid = String(v.valid);
  if (!v.valid) $('opt-progress').textContent += ` · on the current design: ${v.text}`;
}
/** Whether the held result is stale: the core's message and the Re-run button. */
function showStale() {
  const t = best ? studio.staleText() : undefined;
  $('opt-stale').textContent = t ?? '';
  $('opt-rerun').hidden = !t;
  return !!t;
}
onChange((what) => { if (!what.live && best) showStale(); });
$('opt-rerun').addEventListener('click', () => startOptimiser());
// The bound after the search: "computing the bound…" while it runs, then its words.
let beforeBound = null;
on(MSG.BOUND, (m) => {
  const p = $('opt-progress');
  if (m.bound.pending) { beforeBound = p.textContent; p.textContent += ' · computing the bound…'; return; }
  p.textContent = `${beforeBound ?? p.textContent} · ${m.bound.text}`;
  beforeBound = null;
});
on(MSG.ERROR, (m) => {
  $('opt-progress').textContent = `error: ${m.message}`;
  $('opt-run').disabled = false; $('opt-cancel').disabled = true;
});

export function startOptimiser(settings = {}) {
  memorySamples.length = 0;
  best = null; showStale();
  studio.beginRun();
  $('opt-progress').textContent = 'starting…'; delete $('opt-progress').dataset.valid;
  $('opt-run').disabled = true; $('opt-cancel').disabled = false; $('opt-apply').disabled = true;
  // From the bound (the DP solved first, its policy seeding the search) as `mileage
  // optimize` does, or without it as `mileage optimize --no-bound`: quicker, a little
  // further from the optimum, the bound then solved after the search for the gap.
  send({ ...runMessage(studio.designJson(), view.track, { ...studio.optimiserSettings(), ...settings }), seedFromBound: $('opt-from-bound').checked });
}
// The optimiser's sections (an edit the core keeps, which a sections study's point sets
// and Undo takes back).
$('opt-sections').value = studio.optimiserSections();
$('opt-sections').addEventListener('change', () => {
  try { studio.setOptimiserSections(Number($('opt-sections').value)); $('opt-stale').textContent = ''; } catch (e) { $('opt-stale').textContent = messageOf(e); }
  $('opt-sections').value = studio.optimiserSections();
  changed({});
});
onChange(() => { $('opt-sections').value = studio.optimiserSections(); });
const FROM_BOUND = 'mileage-studio.from-bound';
$('opt-from-bound').checked = localStorage.getItem(FROM_BOUND) !== 'no';
$('opt-from-bound').addEventListener('change', (e) => localStorage.setItem(FROM_BOUND, e.target.checked ? 'yes' : 'no'));
$('opt-run').addEventListener('click', () => startOptimiser());
$('opt-cancel').addEventListener('click', () => send(cancel()));
$('opt-apply').addEventListener('click', () => {
  if (!best || showStale()) return;
  try {
    studio.applyResult(best);
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = messageOf(e); return; }
  changed({ design: true });
});
