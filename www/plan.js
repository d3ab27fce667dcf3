// The driver plan: the design's plan as the sheet to print and mount (one A4 landscape
// page per lap plan, cards on a phone), shown in a frame when the panel is opened and after
// every change while it is open (not while a drag is live). The sheet, its words and its
// numbers are the core's (Studio.driverPlanHtml); this file only shows it and prints it.
// "Ahead or behind" adds the core's re-plans from three checkpoints (about a second, on a
// worker); a loaded log adds what the driver did against the plan. "Make the plan drivable"
// asks the core for the plan on landmarks and a few currents (Studio.drivablePlan: its
// finding, moves and sections) and "Use the drivable plan" writes it as one edit.
import { drivableDefaults } from './pkg/mileage_studio.js';
import { $, studio, onChange, changed, messageOf } from './state.js';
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

// The drivable plan: the fields keep what was typed across reloads; a field the core
// refuses is named in its words and keeps its text.
const KEY = 'mileage-studio.drivable';
const FIELDS = ['levels', 'snap_m', 'min_section_m'];
const field = (f) => $(`plan-${f.replaceAll('_', '-')}`);
const defaults = drivableDefaults();
const kept = (() => { try { return JSON.parse(localStorage.getItem(KEY) ?? '{}') ?? {}; } catch { return {}; } })();
for (const f of FIELDS) field(f).value = typeof kept[f] === 'string' ? kept[f] : defaults[f];
const form = () => Object.fromEntries(FIELDS.map((f) => [f, field(f).value]));
for (const f of FIELDS) field(f).addEventListener('input', () => { try { localStorage.setItem(KEY, JSON.stringify(form())); } catch { /* storage off */ } });

let drivable = null;
const sayDrivable = (text, cls = '') => { $('plan-drivable-text').className = cls; $('plan-drivable-text').textContent = text; };
$('plan-drivable').addEventListener('click', () => {
  drivable = null;
  $('plan-drivable-use').hidden = true;
  $('plan-drivable-moves').replaceChildren();
  $('plan-drivable-rows').replaceChildren();
  $('plan-drivable').disabled = true;
  sayDrivable('Making the plan drivable…', 'muted');
  // Let the words show before the core's search (well under a second) holds the page.
  setTimeout(() => { $('plan-drivable').disabled = false; makeDrivable(); }, 30);
});
function makeDrivable() {
  let v;
  try { v = studio.drivablePlan(JSON.stringify(form())); } catch (e) { sayDrivable(messageOf(e), 'error'); return; }
  drivable = { view: v, design: studio.designJson() };
  sayDrivable(v.finding);
  $('plan-drivable-moves').replaceChildren(...v.moves.map((m) => { const li = document.createElement('li'); li.textContent = m; return li; }));
  const head = document.createElement('tr');
  for (const h of ['lap', 'from', 'to', 'the driver']) { const th = document.createElement('th'); th.scope = 'col'; th.textContent = h; head.append(th); }
  $('plan-drivable-rows').replaceChildren(head, ...v.rows.map((r) => {
    const tr = document.createElement('tr');
    for (const c of r) { const td = document.createElement('td'); td.textContent = c; tr.append(td); }
    return tr;
  }));
  $('plan-drivable-use').hidden = false;
}
$('plan-drivable-use').addEventListener('click', () => {
  if (!drivable || drivable.design !== studio.designJson()) { $('plan-drivable-use').hidden = true; return; }
  try { studio.applyDrivablePlan(drivable.view.strategies); } catch (e) { sayDrivable(messageOf(e), 'error'); return; }
  drivable = null;
  $('plan-drivable-use').hidden = true;
  sayDrivable('The drivable plan is in the design (Undo takes it back); the sheet above follows it.', 'muted');
  changed({ design: true });
});
onChange(() => { if (drivable && drivable.design !== studio.designJson()) $('plan-drivable-use').hidden = true; });
