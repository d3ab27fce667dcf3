// The whole attempt under the lap: lap 1 from the grid, then the event's other laps, each
// from where the one before ended, under the attempt's time limit. Drawn when the panel is
// opened and after every change while it is open (not while a drag is live); every word
// and number is the core's (Studio.attemptView).
import { $, studio, onChange } from './state.js';

/** Run the attempt and show its laps, totals and verdict. */
export function showAttempt() {
  const v = studio.attemptView();
  $('attempt-strategies').textContent = v.strategies;
  const head = document.createElement('tr');
  for (const h of ['lap', 'time', 'energy', 'lap-line speed', 'charge at the end', 'breaches']) {
    const th = document.createElement('th'); th.textContent = h; th.scope = 'col'; head.append(th);
  }
  const rows = v.rows.map((r) => {
    const tr = document.createElement('tr');
    for (const text of [r.lap, r.time, r.energy, r.speeds, r.charge, r.notes.join('; ')]) {
      const td = document.createElement('td'); td.textContent = text; tr.append(td);
    }
    if (r.notes.length) tr.className = 'error';
    return tr;
  });
  $('attempt-table').replaceChildren(head, ...rows);
  $('attempt-total').textContent = v.total;
  $('attempt-total').dataset.valid = String(v.valid);
  $('attempt-reasons').replaceChildren(...v.reasons.map((t) => {
    const li = document.createElement('li'); li.className = 'error'; li.textContent = t; return li;
  }));
}

$('attempt-panel').addEventListener('toggle', () => { if ($('attempt-panel').open) showAttempt(); });
onChange((what) => { if ($('attempt-panel').open && !what.live) showAttempt(); });
