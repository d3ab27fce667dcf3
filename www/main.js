// Mileage Studio page: wires the DOM to the wasm core. Every number shown is computed in
// Rust; this file only moves values between inputs, the core and the canvases.
import init, { Studio, defaultDesignJson, builtinTracks, motorCatalogue, fuelCellCatalogue, drawStudy as drawStudyCore, studySvg, traceColumns } from './pkg/mileage_studio.js';

await init();
const TRACE_COLUMNS = traceColumns();
const KEY = 'mileage-studio/v1';
const $ = (id) => document.getElementById(id);
const saved = (() => { try { return JSON.parse(localStorage.getItem(KEY) || 'null'); } catch { return null; } })();

let designText = saved?.design ?? defaultDesignJson();
let track = saved?.track ?? { name: 'synthetic-london-2016', text: '' };
// A share link carries the whole design (with its strategy) and a built-in track name in
// the URL fragment, which never leaves the browser.
const shared = new URLSearchParams(location.hash.slice(1));
if (shared.has('design')) {
  try {
    const text = new TextDecoder().decode(Uint8Array.from(atob(shared.get('design').replaceAll('-', '+').replaceAll('_', '/')), (c) => c.charCodeAt(0)));
    new Studio(text).free();
    designText = text;
    track = { name: shared.get('track') || 'synthetic-london-2016', text: '' };
  } catch (e) { console.warn('share link not usable:', e); }
}
let studio;
try { studio = new Studio(designText); } catch (e) { designText = defaultDesignJson(); studio = new Studio(designText); }
if (track.text) {
  try { studio.setTrack(track.name, track.text); } catch { track = { name: 'synthetic-london-2016', text: '' }; }
} else if (track.name !== 'synthetic-london-2016') {
  try { studio.useBuiltinTrack(track.name); } catch { track = { name: 'synthetic-london-2016', text: '' }; }
}
designText = studio.designJson(); // the core may have fitted the strategy to the track
let design = JSON.parse(designText);
let lastResult = null;
let optimiserBest = null;
// (generation, wasm memory of the worker in bytes) as the optimiser runs, for the benchmark.
const memorySamples = [];

function save() {
  try { localStorage.setItem(KEY, JSON.stringify({ design: designText, track })); } catch { /* storage full or off */ }
}

