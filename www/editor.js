// The design editor: the core's field groups (in its order, user units, provenance), the
// motor and fuel-cell pickers, and the design file (export, import, share link).
import { $, studio, drafts, saveDrafts, changed, onChange, messageOf, download } from './state.js';
import { designList, configurationList } from './pkg/mileage_studio.js';

export function buildFields() {
  const root = $('fields');
  root.replaceChildren();
  for (const g of studio.fieldGroups()) {
    const fs = document.createElement('fieldset');
    const lg = document.createElement('legend');
    lg.textContent = g.title;
    fs.append(lg);
    if (g.component) fs.append(...componentPicker(g.title, g.component));
    for (const f of g.fields) fs.append(fieldInput(f));
    if (fs.childElementCount > 1) root.append(fs);
  }
  // A refused entry kept from before a reload: its message again, under its field.
  for (const key of Object.keys(drafts)) {
    const input = root.querySelector(`input[data-key="${CSS.escape(key)}"]`);
    if (input) showFieldError(input, studio.fieldRefusal(key, drafts[key]) ?? '');
  }
}

// The core's plain words for a refused entry, right under its field.
function showFieldError(input, message) {
  const out = document.getElementById(`${input.id}-error`);
  if (out) out.textContent = message;
}

// Where a value comes from: a small "source" tag, the details on hover (and for screen
// readers), not a line of text under every field.
function sourceTag(into, provenance) {
  into.replaceChildren();
  if (!provenance) return;
  const tag = document.createElement('span');
  tag.className = 'source-tag'; tag.textContent = 'source'; tag.title = provenance; tag.tabIndex = 0;
  const details = document.createElement('span');
  details.className = 'sr-only'; details.textContent = `: ${provenance}`;
  into.append(tag, details);
}

function showProvenance(label, provenance) {
  sourceTag(label.querySelector('.prov'), provenance);
  label.title = provenance ? `source: ${provenance}` : 'no recorded source';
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
  const prov = document.createElement('small');
  prov.className = 'prov';
  const error = document.createElement('small');
  error.className = 'field-error';
  error.id = `${id}-error`;
  error.setAttribute('role', 'alert');
  input.setAttribute('aria-describedby', error.id);
  label.append(input, prov, error);
  showProvenance(label, f.provenance);
  return label;
}

// A catalogue component: pick an entry (its provenance shown), or customise a copy whose
// fields (and, for a fuel cell, its curve table) become editable.
function componentPicker(title, c) {
  const label = document.createElement('label');
  label.textContent = 'catalogue';
  const sel = document.createElement('select');
  sel.id = `pick-${c.key}`;
  for (const [id, name] of c.options) {
    const o = document.createElement('option');
    o.value = id; o.textContent = name;
    sel.append(o);
  }
  const custom = document.createElement('option');
  custom.value = ''; custom.textContent = 'custom (edited copy)';
  sel.append(custom);
  sel.value = c.catalogue ?? '';
  label.append(sel);
  const prov = document.createElement('p');
  prov.className = 'muted';
  sourceTag(prov, c.provenance);
  const btn = document.createElement('button');
  btn.textContent = `Customise this ${title.toLowerCase()}`;
  // A refused pick or customisation is explained right under the picker.
  const error = document.createElement('p');
  error.className = 'error';
  error.id = `${sel.id}-error`;
  error.setAttribute('role', 'alert');
  sel.setAttribute('aria-describedby', error.id);
  btn.addEventListener('click', () => edit(() => studio.customiseComponent(c.key), sel));
  sel.addEventListener('change', () => { if (sel.value) edit(() => studio.pickComponent(c.key, sel.value), sel); });
  return [label, error, prov, btn];
}

// An edit by a control other than a number field (a picker): its message goes under the
// control when it has a place for one, else under the fields.
function edit(f, field) {
  const out = (field && document.getElementById(`${field.id}-error`)) || $('design-error');
  try {
    f();
    out.textContent = '';
    field?.classList.remove('invalid');
  } catch (e) {
    field?.classList.add('invalid');
    out.textContent = messageOf(e);
    return;
  }
  changed({ design: true });
}

