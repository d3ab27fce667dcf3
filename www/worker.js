// The optimiser's worker: its own wasm instance drives the GA's stepped API, posts
// progress after every generation, and yields so a cancel message can get in.
import init, { OptimizerHandle, StudyHandle, solveBound } from './pkg/mileage_studio.js';

const ready = init();
let wasm = null;
ready.then((w) => { wasm = w; });
let cancel = false;

onmessage = async (e) => {
  const m = e.data;
  if (m.type === 'cancel') { cancel = true; return; }
  if (m.type === 'study') {
    await ready;
    try {
      const st = new StudyHandle(m.name, m.design, m.trackName, m.trackText, JSON.stringify(m.settings ?? {}));
      const n = st.len();
      for (let k = 0; k < n; k++) {
        st.runNext();
        postMessage({ type: 'study-progress', done: k + 1, total: n });
        await new Promise((r) => setTimeout(r, 0));
      }
      postMessage({ type: 'study-done', table: st.table(), csv: st.csv() });
    } catch (err) { postMessage({ type: 'study-error', message: String(err.message ?? err) }); }
    return;
  }
  if (m.type !== 'run') return;
  await ready;
  cancel = false;
  try {
    const o = new OptimizerHandle(m.design, m.trackName, m.trackText, JSON.stringify(m.settings ?? {}));
    let p, shown = null;
    do {
      p = o.step(1);
      postMessage({ type: 'progress', progress: p, memory_bytes: wasm ? wasm.memory.buffer.byteLength : 0 });
      // The best strategy's traces, each time it improves, for the page to draw.
      if (p.best_feasible_hydrogen_j !== null && p.best_feasible_hydrogen_j !== shown) {
        shown = p.best_feasible_hydrogen_j;
        postMessage({ type: 'best-traces', traces: o.bestTraces() });
      }
      await new Promise((r) => setTimeout(r, 0));
    } while (!p.finished && !cancel);
    const best = o.best();
    postMessage({ type: 'done', best, cancelled: cancel });
    // The DP bound: the least hydrogen any strategy could reach, and the gap to it.
    if (best) {
      const bound = solveBound(m.design, m.trackName, m.trackText, best.result.energy_j.hydrogen);
      postMessage({ type: 'bound', bound });
    }
  } catch (err) {
    postMessage({ type: 'error', message: String(err.message ?? err) });
  }
};