// ---- design editor: the core's field views (grouped, in user units, with provenance) ----
// What the user typed into a field the core refused is kept (and survives a reload) until
// it is corrected.
const DRAFTS = 'mileage-studio/v1/drafts';
const drafts = (() => { try { return JSON.parse(localStorage.getItem(DRAFTS) || '{}'); } catch { return {}; } })();
function saveDrafts() { try { localStorage.setItem(DRAFTS, JSON.stringify(drafts)); } catch { /* storage off */ } }
function buildFields() {
  const root = $('fields');
  root.replaceChildren();
  const groups = new Map();
  for (const f of studio.fieldViews()) {
    if (!groups.has(f.group)) groups.set(f.group, []);
    groups.get(f.group).push(f);
  }
  const order = ['Mass and geometry', 'Aerodynamics', 'Tyres', 'Transmission', 'Motor', 'Fuel cell', 'Supercapacitor and converters', 'Environment', 'Event rules'];
  for (const title of order) {
    let fs;
    if (title === 'Motor') fs = componentFieldset('motor', 'Motor', motorCatalogue());
    else if (title === 'Fuel cell') fs = componentFieldset('fuel_cell', 'Fuel cell', fuelCellCatalogue());
    else { fs = document.createElement('fieldset'); const lg = document.createElement('legend'); lg.textContent = title; fs.append(lg); }
    for (const f of groups.get(title) ?? []) fs.append(fieldInput(f));
    if (fs.childElementCount > 1) root.append(fs);
  }
  const bad = Object.keys(drafts);
  if (bad.length) $('design-error').textContent = `unsaved entries refused by the core: ${bad.map((k) => `${k} = ${drafts[k]}`).join(', ')} (the last valid design is running)`;
}
function fieldInput(f) {
  const label = document.createElement('label');
  label.className = 'field';
  const id = 'f-' + f.key.replaceAll('.', '-');
  label.htmlFor = id;
  label.textContent = f.unit ? `${f.label} (${f.unit})` : f.label;
  const input = document.createElement('input');
  input.type = 'number'; input.step = f.integer ? '1' : 'any'; input.id = id;
  input.value = String(f.value);
  input.dataset.key = f.key;
  if (f.key in drafts) { input.value = drafts[f.key]; input.classList.add('invalid'); }
  input.addEventListener('change', onField);
  label.append(input);
  const prov = document.createElement('small');
  prov.className = 'prov';
  prov.textContent = f.provenance ?? '';
  label.title = f.provenance ? `source: ${f.provenance}` : 'no recorded source';
  label.append(prov);
  return label;
}
// A catalogue component: pick an entry (its provenance shown), or customise a copy whose
// fields (and, for a fuel cell, its curve table) become editable.
function componentFieldset(key, title, catalogue) {
  const fs = document.createElement('fieldset');
  const lg = document.createElement('legend');
  lg.textContent = title;
  fs.append(lg);
  const current = design[key];
  const label = document.createElement('label');
  label.textContent = 'catalogue';
  const sel = document.createElement('select');
  sel.id = `pick-${key}`;
  for (const entry of catalogue) {
    const o = document.createElement('option');
    o.value = entry.id; o.textContent = entry.name;
    sel.append(o);
  }
  const custom = document.createElement('option');
  custom.value = ''; custom.textContent = 'custom (edited copy)';
  sel.append(custom);
  sel.value = current.catalogue ?? '';
  label.append(sel);
  fs.append(label);
  const entry = current.catalogue ? catalogue.find((e) => e.id === current.catalogue) : current.custom;
  const prov = document.createElement('p');
  prov.className = 'muted';
  prov.textContent = entry ? `provenance: ${entry.provenance}` : '';
  fs.append(prov);
  const btn = document.createElement('button');
  btn.textContent = `Customise this ${title.toLowerCase()}`;
  btn.addEventListener('click', () => { if (entry) applyDesign({ ...design, [key]: { custom: structuredClone(entry) } }, sel); });
  fs.append(btn);
  sel.addEventListener('change', () => { if (sel.value) applyDesign({ ...design, [key]: { catalogue: sel.value } }, sel); });
  return fs;
}
function applyDesign(next, field) {
  const text = JSON.stringify(next);
  try {
    studio.setDesign(text);
    syncFromCore();
    $('design-error').textContent = '';
    buildFields(); run();
  } catch (e) {
    field?.classList.add('invalid');
    $('design-error').textContent = String(e.message ?? e);
  }
}
function onField(ev) {
  const input = ev.target;
  const key = input.dataset.key;
  try {
    studio.setField(key, input.value === '' ? NaN : Number(input.value));
    delete drafts[key]; saveDrafts();
    input.classList.remove('invalid');
    $('design-error').textContent = '';
    syncFromCore();
    const f = studio.fieldViews().find((x) => x.key === key);
    if (f) { input.parentElement.querySelector('.prov').textContent = f.provenance ?? ''; input.parentElement.title = `source: ${f.provenance}`; }
    run();
  } catch (e) {
    drafts[key] = input.value; saveDrafts();
    input.classList.add('invalid');
    $('design-error').textContent = String(e.message ?? e);
  }
}
function showMigration() {
  const m = studio.migration();
  $('design-note').textContent = m ? `This design file was schema ${m.from} and has been migrated to schema ${m.to}: ${m.notes.join('; ')}` : '';
}

// ---- track ----
for (const name of builtinTracks()) {
  const o = document.createElement('option');
  o.value = o.textContent = name;
  $('builtin').append(o);
}
$('builtin').value = track.text ? '' : track.name;
$('builtin').addEventListener('change', (e) => {
  try { studio.useBuiltinTrack(e.target.value); track = { name: e.target.value, text: '' }; afterTrack(); } catch (err) { $('track-error').textContent = String(err.message ?? err); }
});
async function importFile(file) {
  const text = await file.text();
  try {
    studio.setTrack(file.name, text);
    track = { name: file.name, text };
    $('track-error').textContent = '';
    afterTrack();
  } catch (err) {
    $('track-error').textContent = `${file.name}: ${err.message ?? err} (the current track is kept)`;
  }
}
$('track-file').addEventListener('change', (e) => { if (e.target.files[0]) importFile(e.target.files[0]); });
for (const id of ['map', 'track-panel']) {
  $(id).addEventListener('dragover', (e) => e.preventDefault());
  $(id).addEventListener('drop', (e) => { e.preventDefault(); if (e.dataTransfer.files[0]) importFile(e.dataTransfer.files[0]); });
}
function afterTrack() {
  trackCache = null;
  // The core keeps the strategy if it fits the new track, else starts a fresh one.
  syncFromCore();
  showSummary();
  run();
}
function showSummary() {
  const s = studio.trackSummary();
  const corners = s.corners.map((c) => `  ${c.hand} ${c.start_m.toFixed(0)}–${c.end_m.toFixed(0)} m, min R ${c.min_radius_m.toFixed(1)} m`).join('\n');
  $('track-summary').textContent = `${s.name} (${s.format}): ${s.length_m.toFixed(1)} m, closure ${s.closure_gap_m.toFixed(2)} m, ${s.direction}\n` +
    `elevation ${s.elevation_min_m.toFixed(1)}–${s.elevation_max_m.toFixed(1)} m, grade ${s.grade_min_pct.toFixed(1)} … ${s.grade_max_pct.toFixed(1)} %\n${s.corners.length} corners\n${corners}`;
}

