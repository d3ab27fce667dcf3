// A logged lap: import by file picker or drop, the core's match report, the logged speed
// drawn with the simulated one on the traces (results.js) and where they differ most on
// the map (map.js), and the coast-down calibration with its chart (drawn by the core) and
// "Use these values" for the design. The core holds the log: it stays through design
// changes and is matched again when the track changes.
import { $, studio, changed, onChange, messageOf, acceptFiles } from './state.js';

async function importLog(file) {
  const text = await file.text();
  try {
    studio.setLog(file.name, text);
    $('log-error').textContent = '';
  } catch (err) {
    $('log-error').textContent = `${file.name}: ${messageOf(err)} (${studio.hasLog() ? 'the previous log is kept' : 'no log loaded'})`;
    return;
  }
  changed({ log: true });
}
acceptFiles('log-file', ['log-panel', 'traces'], importLog);
$('log-clear').addEventListener('click', () => { studio.clearLog(); $('log-error').textContent = ''; changed({ log: true }); });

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

/** Show the log's report and its comparison with the last lap (after every lap). */
export function showLog() {
  $('log-report').textContent = studio.logText();
  $('log-diff').textContent = studio.logDifferenceText();
  $('log-clear').disabled = !studio.hasLog();
  $('calibrate').disabled = !studio.hasLog();
  showCalibration();
}

onChange((what) => {
  if (what.track || what.log) { $('calibration-error').textContent = ''; usedNote = ''; }
  showLog();
});
