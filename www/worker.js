// The optimiser's worker: its own wasm instance drives the GA's stepped API, posts
// progress after every generation, and yields so a cancel message can get in. The
// messages are those of protocol.js.
import init, { OptimizerHandle, StudyHandle } from './pkg/mileage_studio.js';
import * as msg from './protocol.js';

const ready = init();
let wasm = null;
ready.then((w) => { wasm = w; });
let cancel = false;
const yieldToMessages = () => new Promise((r) => setTimeout(r, 0));

async function runStudy(m) {
  try {
    const st = new StudyHandle(m.name, m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}));
    const n = st.len();
    for (let k = 0; k < n; k++) {
      st.runNext();
      postMessage(msg.studyProgress(k + 1, n));
      await yieldToMessages();
    }
    postMessage(msg.studyDone(st.table(), st.csv(), st.summary()));
    st.free();
  } catch (err) { postMessage(msg.studyError(msg.messageOf(err))); }
}

async function runOptimiser(m) {
  cancel = false;
  try {
    const o = new OptimizerHandle(m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}));
    let p, shown = null;
    do {
      p = o.step(1);
      postMessage(msg.progress(p, wasm ? wasm.memory.buffer.byteLength : 0));
      // The best strategy's traces, each time it improves, for the page to draw.
      if (p.best_feasible_hydrogen_j !== null && p.best_feasible_hydrogen_j !== shown) {
        shown = p.best_feasible_hydrogen_j;
        postMessage(msg.bestTraces(o.bestTraces()));
      }
      await yieldToMessages();
    } while (!p.finished && !cancel);
    const best = o.best();
    postMessage(msg.done(best, cancel));
    // The DP bound: the least hydrogen any strategy could reach, and the gap to it.
    if (best) postMessage(msg.bound(o.bound()));
    o.free();
  } catch (err) {
    postMessage(msg.error(msg.messageOf(err)));
  }
}

onmessage = async (e) => {
  const m = e.data;
  if (m.type === msg.MSG.CANCEL) { cancel = true; return; }
  await ready;
  if (m.type === msg.MSG.STUDY) await runStudy(m);
  else if (m.type === msg.MSG.RUN) await runOptimiser(m);
};
