// The track: built-in picker and file import, the import summary, and the three
// canvases drawn here (the plan map coloured by a lap column, the elevation profile,
// the strip of sections), each sized by the core to devicePixelRatio (fitCanvas) and
// drawn in CSS pixels. Dragging on the map or the strip edits the strategy in the core.
import { builtinTracks, mapColourings, fitCanvas } from './pkg/mileage_studio.js';
import { $, studio, view, changed, onChange, messageOf, cssPoint, acceptFiles } from './state.js';

for (const name of builtinTracks()) {
  const o = document.createElement('option');
  o.value = o.textContent = name;
  $('builtin').append(o);
}
for (const [column, label] of mapColourings()) {
  const o = document.createElement('option');
  o.value = column; o.textContent = label;
  $('colour-by').append(o);
}
// The picker shows the track loaded: a built-in's name, or an imported file's own entry
// (the core's words), never blank.
function showPicker() {
  const p = studio.trackPicker();
  let imported = $('builtin').querySelector('option[data-imported]');
  if (p.builtin === null) {
    if (!imported) {
      imported = document.createElement('option');
      imported.dataset.imported = 'true'; imported.value = '';
      $('builtin').prepend(imported);
    }
    imported.textContent = p.label;
    $('builtin').value = '';
  } else {
    imported?.remove();
    $('builtin').value = p.builtin;
  }
}
showPicker();
$('builtin').addEventListener('change', (e) => {
  if (!e.target.value) return;
  try { studio.useBuiltinTrack(e.target.value); $('track-error').textContent = ''; } catch (err) { $('track-error').textContent = messageOf(err); return; }
  changed({ track: true });
});
async function importFile(file) {
  // Bytes, not text: the core reads a workbook (.xlsx) and any text encoding.
  const bytes = new Uint8Array(await file.arrayBuffer());
  try {
    studio.setTrackFile(file.name, bytes);
    $('track-error').textContent = '';
  } catch (err) {
    $('track-error').textContent = `${file.name}: ${messageOf(err)} (the current track is kept)`;
    return;
  }
  // The core keeps the strategy if it fits the new track, else starts a fresh one.
  changed({ track: true });
}
acceptFiles('track-file', ['map', 'track-panel'], importFile);

export function showSummary() { $('track-summary').textContent = studio.trackSummaryText(); }

// The map's node pixels (the core's projection) for the size last drawn, and the
// elevation profile's samples, fetched once per track and size.
let cache = null;
function nodes(size) {
  const key = `${size.width}x${size.height}`;
  if (!cache || cache.key !== key) cache = { key, px: studio.mapPixels(size.width, size.height), elevation: cache?.elevation ?? studio.trackElevation() };
  return cache;
}
let mapSize = { width: 1, height: 1 }, stripSize = { width: 1, height: 1 };
let marker = null; // node index marked on the map
const BANDS = 32;

