// Undo and redo: the core keeps the history of every edit (design, strategy, track, a
// drag, an applied result or calibration); the buttons and Ctrl/Cmd+Z, Shift+Ctrl/Cmd+Z
// and Ctrl+Y step through it, and the whole page is refreshed from the core after.
import { $, studio, drafts, saveDrafts, changed, onChange } from './state.js';
import { showMigration } from './editor.js';

function step(f) {
  if (!f()) return;
  // The page now shows the core's state: entries it refused belong to the state left.
  for (const k of Object.keys(drafts)) delete drafts[k];
  saveDrafts();
  for (const id of ['design-error', 'design-file-error', 'track-error', 'strategy-error']) $(id).textContent = '';
  showMigration();
  changed({ design: true, track: true });
}
export const undo = () => step(() => studio.undo());
export const redo = () => step(() => studio.redo());

/** Enable the buttons and title them with what they would do. */
export function showHistory() {
  $('undo').disabled = !studio.canUndo();
  $('redo').disabled = !studio.canRedo();
  $('undo').title = studio.undoLabel() ?? 'nothing to undo';
  $('redo').title = studio.redoLabel() ?? 'nothing to redo';
}

$('undo').addEventListener('click', undo);
$('redo').addEventListener('click', redo);
const typing = (el) => el instanceof HTMLElement && (el.isContentEditable || ['INPUT', 'TEXTAREA', 'SELECT'].includes(el.tagName));
addEventListener('keydown', (ev) => {
  if (!(ev.ctrlKey || ev.metaKey) || ev.altKey || typing(ev.target)) return;
  const key = ev.key.toLowerCase();
  if (key === 'z') { ev.preventDefault(); if (ev.shiftKey) redo(); else undo(); }
  else if (key === 'y' && !ev.shiftKey) { ev.preventDefault(); redo(); }
});
onChange(() => showHistory());
showHistory();
