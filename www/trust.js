// Results a student can trust: the rules this track is run under and, when the design's
// strategy did not fit the track, the core's note with a button to optimise for it; the
// pinned baseline (Pin, Clear, and the core's Δ rows under the lap); the lap's traces
// as CSV. Every word and number here is the core's.
import { $, studio, onChange, messageOf, download } from './state.js';
import { drawTraces } from './results.js';
import { buildFields } from './editor.js';
import { startOptimiser } from './optimiser.js';

/** The track's rules and the strategy note (after every change). */
export function showTrackNotes() {
  $('track-rules').textContent = studio.rulesText();
  const note = studio.strategyNote();
  $('strategy-note').textContent = note ?? '';
  $('strategy-optimise').hidden = !note;
}

/** The Δ rows of the lap against the baseline (empty without one). */
export function showBaseline() {
  $('baseline-rows').replaceChildren(...studio.baselineRows().flatMap(({ key, text }) => {
    const a = document.createElement('span'); a.textContent = key;
    const b = document.createElement('span'); b.textContent = text; b.dataset.key = key;
    return [a, b];
  }));
  $('clear-baseline').disabled = !studio.hasBaseline();
}

$('pin-baseline').addEventListener('click', () => {
  try { studio.pinBaseline(); } catch (e) { $('baseline-rows').textContent = messageOf(e); return; }
  showBaseline(); drawTraces();
});
$('clear-baseline').addEventListener('click', () => { studio.clearBaseline(); showBaseline(); drawTraces(); });
$('traces-csv').addEventListener('click', () => {
  download('lap-traces.csv', new Blob([studio.traceCsv()], { type: 'text/csv' }));
});
// (not while a run is going: Optimise is disabled then, and so is this in effect)
$('strategy-optimise').addEventListener('click', () => { if (!$('opt-run').disabled) startOptimiser(); });

onChange((what) => {
  if (what.live) { showBaseline(); return; }
  // A new track brings its own rules into the design: the fields show them.
  if (what.track && !what.design) buildFields();
  showTrackNotes(); showBaseline();
});
