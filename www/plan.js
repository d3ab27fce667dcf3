// The driver plan: the design's plan as the sheet to print and mount (one A4 landscape
// page per lap plan, cards on a phone), shown in a frame when the panel is opened and after
// every change while it is open (not while a drag is live). The sheet, its words and its
// numbers are the core's (Studio.driverPlanHtml); this file only shows it and prints it.
// "Ahead or behind" adds the core's re-plans from three checkpoints (about a second, on a
// worker); a loaded log adds what the driver did against the plan.
import { $, studio, onChange } from './state.js';
import { MSG, planSheet, cancelPlanSheet } from './protocol.js';
import { send, on } from './jobs.js';

// With "Ahead or behind", the sheet without it is shown at once and the full one (nine
// re-plans, about a second) is made on a worker from the studio's saved state; it replaces
// the sheet only if it answers the latest request (every change makes a new one, which
// stops the one under way).
let asked = null, requests = 0;
const show = (html) => {
  $('plan-frame').srcdoc = html;
  $('plan-frame').hidden = false;
  $('plan-print').disabled = false;
  $('plan-error').textContent = '';
};

/** Show the plan, or why there is none. */
export function showPlan() {
  try {
    show(studio.driverPlanHtml(false));
  } catch (e) {
    $('plan-frame').hidden = true;
    $('plan-print').disabled = true;
    $('plan-error').textContent = e.message;
    return;
  }
  if ($('plan-ahead').checked) {
    if (asked !== null) send(cancelPlanSheet());
    asked = ++requests;
    $('plan-ahead-status').textContent = 'Re-planning from the checkpoints…';
    send(planSheet(studio.savedState(), asked));
  } else {
    if (asked !== null) send(cancelPlanSheet());
    asked = null;
    $('plan-ahead-status').textContent = '';
  }
}

on(MSG.PLAN_SHEET_DONE, (m) => {
  if (m.id !== asked) return;
  asked = null;
  $('plan-ahead-status').textContent = '';
  if ($('plan-ahead').checked) show(m.html);
});
on(MSG.PLAN_SHEET_ERROR, (m) => {
  if (m.id !== asked) return;
  asked = null;
  $('plan-ahead-status').textContent = m.message;
});
on(MSG.PLAN_SHEET_CANCELLED, () => {});

$('plan-panel').addEventListener('toggle', () => { if ($('plan-panel').open) showPlan(); });
$('plan-print').addEventListener('click', () => $('plan-frame').contentWindow.print());
$('plan-ahead').addEventListener('change', () => { if ($('plan-panel').open) showPlan(); });
onChange((what) => { if ($('plan-panel').open && !what.live) showPlan(); });
