// Mileage Studio's service worker: keeps the page, its modules, style, icons and the wasm
// package (the worker's script and all it imports included) in one cache, so the studio
// opens and works with no network once it has been opened once.
//
// Versioning: scripts/web-version (run by scripts/build-web) writes pkg/precache.js with
// the list of served files and BUILD, a content hash of all of them and of this script.
// The cache is named after BUILD. The browser compares this script and the scripts it
// imports byte for byte on every visit (the page registers with updateViaCache 'none'),
// so a new build installs a new worker, which fills a new cache from the network; it
// waits until the page's "Use the new version" button (or every tab closing) lets it
// take over, then deletes every older cache of the studio on activate. A page is thus
// always served from one build's files, never a mix.
//
// Same idea as egui's eframe template (a cache-first worker over the page and its wasm),
// with the cache versioned by a build hash instead of a name bumped by hand.
importScripts('pkg/precache.js'); // defines self.BUILD and self.PRECACHE

const PREFIX = 'mileage-studio-';
const CACHE = PREFIX + self.BUILD;

self.addEventListener('install', (e) => {
  // `reload`: bypass the HTTP cache, so the new cache holds the new build's files.
  e.waitUntil(caches.open(CACHE).then((c) => c.addAll(self.PRECACHE.map((u) => new Request(u, { cache: 'reload' })))));
});

self.addEventListener('activate', (e) => {
  e.waitUntil((async () => {
    for (const k of await caches.keys()) if (k.startsWith(PREFIX) && k !== CACHE) await caches.delete(k);
    // The first install takes the open page at once (it was loaded from the same build).
    await self.clients.claim();
  })());
});

// The page asks a waiting worker to take over (the user chose to use the new version).
self.addEventListener('message', (e) => { if (e.data === 'skip-waiting') self.skipWaiting(); });

// Cache first over this build's files; anything else of this origin from the network
// (kept too, so it is there offline next time); the page itself for a navigation to an
// address not kept (`./?…`; the share link is in the fragment, which requests never carry).
self.addEventListener('fetch', (e) => {
  const req = e.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  e.respondWith((async () => {
    const cache = await caches.open(CACHE);
    const hit = (await cache.match(req)) ?? (req.mode === 'navigate' ? await cache.match('./') : undefined);
    if (hit) return hit;
    const res = await fetch(req);
    if (res.ok && res.type === 'basic') await cache.put(req, res.clone());
    return res;
  })());
});
