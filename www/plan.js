// The driver plan: the design's plan as the sheet to print and mount (one A4 landscape
// page per lap plan, cards on a phone), shown in a frame when the panel is opened and after
// every change while it is open (not while a drag is live). The sheet, its words and its
// numbers are the core's (Studio.driverPlanHtml); this file only shows it and prints it.
// "Ahead or behind" adds the core's re-plans from three checkpoints (about a second); a
// loaded log adds what the driver did against the plan.
import { $, studio, onChange } from './state.js';

/** Show the plan, or why there is none. */
export function showPlan() {
  try {
    $('plan-frame').srcdoc = studio.driverPlanHtml($('plan-ahead').checked);
    $('plan-frame').hidden = false;
    $('plan-print').disabled = false;
    $('plan-error').textContent = '';
  } catch (e) {
    $('plan-frame').hidden = true;
    $('plan-print').disabled = true;
    $('plan-error').textContent = e.message;
  }
}

$('plan-panel').addEventListener('toggle', () => { if ($('plan-panel').open) showPlan(); });
$('plan-print').addEventListener('click', () => $('plan-frame').contentWindow.print());
$('plan-ahead').addEventListener('change', () => { if ($('plan-panel').open) showPlan(); });
onChange((what) => { if ($('plan-panel').open && !what.live) showPlan(); });