export function drawMap() {
  mapSize = fitCanvas('map');
  const g = $('map').getContext('2d'), { px } = nodes(mapSize), n = px.length / 2;
  const at = (i) => [px[2 * i], px[2 * i + 1]];
  // One path per colour band: a few strokes instead of one per metre.
  const column = $('colour-by').value;
  const bands = studio.mapBands(column, BANDS);
  const guide = studio.mapGuide(column, BANDS);
  showScale(guide);
  // Motoring sections under the coloured line, in a colour the scale does not use.
  g.lineCap = 'round';
  g.lineWidth = 11; g.strokeStyle = guide.motoring_colour;
  for (const s of view.sections) {
    if (s.kind !== 'motor') continue;
    g.beginPath();
    for (let i = s.start_node; i <= Math.min(n - 1, s.end_node); i++) { const [a, b] = at(i); if (i === s.start_node) g.moveTo(a, b); else g.lineTo(a, b); }
    g.stroke();
  }
  g.lineWidth = 4;
  const paths = Array.from({ length: BANDS }, () => new Path2D());
  for (let i = 0; i + 1 < n; i++) {
    const [a, b] = at(i), [p, q] = at(i + 1);
    const path = paths[bands[i]];
    path.moveTo(a, b); path.lineTo(p, q);
  }
  paths.forEach((path, k) => { g.strokeStyle = guide.colours[k]; g.stroke(path); });
  // Distance marks (a tick across the line, every fifth labelled) and arrows of the
  // direction of travel, where the core puts them.
  const unit = (i) => { const [a, b] = at(Math.max(0, i - 1)), [p, q] = at(Math.min(n - 1, i + 1)); const l = Math.hypot(p - a, q - b) || 1; return [(p - a) / l, (q - b) / l]; };
  g.strokeStyle = '#1b1f24'; g.fillStyle = '#1b1f24'; g.lineWidth = 1.5; g.font = '10px system-ui';
  for (const [i, text] of guide.marks) {
    const [x, y] = at(i), [ux, uy] = unit(i);
    g.beginPath(); g.moveTo(x - 6 * uy, y + 6 * ux); g.lineTo(x + 6 * uy, y - 6 * ux); g.stroke();
    // The label on the outer side of the tick, clear of the line.
    if (text) { const w = g.measureText(text).width, dx = 12 * uy, dy = -12 * ux; g.fillText(text, Math.max(2, Math.min(mapSize.width - w - 2, x + dx - (dx < 0 ? w : 0))), Math.max(10, Math.min(mapSize.height - 3, y + dy + (dy > 0 ? 8 : 0)))); }
  }
  for (const i of guide.arrows) {
    const [x, y] = at(i), [ux, uy] = unit(i);
    g.beginPath();
    g.moveTo(x + 7 * ux, y + 7 * uy); g.lineTo(x - 5 * ux + 5 * uy, y - 5 * uy - 5 * ux); g.lineTo(x - 5 * ux - 5 * uy, y - 5 * uy + 5 * ux);
    g.closePath(); g.fill();
  }
  // With a logged lap: the stretch where the logged and simulated speeds differ most
  // (the core's comparison).
  const diff = studio.logDifference();
  if (diff) {
    g.lineWidth = 12; g.strokeStyle = 'rgba(198,40,40,0.45)';
    g.beginPath();
    for (let i = diff.worst_start_node; i <= Math.min(n - 1, diff.worst_end_node); i++) { const [p, q] = at(i); if (i === diff.worst_start_node) g.moveTo(p, q); else g.lineTo(p, q); }
    g.stroke();
    const [p, q] = at(diff.worst_start_node);
    g.fillStyle = '#c62828'; g.font = '11px system-ui';
    g.fillText(diff.label, Math.max(2, Math.min(p + 8, mapSize.width - g.measureText(diff.label).width - 4)), q + 14);
  }
  // What the driver did against the plan (the core's debrief): each switch or current that
  // was off, a dot where the log has it, a ring where the plan has it.
  g.font = '11px system-ui';
  for (const mk of view.debrief?.marks ?? []) {
    const node = (k) => Math.max(0, Math.min(n - 1, k));
    const [p, q] = at(node(mk.node));
    if (mk.plan_node !== null && mk.plan_node !== undefined) {
      const [r, s] = at(node(mk.plan_node));
      g.strokeStyle = '#6a1b9a'; g.lineWidth = 2;
      g.beginPath(); g.arc(r, s, 5, 0, 2 * Math.PI); g.stroke();
    }
    g.fillStyle = '#6a1b9a'; g.beginPath(); g.arc(p, q, 4, 0, 2 * Math.PI); g.fill();
    g.fillText(mk.label, Math.max(2, Math.min(p + 7, mapSize.width - g.measureText(mk.label).width - 4)), q - 7);
  }
  const [a, b] = at(0);
  g.fillStyle = '#000'; g.fillRect(a - 4, b - 4, 8, 8);
  g.fillText('lap line / stop', a + 6, b - 6);
  if (marker !== null && marker < n) {
    const [p, q] = at(marker);
    g.strokeStyle = '#c62828'; g.lineWidth = 3; g.beginPath(); g.arc(p, q, 8, 0, 2 * Math.PI); g.stroke();
  }
  drawStrip();
  drawProfile();
}
// The colour scale under the map: what the colour shows, its low and high ends, and the
// motoring colour (all the core's words and colours).
function showScale(guide) {
  const bar = $('map-scale-bar');
  bar.style.background = `linear-gradient(to right, ${guide.colours.join(', ')})`;
  $('map-scale-title').textContent = `${guide.title}:`;
  $('map-scale-low').textContent = guide.low_text;
  $('map-scale-high').textContent = guide.high_text;
  $('map-motoring-swatch').style.background = guide.motoring_colour;
  $('map-motoring-text').textContent = `${guide.motoring_text}; ticks every 100 m, arrows: direction of travel`;
}

/** Mark a node of the lap on the map (a hover on the traces). */
export function markNode(i) { marker = i; drawMap(); }
/** Mark a lap position on the map (a violation's place). */
export function markAt(x_m) { markNode(Math.round(x_m / view.summary.step_m)); }