// ---- map and strategy drawing ----
// The track's arrays and summary, fetched from the core once per track.
let trackCache = null;
function trackData() {
  if (!trackCache) trackCache = { summary: studio.trackSummary(), east: studio.trackEast(), north: studio.trackNorth(), elevation: studio.trackElevation() };
  return trackCache;
}
let mapTx = null;
function drawMap() {
  const c = $('map'), g = c.getContext('2d');
  const { east: e, north: n } = trackData();
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < e.length; i++) { x0 = Math.min(x0, e[i]); x1 = Math.max(x1, e[i]); y0 = Math.min(y0, n[i]); y1 = Math.max(y1, n[i]); }
  const s = Math.min((c.width - 20) / (x1 - x0 || 1), (c.height - 20) / (y1 - y0 || 1));
  mapTx = { s, x0, y1, toPx: (i) => [10 + (e[i] - x0) * s, 10 + (y1 - n[i]) * s] };
  g.clearRect(0, 0, c.width, c.height);
  const col = lastResult ? studio.traceColumn($('colour-by').value) : null;
  let lo = col ? Math.min(...col) : 0, hi = col ? Math.max(...col) : 1;
  if (hi - lo < 1e-9) hi = lo + 1;
  // One path per colour band (32 bands): a few strokes instead of one per metre.
  g.lineWidth = 4; g.lineCap = 'round';
  const BANDS = 32, paths = Array.from({ length: BANDS }, () => new Path2D());
  for (let i = 0; i + 1 < e.length; i++) {
    const v = col && i < col.length ? (col[i] - lo) / (hi - lo) : 0.5;
    const k = Math.min(BANDS - 1, Math.max(0, Math.floor(v * BANDS)));
    const [a, b] = mapTx.toPx(i), [p, q] = mapTx.toPx(i + 1);
    paths[k].moveTo(a, b); paths[k].lineTo(p, q);
  }
  paths.forEach((path, k) => { g.strokeStyle = `hsl(${240 - 240 * (k + 0.5) / BANDS}, 70%, 45%)`; g.stroke(path); });
  // Motoring sections on top, the lap line and the stop.
  const step = trackData().summary.step_m;
  g.lineWidth = 9; g.strokeStyle = 'rgba(255,140,0,0.55)';
  for (const sec of design.strategy) {
    if (sec.kind !== 'motor') continue;
    g.beginPath();
    for (let i = Math.round(sec.start_m / step); i <= Math.min(e.length - 1, Math.round((sec.start_m + sec.length_m) / step)); i++) {
      const [a, b] = mapTx.toPx(i); if (i === Math.round(sec.start_m / step)) g.moveTo(a, b); else g.lineTo(a, b);
    }
    g.stroke();
  }
  const [a, b] = mapTx.toPx(0);
  g.fillStyle = '#000'; g.fillRect(a - 4, b - 4, 8, 8);
  g.fillText('lap line / stop', a + 6, b - 6);
  if (marker !== null) {
    const [p, q] = mapTx.toPx(Math.min(e.length - 1, Math.round(marker / step)));
    g.strokeStyle = '#c62828'; g.lineWidth = 3; g.beginPath(); g.arc(p, q, 8, 0, 2 * Math.PI); g.stroke();
  }
  drawStrip();
  drawProfile();
}
let marker = null;
function mark(x_m) { marker = x_m; drawMap(); }
function drawProfile() {
  const c = $('profile'), g = c.getContext('2d'), { elevation: z, summary } = trackData();
  g.clearRect(0, 0, c.width, c.height);
  // The range is the core's (the track summary), the same as the import summary shows.
  const lo = summary.elevation_min_m, hi = Math.max(summary.elevation_max_m, lo + 1e-9);
  g.strokeStyle = '#6b4f2a'; g.beginPath();
  for (let i = 0; i < z.length; i++) { const px = i / (z.length - 1) * c.width, py = c.height - 6 - (z[i] - lo) / (hi - lo) * (c.height - 20); if (i) g.lineTo(px, py); else g.moveTo(px, py); }
  g.stroke();
  g.fillStyle = '#1b1f24'; g.font = '11px system-ui'; g.fillText(`elevation, m (${lo.toFixed(1)} … ${hi.toFixed(1)})`, 4, 11);
}
$('colour-by').addEventListener('change', () => drawMap());
function drawStrip() {
  const c = $('strip'), g = c.getContext('2d'), L = trackData().summary.length_m;
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = '#e5e7eb'; g.fillRect(0, 12, c.width, 16);
  g.font = '10px system-ui';
  design.strategy.forEach((s, k) => {
    const x = s.start_m / L * c.width;
    const w = s.kind === 'motor' ? s.length_m / L * c.width : c.width - x;
    g.fillStyle = s.kind === 'motor' ? '#ff8c00' : '#c62828';
    g.fillRect(x, 10, w, 20);
    // Handles at the edges that can be dragged.
    g.fillStyle = '#1b1f24';
    g.fillRect(x - 1, 8, 2, 24);
    if (s.kind === 'motor') g.fillRect(x + w - 1, 8, 2, 24);
    const text = s.kind === 'motor' ? `${k + 1}: ${s.current_a}${s.current_end_a !== undefined ? `→${s.current_end_a}` : ''} A` : `${k + 1}: brake`;
    if (g.measureText(text).width < w - 4) g.fillText(text, x + 3, 24);
  });
  g.fillStyle = '#1b1f24'; g.fillText('0 m', 1, 40); g.fillText(`${L.toFixed(0)} m`, c.width - 40, 40);
}
function toPosition(ev) {
  const c = $('map'), r = c.getBoundingClientRect();
  const px = (ev.clientX - r.left) * c.width / r.width, py = (ev.clientY - r.top) * c.height / r.height;
  return studio.nearestPositionM(mapTx.x0 + (px - 10) / mapTx.s, mapTx.y1 - (py - 10) / mapTx.s);
}
// Dragging on the map or the strip: grab a section's start or end to resize it, its
// middle to move it, or empty track to draw a new one. The core keeps the sections apart
// and in whole metres; the lap is re-simulated and redrawn once per frame while dragging.
const EDGE_PX = 8;
let dragging = false, framePending = false;
function mapTolerance() { return EDGE_PX / mapTx.s; }
function stripPosition(ev) {
  const c = $('strip'), r = c.getBoundingClientRect();
  return (ev.clientX - r.left) / r.width * trackData().summary.length_m;
}
function stripTolerance() { return EDGE_PX * trackData().summary.length_m / $('strip').getBoundingClientRect().width; }
function redrawSoon() {
  if (framePending) return;
  framePending = true;
  requestAnimationFrame(() => { framePending = false; syncFromCore(false); run(); });
}
const CURSORS = { start: 'ew-resize', end: 'ew-resize', body: 'grab' };
for (const [id, pos, tol] of [['map', toPosition, mapTolerance], ['strip', stripPosition, stripTolerance]]) {
  const el = $(id);
  el.addEventListener('pointerdown', (ev) => {
    const x = pos(ev);
    if (studio.grab(x, tol()) === null) studio.beginNewSection(x, Number($('add-current').value) || 25);
    dragging = true;
    el.setPointerCapture(ev.pointerId);
  });
  el.addEventListener('pointermove', (ev) => {
    const x = pos(ev);
    if (dragging) { if (studio.dragTo(x)) redrawSoon(); return; }
    const h = studio.hitSection(x, tol());
    el.style.cursor = h ? CURSORS[h.part] : 'crosshair';
  });
  const finish = () => { if (!dragging) return; dragging = false; studio.endDrag(); syncFromCore(); run(); };
  el.addEventListener('pointerup', finish);
  el.addEventListener('pointercancel', finish);
}
// The core clips the new section so it overlaps nothing (and refuses what would not fit).
function addSection(start, length, current = 25) {
  try {
    if (studio.addSection(start, length, current)) { syncFromCore(); run(); }
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = String(e.message ?? e); }
}
function syncFromCore(persist = true) {
  designText = studio.designJson();
  design = JSON.parse(designText);
  if (persist) save();
}
$('add-section').addEventListener('submit', (ev) => {
  ev.preventDefault();
  addSection(Number($('add-start').value), Number($('add-length').value), Number($('add-current').value));
});
function setStrategy(list) {
  try {
    studio.setStrategy(JSON.stringify(list));
    design.strategy = list; designText = JSON.stringify(design);
    $('strategy-error').textContent = '';
    save();
    run();
  } catch (e) { $('strategy-error').textContent = String(e.message ?? e); }
}
// The sections as a table: every number editable from the keyboard (an empty end current
// keeps the current constant; a value makes it ramp along the section).
function drawSections() {
  const tb = $('sections').tBodies[0];
  tb.replaceChildren();
  const edit = (k, field, value) => {
    const list = structuredClone(design.strategy);
    if (value === '' && field === 'current_end_a') delete list[k][field]; else list[k][field] = Number(value);
    setStrategy(list);
  };
  const cell = (k, field, value, label, step) => {
    const inp = document.createElement('input');
    inp.type = 'number'; inp.step = step; inp.value = value ?? ''; inp.setAttribute('aria-label', `${label} of section ${k + 1}`);
    if (field === 'current_end_a') inp.placeholder = 'constant';
    inp.addEventListener('change', () => edit(k, field, inp.value));
    return inp;
  };
  design.strategy.forEach((s, k) => {
    const tr = document.createElement('tr');
    for (let i = 0; i < 6; i++) tr.append(document.createElement('td'));
    tr.cells[0].textContent = `${k + 1} ${s.kind}`;
    tr.cells[1].append(cell(k, 'start_m', s.start_m, 'start, m', '1'));
    if (s.kind === 'motor') {
      tr.cells[2].append(cell(k, 'length_m', s.length_m, 'length, m', '1'));
      tr.cells[3].append(cell(k, 'current_a', s.current_a, 'current, A', '0.5'));
      tr.cells[4].append(cell(k, 'current_end_a', s.current_end_a, 'end current, A', '0.5'));
    } else {
      tr.cells[2].textContent = '→ stop';
    }
    const del = document.createElement('button');
    del.textContent = 'Delete'; del.setAttribute('aria-label', `delete section ${k + 1}`);
    del.addEventListener('click', () => setStrategy(design.strategy.filter((_, j) => j !== k)));
    tr.cells[5].append(del);
    tb.append(tr);
  });
}

