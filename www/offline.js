// Offline use: registers the service worker (sw.js), which keeps this build's files so the
// studio opens with no network once it has been opened once. When a newer build's worker
// has installed and waits, the page offers it; on the user's word it takes over and the
// page reloads from the new build (the work is in local storage, so nothing is lost).
import { $ } from './state.js';

if ('serviceWorker' in navigator) {
  const sw = navigator.serviceWorker;
  let chosen = false;
  const offer = (w) => {
    if (!w || !sw.controller) return; // the first install takes the page itself
    $('update').hidden = false;
    $('update-use').onclick = () => { chosen = true; w.postMessage('skip-waiting'); };
  };
  sw.addEventListener('controllerchange', () => { if (chosen) location.reload(); });
  sw.register('sw.js', { updateViaCache: 'none' }).then((reg) => {
    offer(reg.waiting);
    reg.addEventListener('updatefound', () => {
      const w = reg.installing;
      w?.addEventListener('statechange', () => { if (w.state === 'installed') offer(w); });
    });
  }).catch((err) => console.warn(`offline use is not available: ${err.message}`));
}