function onField(ev) {
  const input = ev.target;
  // Chromium fires `change` on a focused input removed when the fields are rebuilt (a
  // track switch): its value belongs to the state before, so it is not applied.
  if (!input.isConnected) return;
  const key = input.dataset.key;
  try {
    // The core reads the text as typed, in the unit shown.
    studio.setField(key, input.value);
    delete drafts[key]; saveDrafts();
    input.classList.remove('invalid');
    showFieldError(input, '');
    $('design-error').textContent = '';
    const f = studio.fieldViews().find((x) => x.key === key);
    if (f) showProvenance(input.parentElement, f.provenance);
  } catch (e) {
    drafts[key] = input.value; saveDrafts();
    input.classList.add('invalid');
    showFieldError(input, messageOf(e));
    return;
  }
  changed();
}

export function showMigration() {
  const m = studio.migration();
  $('design-note').textContent = m ? `This design file was schema ${m.from} and has been migrated to schema ${m.to}: ${m.notes.join('; ')}` : '';
}

$('export-design').addEventListener('click', () => download('design.json', new Blob([studio.designJson()], { type: 'application/json' })));
$('design-file').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  if (!f) return;
  const text = await f.text();
  try {
    studio.setDesign(text);
    $('design-file-error').textContent = '';
    showMigration();
  } catch (err) { $('design-file-error').textContent = `${f.name}: ${messageOf(err)} (the current design is kept)`; return; }
  changed({ design: true });
});
// Copy link: the core writes the fragment (design and track, compressed) and the note
// saying how long the link is and what it carries; the page only copies it.
// A link too long for many apps (an imported track's file in it): the design alone, or
// the files to send instead, are offered beside it.
async function copy(fragment, note) {
  const link = `${location.origin}${location.pathname}#${fragment}`;
  $('share-link').value = link;
  let copied = true;
  try { await navigator.clipboard.writeText(link); } catch { copied = false; $('share-link').select(); }
  $('share-note').textContent = note(link.length, copied);
  return link.length;
}
$('share').addEventListener('click', async () => {
  const n = await copy(studio.shareFragment(), (n, c) => studio.shareCopyNote(n, c));
  $('share-long').hidden = !studio.shareLinkIsLong(n);
});
$('share-design-only').addEventListener('click', () => copy(studio.shareFragmentDesignOnly(), (n, c) => studio.shareDesignOnlyNote(n, c)));
$('share-files').addEventListener('click', () => {
  download('design.json', new Blob([studio.designJson()], { type: 'application/json' }));
  const t = studio.trackSource();
  if (t.text) download(t.name, new Blob([t.text], { type: 'text/plain' }));
});
// What became of the link this page was opened with (loaded, or refused and the work kept).
const note = studio.linkNote();
if (note) {
  $('link-note').textContent = note.message;
  $('link-note').classList.toggle('refused', !note.loaded);
  $('link-note').hidden = false;
}

onChange((what) => { if (what.design) buildFields(); $('configuration').value = studio.configuration(); });

// Start from a shipped design (its car, track, rules and strategy: one edit to undo), and
// switch the powertrain keeping the rest of the car; the core says what is wrong.
for (const [id, name] of designList()) $('design-builtin').append(new Option(name, id));
for (const [name, words] of configurationList()) $('configuration').append(new Option(words, name));
$('configuration').value = studio.configuration();
$('design-builtin').addEventListener('change', (e) => {
  const id = e.target.value;
  if (!id) return;
  try {
    studio.loadBuiltinDesign(id);
    $('design-builtin-note').textContent = `Started from “${e.target.selectedOptions[0].text}” on its own track (Undo brings your design back).`;
  } catch (err) { $('design-builtin-note').textContent = messageOf(err); }
  e.target.value = '';
  changed({ design: true, track: true });
});
$('configuration').addEventListener('change', (e) => {
  try {
    studio.setConfiguration(e.target.value);
    $('design-builtin-note').textContent = '';
  } catch (err) { $('design-builtin-note').textContent = messageOf(err); }
  changed({ design: true });
});
