// Results a student can trust: the rules this track is run under and, when the design's
// strategy did not fit the track, the core's note with a button to optimise for it; the
// pinned baseline (Pin, Clear, and the core's Δ rows under the lap) and "Compare at the
// optimum" (the baseline and this design each re-optimised in the worker, one job after
// the other, and the core's comparison of the two); the lap's traces as CSV. Every word
// and number here is the core's.
import { $, studio, onChange, messageOf, download } from './state.js';
import { drawTraces } from './results.js';
import { buildFields } from './editor.js';
import { startOptimiser, runJob, onBusy, optimiserBusy } from './optimiser.js';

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
  showCompareButton();
}

/** "Compare at the optimum": enabled with a baseline on this track and no run going. */
function showCompareButton() {
  const why = studio.compareRefusal();
  const b = $('compare-optimum');
  b.disabled = !!why || optimiserBusy();
  b.title = why ?? 'Re-optimise the baseline and this design, and compare their best laps';
}
onBusy(() => showCompareButton());

function clearComparison() {
  $('compare-rows').replaceChildren();
  $('compare-sentence').textContent = '';
}
// The two runs, one after the other: the baseline's design, then this one's.
$('compare-optimum').addEventListener('click', () => {
  const designs = [studio.baselineDesignJson(), studio.designJson()];
  if (!designs[0]) return;
  clearComparison();
  studio.beginCompare();
  const bests = [];
  const progress = $('compare-progress');
  const finish = (cancelled) => {
    if (cancelled) { progress.textContent = 'Comparison cancelled.'; return; }
    let c;
    try { c = studio.optimumComparison(bests[0] ?? null, bests[1] ?? null); } catch (e) { progress.textContent = messageOf(e); return; }
    progress.textContent = '';
    $('compare-rows').replaceChildren(...c.rows.flatMap(({ key, text }) => {
      const a = document.createElement('span'); a.textContent = key;
      const b = document.createElement('span'); b.textContent = text; b.dataset.key = key;
      return [a, b];
    }));
    $('compare-sentence').textContent = c.sentence;
  };
  const step = (k) => {
    let cancelled = false;
    const next = () => { if (cancelled) finish(true); else if (k === 0) step(1); else finish(false); };
    runJob(designs[k], {
      started: () => { progress.textContent = studio.compareProgressText(k, 'starting…'); },
      progress: (m) => { progress.textContent = studio.compareProgressText(k, m.progress.text); },
      done: (m) => { bests[k] = m.best; cancelled = m.cancelled; if (!m.best) next(); },
      bound: (m) => { if (!m.bound.pending) next(); },
      error: (m) => { progress.textContent = studio.compareProgressText(k, `error: ${m.message}`); },
    });
  };
  step(0);
});

$('pin-baseline').addEventListener('click', () => {
  try { studio.pinBaseline(); } catch (e) { $('baseline-rows').textContent = messageOf(e); return; }
  showBaseline(); drawTraces();
});
$('clear-baseline').addEventListener('click', () => { studio.clearBaseline(); clearComparison(); showBaseline(); drawTraces(); });
$('traces-csv').addEventListener('click', () => {
  download('lap-traces.csv', new Blob([studio.traceCsv()], { type: 'text/csv' }));
});
// Its progress and Apply show under the button too (a run asked for while another goes
// starts when it ends).
$('strategy-optimise').addEventListener('click', () => startOptimiser({}, 'track'));

onChange((what) => {
  if (what.live) { showBaseline(); return; }
  // A comparison describes the design it was made for.
  clearComparison();
  // A new track brings its own rules into the design: the fields show them.
  if (what.track && !what.design) buildFields();
  showTrackNotes(); showBaseline();
});
