// The lap: simulate on every change, the core's result rows and violations (each with
// its place, clickable to the map), the traces with the hover read-out, the efficiency
// map with the lap's operating points and the energy Sankey diagram, all drawn by the
// core (plotters) on canvases it sizes to devicePixelRatio.
import { traceAxes } from './pkg/mileage_studio.js';
import { $, studio, view, onChange, download } from './state.js';
import { drawMap, markNode, markAt } from './map.js';
import { drawSections } from './sections.js';
import { termLink } from './glossary.js';

for (const [column, label] of traceAxes()) {
  const o = document.createElement('option');
  o.value = column; o.textContent = label;
  $('trace-x').append(o);
}

export const counters = { runs: 0 };
let hasLap = false;

export function run() {
  counters.runs++;
  const r = studio.simulate();
  hasLap = true;
  $('results').replaceChildren(...studio.resultRows().flatMap(({ key, text, big, invalid }) => {
    const a = document.createElement('span'); a.textContent = key;
    // The score's unit explained right beside it.
    if (key === 'score') { const q = termLink('km-per-m3'); if (q) a.append(q); }
    // The lap time's margin explained beside it.
    if (key === 'lap time') { const q = termLink('lap-time-margin'); if (q) a.append(q); }
    const b = document.createElement('span'); b.textContent = text; b.dataset.key = key;
    if (big) b.className = 'big';
    // An invalid lap: the core's words of what is wrong stand where the score was.
    if (invalid) { b.classList.add('invalid'); b.dataset.invalid = 'true'; }
    return [a, b];
  }));
  $('violations').replaceChildren(...studio.violations().map((v) => {
    const li = document.createElement('li');
    // Current held at the motor's limit is reported, not a fault: the lap stays valid.
    li.className = v.held ? 'held' : 'error';
    const b = document.createElement('button');
    b.textContent = v.text + (v.at_m !== null ? ' (show on the map)' : '');
    if (v.at_m !== null) b.addEventListener('click', () => markAt(v.at_m));
    li.append(b);
    return li;
  }));
  drawMap(); drawTraces(); drawLapCharts();
  return r;
}

/** Draw everything again without simulating (a resize or a new devicePixelRatio). */
export function redraw() {
  if (!hasLap) return;
  drawMap(); drawTraces(); drawLapCharts(); drawSections();
}

// Traces against distance or time (speed; motor and fuel-cell power; supercapacitor
// energy); while the optimiser runs, its best so far is dashed over them.
// With a logged lap, its speed is drawn with the simulated one (legend "simulated",
// "logged", the difference shaded); the series drawn are kept on the canvas for tests.
// What the driver did against the plan (the core's debrief, view.debrief) is marked on the
// speed panel.
export function drawTraces() {
  $('traces').dataset.series = studio.drawTraces('traces', $('trace-x').value, JSON.stringify(view.debrief?.marks ?? [])).join(',');
}
$('trace-x').addEventListener('change', () => drawTraces());

export function drawLapCharts() {
  studio.drawEfficiencyMap('effmap', 'effmap-points');
  studio.drawBreakdown('sankey');
}
$('sankey-svg').addEventListener('click', () => {
  const c = $('sankey');
  download('breakdown.svg', new Blob([studio.breakdownSvg(c.clientWidth, c.clientHeight)], { type: 'image/svg+xml' }));
});

// Hover read-out on the traces: the core finds the node under the pointer (CSS pixels)
// and words the read-out; the node is marked on the map.
$('traces').addEventListener('pointermove', (ev) => {
  if (!hasLap) return;
  const c = $('traces'), r = c.getBoundingClientRect();
  const i = studio.traceIndexAtPixel($('trace-x').value, ev.clientX - r.left - c.clientLeft, c.clientWidth);
  $('readout').textContent = studio.readout(i);
  markNode(i);
});

onChange(() => run());
