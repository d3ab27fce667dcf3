// The studies, run in the worker from K seeds per point; each is plotted by the core from
// its table (on the canvas, as a print-sized PNG and as SVG) and its table saved as CSV.
// From the table the core also offers: to sweep further when a best lies on the edge,
// "Use this point" (one edit of the design, which Undo takes back) and "Is the choice
// robust?" (its three best re-run with mass, rolling resistance and drag area ±20 %).
import { drawStudy, drawStudyExport, studySvg, studyList, studyOptions, studyPngSize } from './pkg/mileage_studio.js';
import { $, studio, view, download, changed, messageOf } from './state.js';
import { MSG, study, cancel } from './protocol.js';
import { send, on } from './jobs.js';

// The last study's table and CSV, the run it came from, the run under way, and the last
// robustness check's CSV.
let table = null, csv = '', ran = null, pending = null, robustCsv = '';

// The studies the core knows, in its order.
for (const [name, title] of studyList()) {
  const o = document.createElement('option');
  o.value = name; o.textContent = title;
  $('study-name').append(o);
}

// Seeds per point: the core's default (three), or the user's choice kept across reloads
// (the core checks it when a study starts, and says what is valid).
const SEEDS = 'mileage-studio.study-seeds';
$('study-seeds').value = localStorage.getItem(SEEDS) || String(studyOptions().seeds);
$('study-seeds').addEventListener('change', () => localStorage.setItem(SEEDS, $('study-seeds').value));

const running = (yes) => {
  for (const id of ['study-run', 'study-extend', 'study-robust', 'study-use']) $(id).disabled = yes;
  $('study-cancel').disabled = !yes;
  $('study-bar').hidden = !yes;
};
function start(run) {
  pending = run;
  running(true);
  $('study-bar').value = 0;
  $('study-progress').textContent = run.options.robust ? 'starting the robustness check…' : 'starting the study…';
  // Always the full search (the command line's): a quicker one could reach another conclusion.
  send(study(run.name, run.design, run.track, run.settings, run.options));
}
// A new run of the design as it is now, with the optimiser's settings.
const fresh = (name, range = null) => ({
  name, design: studio.designJson(), track: view.track, settings: studio.optimiserSettings(),
  options: { seeds: Number($('study-seeds').value), range },
});
$('study-run').addEventListener('click', () => start(fresh($('study-name').value)));
$('study-extend').addEventListener('click', () => {
  if (table?.extension) start(fresh(ran.name, table.extension.range));
});
$('study-robust').addEventListener('click', () => {
  if (table?.best_points.length) start({ ...ran, options: { ...ran.options, robust: table.best_points } });
});
$('study-cancel').addEventListener('click', () => send(cancel()));
on(MSG.STUDY_PROGRESS, (m) => {
  $('study-bar').max = m.total; $('study-bar').value = m.done;
  $('study-progress').textContent = m.text;
});
on(MSG.STUDY_DONE, (m) => {
  running(false);
  const note = m.cancelled ? 'cancelled — the points done are kept. ' : '';
  if (m.robustness) {
    robustCsv = m.robustnessCsv;
    $('study-progress').textContent = `${note}robustness check: ${m.summary}`;
    showRobustness(m.robustness);
    offer();
    return;
  }
  table = m.table; csv = m.csv; ran = pending;
  for (const id of ['study-csv', 'study-png', 'study-svg']) $(id).disabled = false;
  $('study-progress').textContent = note + m.summary;
  $('study-findings').textContent = m.table.findings.join('\n');
  $('study-robustness').hidden = true;
  $('study-use-note').textContent = '';
  offer();
  drawStudyPlot();
});
on(MSG.STUDY_ERROR, (m) => {
  $('study-progress').textContent = `error: ${m.message}`;
  running(false);
  offer();
});

// What the table offers: a wider sweep, its points to use, the robustness check.
function offer() {
  const ext = table?.extension;
  $('study-extend').hidden = !ext;
  $('study-extend').textContent = ext ? ext.text : '';
  $('study-choice').hidden = !(table?.usable && table.points.length);
  $('study-robust').hidden = !(table?.best_points.length > 1);
  if ($('study-choice').hidden) return;
  const pick = $('study-point');
  const best = table.best_points[0] ?? table.current?.row ?? 0;
  pick.replaceChildren(...table.points.map((p, row) => {
    const o = document.createElement('option');
    o.value = String(row); o.textContent = p.label;
    o.selected = p.index === best;
    return o;
  }));
}
$('study-use').addEventListener('click', () => {
  const p = table?.points[Number($('study-point').value)];
  if (!p) return;
  try {
    $('study-use-note').textContent = studio.useStudyPoint(ran, p.index, p.strategy ?? null);
    $('study-use-note').classList.remove('error');
  } catch (e) {
    $('study-use-note').textContent = messageOf(e);
    $('study-use-note').classList.add('error');
    return;
  }
  changed({ design: true });
});

// The robustness check as the core wrote it: a small table and its findings.
function showRobustness(r) {
  const row = (cells, tag) => {
    const tr = document.createElement('tr');
    for (const c of cells) { const td = document.createElement(tag); td.textContent = c; tr.append(td); }
    return tr;
  };
  $('study-robust-table').replaceChildren(row(r.header, 'th'), ...r.cells.map((c) => row(c, 'td')));
  $('study-robust-findings').textContent = r.findings.join('\n');
  $('study-robustness').hidden = false;
}

export function drawStudyPlot() { if (table) drawStudy('study-plot', table); }
$('study-csv').addEventListener('click', () => download(`${table.study}.csv`, new Blob([csv], { type: 'text/csv' })));
$('study-robust-csv').addEventListener('click', () => download(`${table.study}-robustness.csv`, new Blob([robustCsv], { type: 'text/csv' })));
// The PNG is drawn afresh at the size the core gives (not the canvas, which is as small
// as the page's column), so that its text reads in a report.
$('study-png').addEventListener('click', () => {
  const [w, h, scale] = studyPngSize();
  const c = document.createElement('canvas');
  drawStudyExport(c, table, w, h, scale);
  c.toBlob((b) => download(`${table.study}.png`, b));
});
$('study-svg').addEventListener('click', () => {
  const c = $('study-plot');
  download(`${table.study}.svg`, new Blob([studySvg(table, c.clientWidth, c.clientHeight)], { type: 'image/svg+xml' }));
});