// ---- lap, results and traces ----
function run() {
  if (window.studioTest) window.studioTest.runs++;
  lastResult = studio.simulate();
  const r = lastResult;
  const rows = [
    ['score', `${r.km_per_m3.toFixed(1)} km/m³`, true], ['', `${r.km_per_kwh.toFixed(1)} km/kWh · ${r.gasoline_km_per_l.toFixed(0)} km/L gasoline eq.`],
    ['lap time', `${r.lap_time_s.toFixed(1)} s of ${r.lap_time_limit_s.toFixed(1)} s`], ['hydrogen', `${(r.hydrogen_kg * 1e3).toFixed(3)} g/lap · ${(r.hydrogen_per_run_kg * 1e3).toFixed(2)} g/run`],
    ['supercapacitor', `${r.supercap.required_capacity_j.toFixed(0)} J, ${r.supercap.required_capacitance_f.toFixed(1)} F`],
    ['traction', `peak ${r.traction.peak_tractive_n.toFixed(0)} N of ${r.traction.available_dry_n.toFixed(0)} N dry / ${r.traction.available_wet_n.toFixed(0)} N wet`],
    ['fuel-cell cycles', String(r.power_cycles)], ['feasible', r.feasible ? 'yes' : 'no'],
  ];
  $('results').replaceChildren(...rows.flatMap(([k, v, big]) => { const a = document.createElement('span'); a.textContent = k; const b = document.createElement('span'); b.textContent = v; if (big) b.className = 'big'; b.dataset.key = k; return [a, b]; }));
  const words = studio.violationMessages();
  $('violations').replaceChildren(...r.violations.map((v, k) => {
    const li = document.createElement('li');
    li.className = 'error';
    const where = v.at_m ?? v.from_m;
    const b = document.createElement('button');
    b.textContent = words[k] + (where !== undefined ? ' (show on the map)' : '');
    if (where !== undefined) b.addEventListener('click', () => mark(where));
    li.append(b);
    return li;
  }));
  drawMap(); drawSections(); drawTraces(); drawLapCharts();
}
// Traces against distance or time (speed; motor and fuel-cell power; supercapacitor
// energy), drawn by the core; while the optimiser runs, its best so far is dashed over them.
function drawTraces() { studio.drawTraces('traces', $('trace-x').value); }
$('trace-x').addEventListener('change', () => drawTraces());

