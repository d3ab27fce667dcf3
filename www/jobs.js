// The coordinating worker (one, shared by the optimiser and the studies; it shares the
// laps over a pool of workers): sends the protocol's messages with the pool size the page
// asks for, and hands each reply to the module that handles its type.
import { MSG } from './protocol.js';

const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
const handlers = new Map();
worker.onmessage = (e) => handlers.get(e.data.type)?.(e.data);

const KEY = 'mileage-studio.workers';
/** Workers by default: one per logical core, at most 8 (the result is the same for any count). */
export const defaultWorkers = () => Math.max(1, Math.min(8, navigator.hardwareConcurrency || 1));
/** The pool size in use: the user's choice (kept across reloads) or the default. */
export function workers() {
  const n = Number(localStorage.getItem(KEY));
  return Number.isInteger(n) && n >= 1 && n <= 16 ? n : defaultWorkers();
}
/** Set the pool size (1–16); anything else goes back to the default. */
export function setWorkers(n) {
  if (Number.isInteger(n) && n >= 1 && n <= 16) localStorage.setItem(KEY, String(n));
  else localStorage.removeItem(KEY);
}

/** Send a message built by protocol.js (runs and studies get the pool size). */
export const send = (m) => worker.postMessage([MSG.RUN, MSG.STUDY, MSG.WARM].includes(m.type) ? { ...m, workers: workers() } : m);
/** Handle replies of a type (one of `MSG`). */
export function on(type, f) {
  if (!Object.values(MSG).includes(type)) throw new Error(`not a protocol message: ${type}`);
  handlers.set(type, f);
}

// The pool size field, if the page has one: shows the size in use, sets it on change.
const field = document.getElementById('workers');
if (field) {
  field.value = workers();
  field.addEventListener('change', () => { setWorkers(Number(field.value)); field.value = workers(); });
}
