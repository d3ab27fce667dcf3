// The studies, run in the worker; each is plotted by the core from its table (on the
// canvas, and as SVG) and its table saved as CSV.
import { drawStudy, studySvg, studyList, studyPngSize } from './pkg/mileage_studio.js';
import { $, studio, view, download } from './state.js';
import { MSG, study, cancel } from './protocol.js';
import { send, on } from './jobs.js';

let table = null, csv = '';

// The studies the core knows, in its order.
for (const [name, title] of studyList()) {
  const o = document.createElement('option');
  o.value = name; o.textContent = title;
  $('study-name').append(o);
}

const running = (yes) => {
  $('study-run').disabled = yes; $('study-cancel').disabled = !yes;
  $('study-bar').hidden = !yes;
};
$('study-run').addEventListener('click', () => {
  running(true);
  $('study-bar').value = 0;
  $('study-progress').textContent = 'starting the study…';
  // Always the full search (the command line's): a quicker one could reach another conclusion.
  send(study($('study-name').value, studio.designJson(), view.track, {}));
});
$('study-cancel').addEventListener('click', () => send(cancel()));
on(MSG.STUDY_PROGRESS, (m) => {
  $('study-bar').max = m.total; $('study-bar').value = m.done;
  $('study-progress').textContent = m.text;
});
on(MSG.STUDY_DONE, (m) => {
  table = m.table; csv = m.csv;
  running(false);
  for (const id of ['study-csv', 'study-png', 'study-svg']) $(id).disabled = false;
  $('study-progress').textContent = (m.cancelled ? 'cancelled — the points done are kept. ' : '') + m.summary;
  $('study-findings').textContent = m.table.findings.join('\n');
  drawStudyPlot();
});
on(MSG.STUDY_ERROR, (m) => {
  $('study-progress').textContent = `error: ${m.message}`;
  running(false);
});

export function drawStudyPlot() { if (table) drawStudy('study-plot', table); }
$('study-csv').addEventListener('click', () => download(`${table.study}.csv`, new Blob([csv], { type: 'text/csv' })));
// The PNG is the core's SVG at the size it gives, rasterised (not the canvas, which is as
// small as the page's column).
$('study-png').addEventListener('click', () => {
  const [w, h, scale] = studyPngSize();
  const img = new Image();
  const url = URL.createObjectURL(new Blob([studySvg(table, w, h)], { type: 'image/svg+xml' }));
  img.onload = () => {
    const c = document.createElement('canvas');
    c.width = w * scale; c.height = h * scale;
    const g = c.getContext('2d');
    g.fillStyle = '#fff'; g.fillRect(0, 0, c.width, c.height);
    g.drawImage(img, 0, 0, c.width, c.height);
    URL.revokeObjectURL(url);
    c.toBlob((b) => download(`${table.study}.png`, b));
  };
  img.src = url;
});
$('study-svg').addEventListener('click', () => {
  const c = $('study-plot');
  download(`${table.study}.svg`, new Blob([studySvg(table, c.clientWidth, c.clientHeight)], { type: 'image/svg+xml' }));
});
