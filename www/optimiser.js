// The optimiser, run in the worker: progress in the core's words, the best strategy's
// traces dashed over the lap as it improves, Cancel, Apply (the core applies the result
// to the design), and the DP bound with the gap to it.
import { $, studio, view, changed, messageOf } from './state.js';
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
});
on(MSG.BOUND, (m) => { $('opt-progress').textContent += ` · ${m.bound.text}`; });
on(MSG.ERROR, (m) => {
  $('opt-progress').textContent = `error: ${m.message}`;
  $('opt-run').disabled = false; $('opt-cancel').disabled = true;
});

export function startOptimiser(settings = {}) {
  memorySamples.length = 0;
  $('opt-run').disabled = true; $('opt-cancel').disabled = false; $('opt-apply').disabled = true;
  send(runMessage(studio.designJson(), view.track, settings));
}
$('opt-run').addEventListener('click', () => startOptimiser());
$('opt-cancel').addEventListener('click', () => send(cancel()));
$('opt-apply').addEventListener('click', () => {
  if (!best) return;
  try {
    studio.applyResult(best);
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = messageOf(e); return; }
  changed({ design: true });
});
