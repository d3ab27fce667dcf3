// The page's state: the one core Studio (design, track, strategy, last lap, drag,
// overlay: all held in wasm), what the page keeps of it (synced from the core here and
// nowhere else), its persistence, and the change notifications the other modules follow.
import init, { Studio, isShareLink } from './pkg/mileage_studio.js';
import { messageOf } from './protocol.js';

await init();

const KEY = 'mileage-studio/v1';
const DRAFTS = 'mileage-studio/v1/drafts';
const read = (key, fallback) => { try { return localStorage.getItem(key) ?? fallback; } catch { return fallback; } };

export const $ = (id) => document.getElementById(id);
export { messageOf };

// A share link (the URL fragment, which never leaves the browser) wins over the saved
// state; either falls back to the defaults in the core, which says what it did. A cut or
// garbled link keeps the saved state (studio.linkNote() says so).
export const studio = Studio.open(location.hash.slice(1), read(KEY, undefined));
for (const note of studio.notes()) console.warn(note);

/** What the page keeps of the core's state, refreshed by `sync`. */
export const view = {
  /** The strategy as the design file lists it (for the sections table). */
  strategy: [],
  /** The sections as drawn: `[{kind, start_m, end_m, start_node, end_node, label}]`. */
  sections: [],
  /** Where the track came from: `{name, text}`. */
  track: { name: '', text: '' },
  /** The track summary. */
  summary: null,
  /** What the driver did on the logged lap against the plan (`Studio.debriefMarks`), or null. */
  debrief: null,
};

/** Refresh `view` from the core (the track too when `track`), and save unless told not to. */
export function sync({ persist = true, track = false } = {}) {
  view.strategy = studio.strategy();
  view.sections = studio.sectionViews();
  if (track || !view.summary) { view.track = studio.trackSource(); view.summary = studio.trackSummary(); }
  if (persist) save();
}

// A log too large for the storage is left out of it, and the core says so in the log's text.
function save() {
  try { localStorage.setItem(KEY, studio.savedState()); studio.markLogStored(true, true); return; } catch { /* too large, or storage off */ }
  try { localStorage.setItem(KEY, studio.savedStateWithoutLog()); studio.markLogStored(false, true); } catch { studio.markLogStored(false, false); }
}

// What the user typed into a field the core refused is kept (and survives a reload)
// until it is corrected.
export const drafts = (() => { try { return JSON.parse(read(DRAFTS, '{}')); } catch { return {}; } })();
export function saveDrafts() { try { localStorage.setItem(DRAFTS, JSON.stringify(drafts)); } catch { /* storage off */ } }

const listeners = [];
/**
 * Follow changes: `f(what)` is called after every change, `what` saying what changed
 * (`design`: fields must be rebuilt; `track`: the track was replaced; `live`: a frame of
 * a drag, not saved).
 */
export function onChange(f) { listeners.push(f); }
/** Something changed in the core: sync, save and tell every follower. */
export function changed(what = {}) {
  sync({ persist: !what.live, track: !!what.track });
  for (const f of listeners) f(what);
}

/** Save a blob under a file name (a download). */
export function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob); a.download = name; a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** A pointer event's position on an element, CSS pixels from its content's top left. */
/**
 * A file taken from the picker `inputId` or dropped on any element of `dropIds`, handed to
 * `take(file)`; the picker is cleared after each pick, so the same file can be picked again.
 */
export function acceptFiles(inputId, dropIds, take) {
  $(inputId).addEventListener('change', (e) => { if (e.target.files[0]) take(e.target.files[0]); e.target.value = ''; });
  for (const id of dropIds) {
    $(id).addEventListener('dragover', (e) => e.preventDefault());
    $(id).addEventListener('drop', (e) => { e.preventDefault(); if (e.dataTransfer.files[0]) take(e.dataTransfer.files[0]); });
  }
}

export function cssPoint(el, ev) {
  const r = el.getBoundingClientRect();
  return [ev.clientX - r.left - el.clientLeft, ev.clientY - r.top - el.clientTop];
}

sync();
// The link is read once: its design is now saved as this browser's work (sync), and it
// leaves the address so a reload keeps the edits made after it. A link pasted into the
// address of the open page (only the fragment changes) is opened by a reload.
// Any other fragment (an anchor in the page) is left alone.
if (studio.linkNote()) history.replaceState(null, '', location.pathname + location.search);
addEventListener('hashchange', () => { if (isShareLink(location.hash)) location.reload(); });