// The motor's efficiency map with this lap's operating points, and the lap's energy as a
// Sankey diagram: both drawn by the core (plotters) on their canvases.
function drawLapCharts() {
  const pts = $('effmap-points');
  pts.getContext('2d').clearRect(0, 0, pts.width, pts.height);
  studio.drawEfficiencyMap('effmap', 'effmap-points');
  studio.drawBreakdown('sankey');
}
$('sankey-svg').addEventListener('click', () => download('breakdown.svg', new Blob([studio.breakdownSvg(640, 340)], { type: 'image/svg+xml' })));

// Hover read-out on the traces (the core finds the node under the pointer), marked on the map.
$('traces').addEventListener('pointermove', (ev) => {
  if (!lastResult) return;
  const c = $('traces'), r = c.getBoundingClientRect();
  const i = studio.traceIndexAtPixel($('trace-x').value, (ev.clientX - r.left) * c.width / r.width, c.width);
  const row = studio.traceAt(i), v = (col) => row[TRACE_COLUMNS.indexOf(col)];
  $('readout').textContent = `${v('position_m').toFixed(0)} m, ${v('time_s').toFixed(1)} s: ${v('speed_kmh').toFixed(1)} km/h, motor ${v('motor_power_w').toFixed(0)} W at ${v('motor_current_a').toFixed(1)} A, ${v('motor_speed_rpm').toFixed(0)} rpm, ${v('motor_torque_nm').toFixed(2)} N·m, η ${(100 * v('motor_efficiency')).toFixed(1)} %, fuel cell ${v('fuel_cell_power_w').toFixed(0)} W, supercap ${v('supercap_energy_j').toFixed(0)} J`;
  mark(v('position_m'));
});

