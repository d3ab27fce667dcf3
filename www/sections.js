// The strategy as a table: every number editable from the keyboard (an empty end current
// keeps the current constant; a value makes it ramp along the section), and a form that
// adds a section (the core clips it so it overlaps nothing).
import { $, studio, view, changed, onChange, messageOf } from './state.js';

export function setStrategy(list) {
  try {
    studio.setStrategy(JSON.stringify(list));
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = messageOf(e); return; }
  changed();
}

function addSection(start, length, current = 25) {
  let added = false;
  try {
    added = studio.addSection(start, length, current);
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = messageOf(e); }
  if (added) changed();
}
$('add-section').addEventListener('submit', (ev) => {
  ev.preventDefault();
  addSection(Number($('add-start').value), Number($('add-length').value), Number($('add-current').value));
});

export function drawSections() {
  const tb = $('sections').tBodies[0];
  tb.replaceChildren();
  const edit = (k, field, value) => {
    const list = structuredClone(view.strategy);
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
  view.strategy.forEach((s, k) => {
    const tr = document.createElement('tr');
    for (let i = 0; i < 6; i++) tr.append(document.createElement('td'));
    tr.cells[0].textContent = `${k + 1} ${s.kind}`;
    tr.cells[1].append(cell(k, 'start_m', s.start_m, 'start, m', '1'));
    if (s.kind === 'motor') {
      tr.cells[2].append(cell(k, 'length_m', s.length_m, 'length, m', '1'));
      tr.cells[3].append(cell(k, 'current_a', s.current_a, 'current, A', '0.5'));
      // The current the motor delivered where it held this section at its limit.
      const held = view.sections[k]?.delivered;
      if (held) {
        const note = document.createElement('div');
        note.className = 'held'; note.textContent = held;
        tr.cells[3].append(note);
      }
      tr.cells[4].append(cell(k, 'current_end_a', s.current_end_a, 'end current, A', '0.5'));
    } else {
      tr.cells[2].textContent = '→ stop';
    }
    const del = document.createElement('button');
    del.textContent = 'Delete'; del.setAttribute('aria-label', `delete section ${k + 1}`);
    del.addEventListener('click', () => setStrategy(view.strategy.filter((_, j) => j !== k)));
    tr.cells[5].append(del);
    tb.append(tr);
  });
}

onChange((what) => { if (!what.live) drawSections(); });
