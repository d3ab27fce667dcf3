// The coordinating worker: drives the GA's stepped API and the studies, and shares the
// laps out over a pool of workers (pool.js, one wasm instance each): each generation's
// batch in contiguous pieces, a study's jobs (a point's bound, one seed's search) one at a
// time to whichever worker is free.
// Answers are put together in order, so the result is the same for any number of workers.
// The messages with the page are those of protocol.js.
import init, { OptimizerHandle, StudyHandle, warmUp } from './pkg/mileage_studio.js';
import * as msg from './protocol.js';

const ready = init();
let wasm = null;
ready.then((w) => { wasm = w; });
let cancel = false;
let stopStudy = null;

// The pool: `workers` pool.js workers, each answering calls by id.
let pool = [];
let nextId = 0;
// A pool.js worker answering calls by id.
function spawn() {
  const worker = new Worker(new URL('./pool.js', import.meta.url), { type: 'module' });
  const pending = new Map();
  worker.onmessage = (e) => {
    const p = pending.get(e.data.id);
    pending.delete(e.data.id);
    if (p) (e.data.error ? p.reject(new Error(e.data.error)) : p.resolve(e.data));
  };
  worker.onerror = (e) => { for (const p of pending.values()) p.reject(new Error(e.message)); pending.clear(); };
  const post = (m, transfer = []) => worker.postMessage(m, transfer);
  const call = (m, transfer = []) => new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    worker.postMessage({ ...m, id }, transfer);
  });
  return { worker, post, call, pending };
}
function poolOf(n) {
  n = Math.max(1, Math.min(16, n | 0 || 1));
  while (pool.length > n) pool.pop().worker.terminate();
  while (pool.length < n) pool.push(spawn());
  return pool;
}
// End a worker at once: its calls under way are refused.
function end(w) {
  w.worker.terminate();
  for (const p of w.pending.values()) p.reject(new Error('cancelled'));
  w.pending.clear();
}
// A worker stopped mid-call (a cancelled study point) is replaced on the next run.
function retire(w) {
  end(w);
  pool = pool.filter((x) => x !== w);
}

// A study: the core hands out its jobs (each point's bound first, then each seed's
// search from it) to whichever pool worker is free; a worker with nothing ready waits for
// the next answer (a search waits for its point's bound). The core puts the answers in
// point and seed order, so the table is the same for any number of workers.
async function runStudy(m) {
  cancel = false;
  try {
    const st = new StudyHandle(m.name, m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}), JSON.stringify(m.options ?? {}));
    const n = st.len();
    const workers = poolOf(m.workers);
    for (const w of workers) w.post({ type: 'study', name: m.name, design: m.design, track: m.track, settings: m.settings, options: m.options });
    const report = () => postMessage(msg.studyProgress(st.done(), n, st.progressText()));
    const stopped = new Promise((resolve) => { stopStudy = resolve; });
    const waiting = [];
    const wake = () => { while (waiting.length) waiting.pop()(); };
    const busy = new Set();
    const all = Promise.all(workers.map(async (w) => {
      while (!cancel && !st.finished()) {
        const job = st.nextJob();
        if (!job) {
          if (st.runningJobs() === 0) break;
          await new Promise((r) => waiting.push(r));
          continue;
        }
        busy.add(w); report();
        const r = await w.call({ type: 'job', job, start: job.kind === 'search' ? st.startOf(job.point) : '' });
        busy.delete(w);
        if (cancel) break;
        st.answer(job, r.start ?? undefined, r.genes ?? undefined, r.evaluations);
        report(); wake();
      }
      wake();
    }));
    const outcome = await Promise.race([all.then(() => 'done'), stopped.then(() => 'cancelled')]);
    stopStudy = null;
    if (outcome === 'cancelled') { for (const w of busy) retire(w); all.catch(() => {}); st.cancel(); wake(); }
    postMessage(msg.studyDone(st.table(), st.csv(), st.summary(), outcome === 'cancelled', st.robustness(), st.robustnessCsv()));
    st.free();
  } catch (err) { stopStudy = null; cancel = true; postMessage(msg.studyError(msg.messageOf(err))); }
}

async function runOptimiser(m) {
  cancel = false;
  try {
    const o = new OptimizerHandle(m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}));
    const workers = poolOf(m.workers);
    for (const w of workers) w.post({ type: 'ga', design: m.design, track: m.track, settings: m.settings });
    // The DP bound first, as the command line does: its policy seeds the search.
    if (m.seedFromBound !== false) {
      postMessage(msg.progress({ ...o.step(0), text: 'computing the bound (the DP estimate of the least any strategy could use) to start the search from…' }, 0, workers.length));
      o.seedFromBound();
    }
    const g = o.genesPerIndividual();
    let p = o.step(0), shown = null;
    while (!p.finished && !cancel) {
      const genes = o.ask();
      if (!genes) break;
      const n = genes.length / g;
      const k = Math.min(workers.length, n);
      const per = k ? Math.ceil(n / k) : 0;
      const parts = await Promise.all(workers.slice(0, k).map((w, j) => {
        const piece = genes.slice(j * per * g, Math.min(n, (j + 1) * per) * g);
        return w.call({ type: 'eval', genes: piece }, [piece.buffer]);
      }));
      const outcomes = new Float64Array(3 * n);
      parts.forEach((r, j) => outcomes.set(r.outcomes, 3 * j * per));
      p = o.tell(outcomes);
      postMessage(msg.progress(p, wasm ? wasm.memory.buffer.byteLength : 0, workers.length));
      // The best strategy's traces, each time it improves, for the page to draw.
      if (p.best_feasible_hydrogen_j !== null && p.best_feasible_hydrogen_j !== shown) {
        shown = p.best_feasible_hydrogen_j;
        postMessage(msg.bestTraces(o.bestTraces()));
      }
    }
    const best = o.best();
    postMessage(msg.done(best, cancel));
    // The DP bound: the least hydrogen any strategy could reach, and the gap to it
    // (solved now unless it was solved to start from, and then said so while it runs).
    if (best) {
      if (m.seedFromBound === false) postMessage(msg.bound({ pending: true }));
      postMessage(msg.bound(o.bound()));
    }
    o.free();
  } catch (err) {
    postMessage(msg.error(msg.messageOf(err)));
  }
}

