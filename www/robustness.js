// How sure the plan is: the design's attempt driven by a person, a Monte Carlo with the
// driver's tolerances (switch points, currents, a late start, the mass, the wind) from a
// fixed seed, run by the core on a worker of its own (robustnessCheck); the finding, the
// table and the histograms are the core's. The fields keep what was typed across reloads;
// a field the core refuses is named in its words and keeps its text.
import { drawRobustness, robustnessDefaults } from './pkg/mileage_studio.js';
import { $, studio, view, onChange, download, changed, messageOf } from './state.js';
import { MSG, robustness, robustPlan, cancelRobustness } from './protocol.js';
import { send, on } from './jobs.js';

const KEY = 'mileage-studio.robustness';
const FIELDS = ['samples', 'seed', 'switch_m', 'current_a', 'start_delay_s', 'mass_kg', 'wind_m_s', 'hold'];
const input = (f) => $(`robust-${f.replaceAll('_', '-')}`);
const defaults = { ...robustnessDefaults(), hold: '0.95' };
const kept = (() => { try { return JSON.parse(localStorage.getItem(KEY) ?? '{}'); } catch { return {}; } })();
for (const f of FIELDS) input(f).value = typeof kept[f] === 'string' ? kept[f] : defaults[f];
const form = () => Object.fromEntries(FIELDS.map((f) => [f, input(f).value]));
const keep = () => { try { localStorage.setItem(KEY, JSON.stringify(form())); } catch { /* storage off */ } };
for (const f of FIELDS) input(f).addEventListener('input', keep);

let last = null;
const running = (yes) => { $('robust-run').disabled = yes; $('robust-plan').disabled = yes; $('robust-cancel').hidden = !yes; };
const say = (text, cls = '') => { $('robust-finding').className = cls; $('robust-finding').textContent = text; };

function show(v) {
  say(v.finding);
  const rows = v.rows.map(([what, figure]) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th'); th.scope = 'row'; th.textContent = what;
    const td = document.createElement('td'); td.textContent = figure;
    tr.append(th, td);
    return tr;
  });
  $('robust-table').replaceChildren(...rows);
  $('robust-chart').hidden = false;
  drawRobustness('robust-chart', v.chart);
  $('robust-csv').hidden = false;
}

$('robust-run').addEventListener('click', () => {
  running(true);
  say('Drawing the attempts…', 'muted');
  send(robustness(studio.designJson(), view.track, form()));
});
$('robust-cancel').addEventListener('click', () => send(cancelRobustness()));
$('robust-csv').addEventListener('click', () => { if (last) download('robustness.csv', new Blob([last.csv], { type: 'text/csv' })); });
on(MSG.ROBUSTNESS_DONE, (m) => {
  running(false);
  last = m.view;
  show(m.view);
  $('robust-stale').hidden = m.design === studio.designJson();
});
on(MSG.ROBUSTNESS_ERROR, (m) => { running(false); say(m.message, 'error'); });
on(MSG.ROBUSTNESS_CANCELLED, () => { running(false); say('Cancelled: no attempts were kept.', 'muted'); });
// A check of another design than the one now in the page says so.
onChange(() => {
  if (last) $('robust-stale').hidden = false;
  if (planned && planned.design !== studio.designJson()) $('robust-plan-use').hidden = true;
});

// The robust plan: the attempt planned (the page's GA settings) with the least margin a lap
// whose plan holds the time limit in the share asked of the same attempts drawn; "Use this
// plan" writes its strategies and margin into the design as one edit.
let planned = null;
$('robust-plan').addEventListener('click', () => {
  planned = null;
  running(true);
  $('robust-plan-use').hidden = true;
  $('robust-plan-rows').replaceChildren();
  say('Planning for the share on time: each margin tried is an attempt planned, then drawn…', 'muted');
  send(robustPlan(studio.designJson(), view.track, studio.optimiserSettings(), form(), input('hold').value));
});
on(MSG.ROBUST_PLANNED, (m) => {
  running(false);
  planned = m;
  say(m.plan.finding, m.plan.met ? '' : 'error');
  const head = document.createElement('tr');
  for (const h of ['margin', 'attempt as planned', 'out of time']) { const th = document.createElement('th'); th.scope = 'col'; th.textContent = h; head.append(th); }
  $('robust-plan-rows').replaceChildren(head, ...m.plan.rows.map((r) => {
    const tr = document.createElement('tr');
    for (const t of r) { const td = document.createElement('td'); td.textContent = t; tr.append(td); }
    return tr;
  }));
  $('robust-plan-use').hidden = !(m.plan.met && m.design === studio.designJson());
});
$('robust-plan-use').addEventListener('click', () => {
  if (!planned || planned.design !== studio.designJson()) { $('robust-plan-use').hidden = true; return; }
  try { studio.applyAttemptPlan(planned.plan.strategies); } catch (e) { say(messageOf(e), 'error'); return; }
  planned = null;
  $('robust-plan-use').hidden = true;
  changed({ design: true });
});