// ---- optimiser in a module worker ----
const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
worker.onmessage = (e) => {
  const m = e.data;
  if (m.type === 'best-traces') {
    studio.setOverlay(m.traces); drawTraces();
  } else if (m.type === 'progress') {
    const p = m.progress;
    memorySamples.push([p.generation, m.memory_bytes]);
    $('opt-progress').textContent = `generation ${p.generation}: ` + (p.best_km_per_m3 ? `best ${p.best_km_per_m3.toFixed(1)} km/m³` : 'no feasible strategy yet') + `, ${(p.feasible_share * 100).toFixed(0)} % feasible`;
  } else if (m.type === 'done') {
    optimiserBest = m.best; studio.setOverlay(null); drawTraces();
    $('opt-run').disabled = false; $('opt-cancel').disabled = true; $('opt-apply').disabled = !m.best;
    $('opt-progress').textContent += m.cancelled ? ' — cancelled (best so far kept)' : ' — finished';
  } else if (m.type === 'bound') {
    $('opt-progress').textContent += ` · bound ${m.bound.km_per_m3.toFixed(1)} km/m³${m.bound.approximate ? ' (approximate, hybrid)' : ''}, the best uses ${m.bound.gap.text}`;
  } else if (m.type === 'study-progress') {
    $('study-progress').textContent = `point ${m.done} of ${m.total}`;
  } else if (m.type === 'study-done') {
    studyTable = m.table; studyCsv = m.csv;
    $('study-run').disabled = false;
    for (const id of ['study-csv', 'study-png', 'study-svg']) $(id).disabled = false;
    $('study-progress').textContent = `${m.table.study}: ${m.table.rows.length} points (${m.table.method})`;
    $('study-findings').textContent = m.table.findings.join('\n');
    drawStudy();
  } else if (m.type === 'study-error') {
    $('study-progress').textContent = `error: ${m.message}`;
    $('study-run').disabled = false;
  } else if (m.type === 'error') {
    $('opt-progress').textContent = `error: ${m.message}`;
    $('opt-run').disabled = false; $('opt-cancel').disabled = true;
  }
};
function startOptimiser(settings) {
  memorySamples.length = 0;
  $('opt-run').disabled = true; $('opt-cancel').disabled = false; $('opt-apply').disabled = true;
  worker.postMessage({ type: 'run', design: designText, trackName: track.name, trackText: track.text, settings });
}
$('opt-run').addEventListener('click', () => startOptimiser({}));
$('opt-cancel').addEventListener('click', () => worker.postMessage({ type: 'cancel' }));
$('opt-apply').addEventListener('click', () => { if (optimiserBest) setStrategy(optimiserBest.strategy); });