// The warm-up (once): the pool started and every worker's code run through a small
// optimisation, so that the user's first run finds it compiled for speed.
let warmed = null;
function warmAll(n) {
  warmed ??= (async () => {
    const calls = poolOf(n).map((w) => w.call({ type: 'warm' }).catch(() => null));
    try { warmUp(); } catch { /* a warm-up that fails changes nothing the user sees */ }
    await Promise.all(calls);
  })();
  return warmed;
}

// One long call into the core on a worker of its own, kept per kind: planning the attempt
// (three searches, the first and last laps each judged on the whole attempt) and the
// robustness check (hundreds of attempts drawn). This worker and the page stay free, and
// the call can be stopped: a stopped worker is ended and a new one started next time. The
// driver plan's sheet with ahead or behind (nine re-plans) is made there too, from the
// studio's saved state.
const solo = new Map();
const stopSolo = new Map();
async function runSolo(kind, call, answered, failed, cancelled) {
  const w = solo.get(kind) ?? spawn();
  solo.set(kind, w);
  let wake;
  const stopped = new Promise((resolve) => { wake = resolve; });
  let wasStopped = false;
  // Stopping ends the worker at once, so that a call sent right after runs on a new one.
  const stop = () => {
    wasStopped = true;
    if (solo.get(kind) === w) solo.delete(kind);
    wake();
    end(w);
  };
  stopSolo.set(kind, stop);
  const answer = w.call(call).then((r) => ({ r }), (err) => ({ err }));
  const outcome = await Promise.race([answer, stopped]);
  if (stopSolo.get(kind) === stop) stopSolo.delete(kind);
  if (wasStopped) postMessage(cancelled());
  else if (outcome.err) {
    // A worker whose call failed may be left in any state: the next call gets a new one.
    if (solo.get(kind) === w) solo.delete(kind);
    end(w);
    postMessage(failed(msg.messageOf(outcome.err)));
  } else postMessage(answered(outcome.r));
}
const runPlan = (m) => runSolo('plan', { type: 'plan', design: m.design, track: m.track, settings: m.settings },
  (r) => msg.attemptPlanned(r.plan, m.design), msg.attemptPlanError, msg.attemptPlanCancelled);
const runPlanSheet = (m) => runSolo('sheet', { type: 'sheet', state: m.state },
  (r) => msg.planSheetDone(r.html, m.id), (e) => msg.planSheetError(e, m.id), msg.planSheetCancelled);
const runRobustPlan = (m) => runSolo('robustness', { type: 'robust-plan', design: m.design, track: m.track, settings: m.settings, form: m.form, hold: m.hold },
  (r) => msg.robustPlanned(r.plan, m.design), msg.robustnessError, msg.robustnessCancelled);
const runRobustness = (m) => runSolo('robustness', { type: 'robustness', design: m.design, track: m.track, form: m.form },
  (r) => msg.robustnessDone(r.view, m.design), msg.robustnessError, msg.robustnessCancelled);

onmessage = async (e) => {
  const m = e.data;
  if (m.type === msg.MSG.CANCEL) { cancel = true; stopStudy?.(); return; }
  if (m.type === msg.MSG.CANCEL_PLAN) { stopSolo.get('plan')?.(); return; }
  if (m.type === msg.MSG.CANCEL_ROBUSTNESS) { stopSolo.get('robustness')?.(); return; }
  if (m.type === msg.MSG.CANCEL_PLAN_SHEET) { stopSolo.get('sheet')?.(); return; }
  // The long single calls run on workers of their own and need nothing of this worker's
  // wasm: started at once, so that a cancel sent right after finds them.
  if (m.type === msg.MSG.PLAN_ATTEMPT) { await runPlan(m); return; }
  if (m.type === msg.MSG.ROBUSTNESS) { await runRobustness(m); return; }
  if (m.type === msg.MSG.ROBUST_PLAN) { await runRobustPlan(m); return; }
  if (m.type === msg.MSG.PLAN_SHEET) { await runPlanSheet(m); return; }
  await ready;
  if (m.type === msg.MSG.STUDY) await runStudy(m);
  else if (m.type === msg.MSG.RUN) await runOptimiser(m);
  else if (m.type === msg.MSG.WARM) { await warmAll(m.workers); postMessage(msg.warmed()); }
};