function drawProfile() {
  const size = fitCanvas('profile'), g = $('profile').getContext('2d'), z = nodes(mapSize).elevation, s = view.summary;
  // The range is the core's (the track summary), the same as the import summary shows.
  const lo = s.elevation_min_m, hi = Math.max(s.elevation_max_m, lo + 1e-9);
  g.strokeStyle = '#6b4f2a'; g.beginPath();
  for (let i = 0; i < z.length; i++) { const px = i / (z.length - 1) * size.width, py = size.height - 6 - (z[i] - lo) / (hi - lo) * (size.height - 20); if (i) g.lineTo(px, py); else g.moveTo(px, py); }
  g.stroke();
  g.fillStyle = '#1b1f24'; g.font = '11px system-ui'; g.fillText(studio.profileLabel(), 4, 11);
}

function drawStrip() {
  stripSize = fitCanvas('strip');
  const g = $('strip').getContext('2d'), L = view.summary.length_m, W = stripSize.width;
  g.fillStyle = '#e5e7eb'; g.fillRect(0, 12, W, 16);
  g.font = '10px system-ui';
  for (const s of view.sections) {
    const x = s.start_m / L * W, w = (s.end_m - s.start_m) / L * W;
    g.fillStyle = s.kind === 'motor' ? '#ff8c00' : '#c62828';
    g.fillRect(x, 10, w, 20);
    // Handles at the edges that can be dragged.
    g.fillStyle = '#1b1f24';
    g.fillRect(x - 1, 8, 2, 24);
    if (s.kind === 'motor') g.fillRect(x + w - 1, 8, 2, 24);
    if (g.measureText(s.label).width < w - 4) g.fillText(s.label, x + 3, 24);
  }
  g.fillStyle = '#1b1f24'; g.fillText('0 m', 1, 40); g.fillText(studio.stripEndLabel(), W - 40, 40);
}

// Dragging on the map or the strip: grab a section's start or end to resize it, its
// middle to move it, or empty track to draw a new one. The core keeps the sections apart
// and in whole metres; the lap is re-simulated and redrawn once per frame while dragging.
const EDGE_PX = 8;
const mapPosition = (ev) => { const [x, y] = cssPoint($('map'), ev); return studio.mapPositionAt(x, y, mapSize.width, mapSize.height); };
const mapTolerance = () => studio.mapMetresPerPx(EDGE_PX, mapSize.width, mapSize.height);
const stripPosition = (ev) => cssPoint($('strip'), ev)[0] / stripSize.width * view.summary.length_m;
const stripTolerance = () => EDGE_PX * view.summary.length_m / stripSize.width;
let framePending = false;
function redrawSoon() {
  if (framePending) return;
  framePending = true;
  requestAnimationFrame(() => { framePending = false; changed({ live: true }); });
}
const CURSORS = { start: 'ew-resize', end: 'ew-resize', body: 'grab' };
for (const [id, pos, tol] of [['map', mapPosition, mapTolerance], ['strip', stripPosition, stripTolerance]]) {
  const el = $(id);
  el.addEventListener('pointerdown', (ev) => {
    const x = pos(ev);
    if (studio.grab(x, tol()) === null) studio.beginNewSection(x, Number($('add-current').value) || 25);
    el.setPointerCapture(ev.pointerId);
  });
  el.addEventListener('pointermove', (ev) => {
    const x = pos(ev);
    if (studio.isDragging()) { if (studio.dragTo(x)) redrawSoon(); return; }
    const h = studio.hitSection(x, tol());
    el.style.cursor = h ? CURSORS[h.part] : 'crosshair';
  });
  const finish = () => { if (!studio.isDragging()) return; studio.endDrag(); changed(); };
  el.addEventListener('pointerup', finish);
  el.addEventListener('pointercancel', finish);
}

/** Page pixel of a lap position on the map or the strip (for the end-to-end tests). */
export function pagePixel(id, x_m) {
  const c = $(id);
  c.scrollIntoView({ block: 'center' });
  const r = c.getBoundingClientRect(), [left, top] = [r.left + c.clientLeft, r.top + c.clientTop];
  if (id === 'strip') return { x: left + x_m / view.summary.length_m * stripSize.width, y: top + stripSize.height * 0.45 };
  const [px, py] = studio.mapPixelAt(x_m, mapSize.width, mapSize.height);
  return { x: left + px, y: top + py };
}

$('colour-by').addEventListener('change', () => drawMap());
onChange((what) => { if (what.track) { cache = null; marker = null; showPicker(); showSummary(); } });