// ---- studies: run in the worker, plotted here from the core's table ----
let studyTable = null, studyCsv = '';
$('study-run').addEventListener('click', () => {
  $('study-run').disabled = true;
  const settings = $('study-quick').checked ? { population: 40, generations: 60, polish_evaluations: 500 } : {};
  worker.postMessage({ type: 'study', name: $('study-name').value, design: designText, trackName: track.name, trackText: track.text, settings });
});
// The study's chart is drawn by the core from its table (plotters), here and as SVG.
function drawStudy() { drawStudyCore('study-plot', studyTable); }
function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob); a.download = name; a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
$('study-csv').addEventListener('click', () => download(`${studyTable.study}.csv`, new Blob([studyCsv], { type: 'text/csv' })));
$('study-png').addEventListener('click', () => $('study-plot').toBlob((b) => download(`${studyTable.study}.png`, b)));
$('study-svg').addEventListener('click', () => {
  const c = $('study-plot');
  download(`${studyTable.study}.svg`, new Blob([studySvg(studyTable, c.width, c.height)], { type: 'image/svg+xml' }));
});

// ---- design file: export, import, share ----
$('export-design').addEventListener('click', () => {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([studio.designJson()], { type: 'application/json' }));
  a.download = 'design.json';
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
});
$('design-file').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  if (!f) return;
  const text = await f.text();
  try {
    studio.setDesign(text);
    syncFromCore();
    $('design-error').textContent = '';
    showMigration(); buildFields(); run();
  } catch (err) { $('design-error').textContent = `${f.name}: ${err.message ?? err} (the current design is kept)`; }
});
$('share').addEventListener('click', () => {
  const bytes = new TextEncoder().encode(designText);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  const enc = btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
  const link = `${location.origin}${location.pathname}#design=${enc}` + (track.text ? '' : `&track=${encodeURIComponent(track.name)}`);
  $('share-link').value = link;
  if (track.text) $('share-link').title = 'an imported track is not carried by the link: import it again where you open it';
});

// For the end-to-end tests: page pixels of a lap position, the strategy, and counters.
window.studioTest = {
  runs: 0,
  pixel(id, x_m) {
    const c = $(id);
    c.scrollIntoView({ block: 'center' });
    const r = c.getBoundingClientRect();
    if (id === 'strip') return { x: r.left + x_m / trackData().summary.length_m * r.width, y: r.top + r.height * 0.45 };
    const [px, py] = mapTx.toPx(studio.traceIndexAt('position_m', x_m));
    return { x: r.left + px * r.width / c.width, y: r.top + py * r.height / c.height };
  },
  strategy: () => JSON.parse(studio.designJson()).strategy,
  designJson: () => studio.designJson(),
  optimiserOverlay: () => studio.hasOverlay(),
  // Milliseconds per call of each part of a redraw (for finding what a frame costs).
  timings() {
    const t = (f, n = 20) => { f(); const t0 = performance.now(); for (let i = 0; i < n; i++) f(); return (performance.now() - t0) / n; };
    return { simulate: t(() => { lastResult = studio.simulate(); }), map: t(drawMap), sections: t(drawSections), efficiency_map_and_sankey: t(drawLapCharts), traces: t(drawTraces), run: t(run) };
  },
};
// For the browser benchmark: the page's own lap and redraw, timed from outside.
window.studioBench = { lap: () => studio.simulate(), laps: (n, trace) => studio.benchLaps(n, trace), lapAndRedraw: () => run(), optimise: startOptimiser, memorySamples };

// Frames keep coming while the optimiser runs (shown so a test and a user can see it).
let frames = 0;
(function tick() { frames++; $('frames').textContent = `frames drawn: ${frames}`; requestAnimationFrame(tick); })();

buildFields();
showMigration();
showSummary();
run();
window.studioReady = true;
