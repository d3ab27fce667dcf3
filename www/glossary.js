// The glossary: the core's short entries as a section of the page, and a "?" link next to
// every term marked `data-term="<id>"` in the page, to its entry (its text on hover too).
import { glossary } from './pkg/mileage_studio.js';
import { $ } from './state.js';

const terms = glossary();
const list = $('glossary-list');
for (const t of terms) {
  const dt = document.createElement('dt');
  dt.id = `g-${t.id}`; dt.textContent = t.term;
  const dd = document.createElement('dd');
  dd.textContent = t.text;
  list.append(dt, dd);
}
/** A "?" link to term `id`'s entry (null if there is no such entry). */
export function termLink(id) {
  const t = terms.find((x) => x.id === id);
  if (!t) return null;
  const a = document.createElement('a');
  a.className = 'q'; a.href = `#g-${t.id}`; a.textContent = '?';
  a.title = `${t.term}: ${t.text}`;
  a.setAttribute('aria-label', `What is ${t.term}?`);
  // Scrolled to without touching the address (its fragment is a share link).
  a.addEventListener('click', (e) => {
    e.preventDefault();
    const dt = $(`g-${t.id}`);
    dt.scrollIntoView({ block: 'center' });
    for (const x of list.querySelectorAll('.current')) x.classList.remove('current');
    dt.classList.add('current');
  });
  return a;
}
for (const el of document.querySelectorAll('[data-term]')) {
  const a = termLink(el.dataset.term);
  if (a) el.append(a);
}
