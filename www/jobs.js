// The optimiser's worker (one, shared by the optimiser and the studies): sends the
// protocol's messages and hands each reply to the module that handles its type.
import { MSG } from './protocol.js';

const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
const handlers = new Map();
worker.onmessage = (e) => handlers.get(e.data.type)?.(e.data);

/** Send a message built by protocol.js. */
export const send = (m) => worker.postMessage(m);
/** Handle replies of a type (one of `MSG`). */
export function on(type, f) {
  if (!Object.values(MSG).includes(type)) throw new Error(`not a protocol message: ${type}`);
  handlers.set(type, f);
}
