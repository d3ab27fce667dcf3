// The whole attempt under the lap: lap 1 from the grid, then the event's other laps, each
// from where the one before ended, under the attempt's time limit. Drawn when the panel is
// opened and after every change while it is open (not while a drag is live); every word
// and number is the core's (Studio.attemptView).
import { $, studio, onChange, view, changed } from './state.js';
import { send, on } from './jobs.js';
import { MSG, planAttempt, cancelPlan, messageOf } from './protocol.js';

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

// Planning the attempt (the core's planner on a worker of its own): the summary in the
// core's words, and "Use this plan" while the design is the one it was planned for;
// Cancel stops it and keeps the design as it is.
let planned = null;
const planning = (yes) => { $('attempt-plan').disabled = yes; $('attempt-plan-cancel').hidden = !yes; };
$('attempt-plan').addEventListener('click', () => {
  planned = null;
  planning(true);
  $('attempt-plan-use').hidden = true;
  $('attempt-plan-text').className = 'muted';
  $('attempt-plan-text').textContent = 'Planning the attempt: the repeated lap, then the first and the last lap on the whole attempt…';
  send(planAttempt(studio.designJson(), view.track, studio.optimiserSettings()));
});
$('attempt-plan-cancel').addEventListener('click', () => send(cancelPlan()));
on(MSG.ATTEMPT_PLAN_CANCELLED, () => {
  planning(false);
  $('attempt-plan-text').className = 'muted';
  $('attempt-plan-text').textContent = 'Planning cancelled: nothing was planned, and the design is as it was.';
});
on(MSG.ATTEMPT_PLANNED, (m) => {
  planning(false);
  planned = m;
  $('attempt-plan-text').className = m.plan.feasible ? '' : 'error';
  $('attempt-plan-text').textContent = m.plan.summary;
  $('attempt-plan-use').hidden = !(m.plan.feasible && m.design === studio.designJson());
});
on(MSG.ATTEMPT_PLAN_ERROR, (m) => {
  planning(false);
  $('attempt-plan-text').className = 'error';
  $('attempt-plan-text').textContent = m.message;
});
$('attempt-plan-use').addEventListener('click', () => {
  if (!planned || planned.design !== studio.designJson()) { $('attempt-plan-use').hidden = true; return; }
  try {
    studio.applyAttemptPlan(planned.plan.strategies);
  } catch (e) { $('attempt-plan-text').className = 'error'; $('attempt-plan-text').textContent = messageOf(e); return; }
  planned = null;
  $('attempt-plan-use').hidden = true;
  changed({ design: true });
});
// A plan made for another design than the one now in the page cannot be used.
onChange(() => { if (planned && planned.design !== studio.designJson()) $('attempt-plan-use').hidden = true; });
