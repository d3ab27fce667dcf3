// A pool worker: its own wasm instance simulates a share of a GA generation's laps
// (EvaluatorHandle), runs study jobs (StudyHandle.runJob: a point's bound, or one seed's
// search of it), plans the attempt (planAttempt) or draws the robustness check's attempts
// (robustnessCheck) or makes the driver plan's sheet with ahead or behind (Studio from the
// page's saved state), each of those on a worker kept for it, for the
// coordinating worker (worker.js), which puts the answers together in order.
import init, { EvaluatorHandle, StudyHandle, Studio, warmUp, planAttempt, robustnessCheck, robustPlan } from './pkg/mileage_studio.js';

const ready = init();
let evaluator = null, study = null, warm = null;

onmessage = async (e) => {
  const m = e.data;
  await ready;
  try {
    if (m.type === 'warm') {
      // A small optimisation, once, so that the first real one runs on code compiled
      // for speed (worker.js asks for it when the page has drawn).
      warm ??= warmUp();
      postMessage({ id: m.id });
    } else if (m.type === 'ga') {
      evaluator?.free();
      evaluator = new EvaluatorHandle(m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}));
    } else if (m.type === 'eval') {
      const outcomes = evaluator.evaluate(m.genes);
      postMessage({ id: m.id, outcomes }, [outcomes.buffer]);
    } else if (m.type === 'study') {
      study?.free();
      study = new StudyHandle(m.name, m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}), JSON.stringify(m.options ?? {}));
    } else if (m.type === 'plan') {
      postMessage({ id: m.id, plan: planAttempt(m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {})) });
    } else if (m.type === 'sheet') {
      // The driver plan's sheet with ahead or behind, for the page's saved state.
      const s = Studio.open('', m.state);
      try { postMessage({ id: m.id, html: s.driverPlanHtml(true) }); } finally { s.free(); }
    } else if (m.type === 'robust-plan') {
      postMessage({ id: m.id, plan: robustPlan(m.design, m.track.name, m.track.text, JSON.stringify(m.settings ?? {}), JSON.stringify(m.form ?? {}), m.hold ?? '') });
    } else if (m.type === 'robustness') {
      postMessage({ id: m.id, view: robustnessCheck(m.design, m.track.name, m.track.text, JSON.stringify(m.form ?? {})) });
    } else if (m.type === 'job') {
      const r = study.runJob(m.job, m.start ?? '');
      postMessage({ id: m.id, start: r.start ?? null, genes: r.genes ?? null, evaluations: r.evaluations ?? 0 }, r.genes ? [r.genes.buffer] : []);
    }
  } catch (err) {
    postMessage({ id: m.id, error: String(err?.message ?? err) });
  }
};
