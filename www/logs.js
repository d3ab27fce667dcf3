// A logged lap: import by file picker or drop (with what the file does not say: a speed
// unit, a wheel circumference), the core's match report, the logged speed drawn with the
// simulated one on the traces (results.js) and where they differ most on the map
// (map.js), and the coast-down calibration with its chart (drawn by the core) and "Use
// these values" for the design; "Make a track from this log" for a circuit with no track file. The core holds the log: it stays through design changes,
// is matched again when the track changes and is saved with the page's state (state.js).
import { $, studio, view, changed, onChange, messageOf, acceptFiles } from './state.js';
import { drawMap } from './map.js';
import { drawTraces } from './results.js';

const OPTION_FIELDS = ['log-speed-unit', 'log-wheel', 'log-ticks'];
const options = () => OPTION_FIELDS.map((id) => $(id).value);
// A file the core refused (a speed without a unit, say): changing the options reads it again.
let refused = null;
// The last file chosen, matched or not: "Make a track from this log" makes the track from it
// (a log of a circuit no track file exists for is refused as not on this track).
let chosen = null;

function importText(name, text) {
  chosen = { name, text };
  $('log-make-track').disabled = false;
  try {
    studio.setLog(name, text, ...options());
    $('log-error').textContent = '';
    refused = null;
  } catch (err) {
    refused = { name, text };
    $('log-error').textContent = `${name}: ${messageOf(err)} (${studio.hasLog() ? 'the previous log is kept' : 'no log loaded'})`;
    return;
  }
  changed({ log: true });
}
acceptFiles('log-file', ['log-panel', 'traces'], async (file) => importText(file.name, await file.text()));
$('log-make-track').addEventListener('click', () => {
  if (!chosen) return;
  try {
    $('log-track-made').textContent = studio.makeTrackFromLog(chosen.name, chosen.text, ...options());
    $('log-error').textContent = '';
    refused = null;
  } catch (err) {
    $('log-track-made').textContent = '';
    $('log-error').textContent = `${chosen.name}: no track can be made from it: ${messageOf(err)} (the track is kept)`;
    return;
  }
  changed({ track: true, log: true, design: true });
});
$('log-clear').addEventListener('click', () => { studio.clearLog(); refused = null; $('log-error').textContent = ''; changed({ log: true }); });
for (const id of OPTION_FIELDS) {
  $(id).addEventListener('change', () => {
    if (refused) { importText(refused.name, refused.text); return; }
    if (!studio.hasLog()) return;
    try {
      studio.setLogOptions(...options());
      $('log-error').textContent = '';
    } catch (err) {
      $('log-error').textContent = `${messageOf(err)} (the log is kept as it was read)`;
      return;
    }
    changed({ log: true });
  });
}
// The fields as the loaded log was read (after a reload, the saved log's).
function showOptions() {
  const o = studio.logOptions();
  $('log-speed-unit').value = o.speed_unit ?? '';
  $('log-wheel').value = o.wheel_circumference_m ?? '';
  $('log-ticks').value = o.ticks_per_revolution === 1 ? '' : o.ticks_per_revolution;
}
if (studio.hasLog()) showOptions();

$('calibrate').addEventListener('click', () => {
  try {
    studio.calibrate($('coast-ranges').value, $('fit-mass').checked, $('fix-param').value);
    $('calibration-error').textContent = '';
  } catch (err) {
    $('calibration-error').textContent = messageOf(err);
  }
  showCalibration();
});
// After "Use these values" the fit no longer describes the design (the core drops it):
// say where the values went until the next fit or log.
let usedNote = '';
$('use-calibration').addEventListener('click', () => {
  try {
    studio.useCalibration(new Date().toISOString().slice(0, 10));
    $('calibration-error').textContent = '';
  } catch (err) { $('calibration-error').textContent = messageOf(err); return; }
  usedNote = 'the fitted values are in the design now (their provenance shows in the editor); fit again to check them';
  changed({ design: true });
});

function showCalibration() {
  const text = studio.calibrationText();
  if (text) usedNote = '';
  $('calibration').textContent = text || usedNote;
  $('coast-fit').hidden = !text;
  if (text) studio.drawCalibration('coast-fit');
  $('use-calibration').disabled = !text;
}

/** Show the log's report and its comparison with the last lap (after every lap), and what
 *  the driver did against the plan (the core's debrief, marked on the map; not while a drag
 *  is live). */
export function showLog(what = {}) {
  $('log-report').textContent = studio.logText();
  $('log-diff').textContent = studio.logDifferenceText();
  if (!what.live) {
    const before = JSON.stringify(view.debrief ?? null);
    try { view.debrief = studio.debriefMarks(); } catch { view.debrief = null; }
    const d = view.debrief;
    $('log-debrief').textContent = d ? `${d.words}${d.marks.length ? '; marked on the map and the speed trace' : ''}.` : '';
    if (JSON.stringify(view.debrief ?? null) !== before) { drawMap(); drawTraces(); }
  }
  $('log-clear').disabled = !studio.hasLog();
  $('calibrate').disabled = !studio.hasLog();
  showCalibration();
}

onChange((what) => {
  if (what.track || what.log) { $('calibration-error').textContent = ''; usedNote = ''; }
  showLog(what);
});
