// Browser tests of the web app against a real autochaird: the simulated chair in a small test
// world (e2e_world.json, no people), a temporary data folder, a free loopback port, and
// Debian's Chromium driven by playwright-core. The tests run in order and share the server:
// each step builds on the one before, as a caregiver and a rider would. The last ones start a
// second chair in e2e_door_world.json (a door ahead, a person walking beyond it), watch the
// live view draw them, then kill that server under the rider page and bring it back.
//
// Environment: AUTOCHAIRD (the binary), E2E_OUT (screenshot folder, default build/e2e),
// AUTOCHAIR_SOURCE_DIR, AUTOCHAIR_SHARED_DATA_DIR (real maps; that step skips without them),
// CHROMIUM (default /usr/bin/chromium).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { request as httpRequest } from 'node:http';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { readPgm, readYaml, findDoubleWall } from './mapfile.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const source = process.env.AUTOCHAIR_SOURCE_DIR || resolve(here, '../..');
const bin = process.env.AUTOCHAIRD || join(source, 'build/bin/autochaird');
const out = process.env.E2E_OUT || join(source, 'build/e2e');
const shared = process.env.AUTOCHAIR_SHARED_DATA_DIR || resolve(source, '../shared/data');
const browserPath = process.env.CHROMIUM || '/usr/bin/chromium';
const DESKTOP = { width: 1280, height: 800 };
const TABLET = { width: 1024, height: 768 };
const KITCHEN = { x: 9.5, y: 3.0 };  // free floor in the test world's kitchen
const START = { x: 1.5, y: 3.0 };    // where the chair starts, in the living room

// Without Chromium or playwright-core (deploy/setup installs both) the suite skips, except in
// CI, where a missing browser is a failure.
let chromium;
let missing = existsSync(browserPath) ? '' : `no browser at ${browserPath}`;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  missing ||= 'playwright-core is not installed in tests/e2e (run deploy/setup)';
}
if (missing && process.env.CI) throw new Error(`browser tests cannot run: ${missing}`);

let server, base, work, browser, operatorToken, riderToken, viewerToken, flatLink;
const logs = [];
const running = new Set();  // every autochaird started, for after()

// Starts autochaird on `world` with its data in `dataDir` (a later start on the same folder and
// port is the same chair coming back); resolves with {proc, base, port, token} once it listens
// (token: printed at the first start only).
function launch(world, dataDir, port = 0) {
  return new Promise((resolvePromise, reject) => {
    const config = join(work, 'config.json');
    writeFileSync(config, JSON.stringify({ server: { web_dir: join(source, 'web') }, log: { level: 'warning' } }));
    const proc = spawn(bin, ['--config', config, '--port', String(port), '--data-dir', dataDir,
      '--world', world], { stdio: ['ignore', 'pipe', 'pipe'] });
    running.add(proc);
    let text = '';
    const timer = setTimeout(() => reject(new Error(`autochaird did not start:\n${text}`)), 20000);
    const onData = (chunk) => {
      text += chunk;
      logs.push(String(chunk));
      const listening = /open http:\/\/localhost:(\d+)/.exec(text);
      if (listening) {
        clearTimeout(timer);
        resolvePromise({ proc, port: +listening[1], base: `http://127.0.0.1:${listening[1]}`,
          token: /operator token[^\n]*\n\s*(\S+)/.exec(text)?.[1] });
      }
    };
    proc.stdout.on('data', onData);
    proc.stderr.on('data', onData);
    proc.on('exit', (code) => {
      running.delete(proc);
      reject(new Error(`autochaird exited with ${code}:\n${text}`));
    });
  });
}

// Stops a server (SIGKILL: the chair's computer losing power) and waits until it is gone.
function halt(proc, signal = 'SIGTERM') {
  if (!running.has(proc)) return Promise.resolve();
  return new Promise((res) => {
    proc.once('exit', () => res());
    proc.kill(signal);
  });
}

async function startServer() {
  const s = await launch(join(here, 'e2e_world.json'), join(work, 'data'));
  server = s.proc;
  base = s.base;
  operatorToken = s.token;
}

async function rest(method, path, token, body, at = base) {
  const res = await fetch(at + path, {
    method,
    headers: { Authorization: `Bearer ${token}`, ...(body ? { 'Content-Type': 'application/json' } : {}) },
    body: body ? JSON.stringify(body) : undefined,
  });
  const text = await res.text();
  return { status: res.status, body: text && res.headers.get('content-type')?.includes('json') ? JSON.parse(text) : text };
}

// A raw GET that keeps the path exactly as written (fetch would normalise "..").
function rawGet(path, headers = {}) {
  return new Promise((res, rej) => {
    const u = new URL(base);
    const req = httpRequest({ host: u.hostname, port: u.port, path, headers }, (r) => {
      let body = '';
      r.on('data', (c) => { body += c; });
      r.on('end', () => res({ status: r.statusCode, headers: r.headers, body }));
    });
    req.on('error', rej);
    req.end();
  });
}

const openPages = new Set();

// A test that, when it fails, leaves a screenshot of every page it had open (failed-*.png).
function e2e(name, fn) {
  test(name, { skip: missing || false }, async (t) => {
    try {
      await fn(t);
    } catch (e) {
      let i = 0;
      for (const p of openPages) {
        await p.screenshot({ path: join(out, `failed-${name.replace(/\W+/g, '-').slice(0, 40)}-${i++}.png`) }).catch(() => {});
      }
      throw e;
    } finally {
      for (const p of openPages) await p.context().close().catch(() => {});
      openPages.clear();
    }
  });
}

async function newPage(token, viewport = DESKTOP, { at = base, hasTouch = false } = {}) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1, hasTouch });
  const page = await context.newPage();
  openPages.add(page);
  page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
  page.setDefaultTimeout(15000);
  if (token) {
    await page.goto(`${at}/index.html`);
    await page.evaluate((t) => localStorage.setItem('autochair.token', t), token);
  }
  return page;
}

async function shot(page, name) {
  await page.screenshot({ path: join(out, `${name}.png`) });
}

async function status() {
  return (await rest('GET', '/api/v1/status', operatorToken)).body;
}

async function until(what, fn, timeoutMs = 30000, everyMs = 200) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    last = await fn();
    if (last) return last;
    await new Promise((r) => setTimeout(r, everyMs));
  }
  throw new Error(`timed out waiting for ${what}`);
}

// Drags the mouse between two world points of the editor's map.
async function dragOnEditor(page, from, to) {
  const a = await page.evaluate(([x, y]) => window.autochairEditor.clientOf(x, y), from);
  const b = await page.evaluate(([x, y]) => window.autochairEditor.clientOf(x, y), to);
  await page.mouse.move(...a);
  await page.mouse.down();
  await page.mouse.move(...b, { steps: 6 });
  await page.mouse.up();
}

before(async () => {
  if (missing) return;
  mkdirSync(out, { recursive: true });
  for (const f of readdirSync(out)) if (/^failed-.*\.png$/.test(f)) rmSync(join(out, f));  // a past run's
  work = mkdtempSync(join(tmpdir(), 'autochair-e2e-'));
  await startServer();
  browser = await chromium.launch({ executablePath: browserPath, args: ['--no-sandbox', '--disable-gpu'] });
  for (const [role, name] of [['rider', 'robin'], ['viewer', 'vic']]) {
    const r = await rest('POST', '/api/v1/accounts', operatorToken, { name, role });
    assert.equal(r.status, 201, JSON.stringify(r.body));
    if (role === 'rider') riderToken = r.body.token;
    else viewerToken = r.body.token;
  }
});

after(async () => {
  await browser?.close();
  for (const proc of running) await halt(proc);
  if (work) rmSync(work, { recursive: true, force: true });
  const errors = logs.filter((l) => l.startsWith('pageerror'));
  if (errors.length) console.log(errors.join('\n'));
});

e2e('the server serves the app: types, caching, no way out of web/', async () => {
  const index = await rawGet('/');
  assert.equal(index.status, 200);
  assert.match(index.headers['content-type'], /^text\/html/);
  assert.match(index.body, /autochair/);
  assert.equal(index.headers['cache-control'], 'no-cache');
  assert.equal(index.headers['x-content-type-options'], 'nosniff');
  const js = await rawGet('/js/api.js');
  assert.equal(js.status, 200);
  assert.match(js.headers['content-type'], /^text\/javascript/);
  assert.match((await rawGet('/css/app.css')).headers['content-type'], /^text\/css/);
  assert.equal((await rawGet('/js/api.js', { 'If-None-Match': js.headers.etag })).status, 304);
  for (const evil of ['/../CMakeLists.txt', '/js/../../CMakeLists.txt', '/%2e%2e/CMakeLists.txt',
    '/js/%2e%2e%2f%2e%2e%2fCMakeLists.txt', '/..%5c..%5cCMakeLists.txt', '/.git/config', '/index.html%00.js']) {
    const r = await rawGet(evil);
    assert.equal(r.status, 404, `${evil} answered ${r.status}`);
    assert.match(r.headers['content-type'], /application\/json/);
  }
  // The API keeps its routes and its JSON errors.
  assert.equal((await rawGet('/livez')).body, 'ok\n');
  assert.equal((await rawGet('/api/v1/status')).status, 401);
});

e2e('log in: a bad token is refused, the role is shown', async () => {
  const page = await newPage(null);
  await page.goto(`${base}/`);
  await page.fill('[data-testid=token-input]', 'ach_not_a_token');
  await page.click('[data-testid=login]');
  await page.waitForSelector('#login-error:not([hidden])');
  await page.fill('[data-testid=token-input]', operatorToken);
  await page.click('[data-testid=login]');
  await page.waitForSelector('[data-testid=signed-in]:not([hidden])');
  assert.equal(await page.textContent('#role'), 'operator');
  for (const p of ['rider', 'live', 'editor']) assert.ok(await page.isVisible(`[data-testid=go-${p}]`));
  await shot(page, 'login-signed-in-desktop');
  await page.context().close();
});

e2e("live view: save the chair's map as a new map", async () => {
  const live = await newPage(operatorToken);
  await live.goto(`${base}/live.html`);
  await live.waitForFunction(() => /localization/.test(document.querySelector('[data-testid=mode]').textContent));
  await live.fill('[data-testid=capture-name]', 'flat');
  await until('the map to arrive', async () => {
    await live.click('[data-testid=capture]');
    await live.waitForFunction(() => /Saved as map|No map|Not saved/.test(document.querySelector('[data-testid=capture-note]').textContent));
    const note = await live.textContent('[data-testid=capture-note]');
    assert.doesNotMatch(note, /Not saved/);
    return /Saved as map “flat”, version 1\./.test(note);
  }, 10000, 500);
  flatLink = await live.getAttribute('[data-testid=capture-note] a', 'href');
  assert.match(flatLink, /^editor\.html\?map=\d+&version=\d+$/);
  // Mapping mode is plainly not there yet.
  await live.click('[data-testid=mapping]');
  await live.waitForFunction(() => /not available yet/.test(document.querySelector('[data-testid=mapping-note]').textContent));
  await shot(live, 'live-desktop-operator');
  await live.context().close();
});

e2e('editor: import a real map, erase a double wall with the line tool, keep-out zone, undo/redo, save, approve, activate', async (t) => {
  const yaml = join(shared, 'maps/intel.yaml'), pgm = join(shared, 'maps/intel.pgm');
  if (!existsSync(yaml) || !existsSync(pgm)) {
    t.skip(`no real maps at ${join(shared, 'maps')} (the shared data folder is absent)`);
    return;
  }
  const image = readPgm(pgm);
  const meta = readYaml(yaml);
  const wall = findDoubleWall(image);
  assert.ok(wall, 'intel.pgm has a double wall to erase');
  // Image (u, v) -> world: x = ox + u * res, y = oy + (H - v) * res.
  const wx = (u) => meta.origin[0] + u * meta.resolution;
  const wy = (v) => meta.origin[1] + (image.height - v) * meta.resolution;
  const lineY = wy(wall.row + 1);  // the middle of the first wall's two rows

  const page = await newPage(operatorToken);
  await page.goto(`${base}/editor.html`);
  await page.fill('[data-testid=import-name]', 'intel lab');
  await page.setInputFiles('[data-testid=import-yaml]', yaml);
  await page.setInputFiles('[data-testid=import-image]', pgm);
  await page.click('[data-testid=import]');
  await page.waitForFunction(() => /Imported/.test(document.querySelector('[data-testid=import-status]').textContent));
  await page.waitForFunction(() => /Showing intel lab v1/.test(document.querySelector('[data-testid=status]').textContent));
  assert.match(await page.textContent('[data-testid=locked]'), /814 × 761 cells · 0.05 m\/cell · origin \(-20.8885, -24.2392\)/);
  await shot(page, 'editor-imported-desktop');

  // Zoom onto the double wall, then erase its first wall with a free line 3 cells wide.
  await page.evaluate(([x, y]) => window.autochairEditor.focus(x, y, 12), [wx((wall.c0 + wall.c1) / 2), lineY]);
  await page.click('[data-testid=layer-cells]');
  await page.click('[data-testid=tool-line]');
  await page.click('[data-testid=value-free]');
  await page.selectOption('[data-testid=line-width]', '0.1');
  await dragOnEditor(page, [wx(wall.c0), lineY], [wx(wall.c1 + 1), lineY]);
  await shot(page, 'editor-double-wall-erased-desktop');

  // A keep-out zone beside it.
  await page.click('[data-testid=layer-zones]');
  await page.click('[data-testid=tool-rectangle]');
  await page.selectOption('[data-testid=zone-kind]', 'keep_out');
  await page.fill('[data-testid=zone-name]', 'stairs');
  await dragOnEditor(page, [wx(wall.c0), wy(wall.row - 14)], [wx(wall.c0 + 12), wy(wall.row - 4)]);
  await page.waitForSelector('[data-testid="zone-stairs"]');

  // Undo both, see them struck through, redo both.
  const items = () => page.$$eval('[data-testid=history] li', (l) => l.map((li) => [li.textContent, li.className]));
  assert.deepEqual((await items()).map((i) => i[1]), ['', '']);
  await page.click('[data-testid=undo]');
  await page.click('[data-testid=undo]');
  assert.deepEqual((await items()).map((i) => i[1]), ['undone', 'undone']);
  await page.waitForSelector('[data-testid="zone-stairs"]', { state: 'detached' });
  await page.click('[data-testid=redo]');
  await page.keyboard.press('Control+Shift+Z');
  assert.deepEqual((await items()).map((i) => i[1]), ['', '']);
  assert.match((await items())[0][0], /line free/);

  await page.fill('[data-testid=note]', 'erased the double wall by the lab; stairs are keep-out');
  await page.click('[data-testid=save]');
  await page.waitForFunction(() => /Saved as v2/.test(document.querySelector('[data-testid=status]').textContent));
  await page.click('[data-testid=approve]');
  await page.waitForFunction(() => /approved/.test(document.querySelector('[data-testid=status]').textContent));
  await page.click('[data-testid=activate]');
  await page.waitForFunction(() => /now the map the chair drives on/.test(document.querySelector('[data-testid=status]').textContent));
  await page.check('[data-testid=compare]');
  await shot(page, 'editor-saved-compare-desktop');
  await page.context().close();

  // The stored version: the first wall is gone, its twin is still there, the zone is stored.
  const maps = (await rest('GET', '/api/v1/maps', operatorToken)).body;
  const map = maps.find((m) => m.name === 'intel lab');
  const versions = (await rest('GET', `/api/v1/maps/${map.id}/versions`, operatorToken)).body;
  assert.equal(versions.length, 2);
  const v2 = versions[1];
  assert.equal(v2.parent, versions[0].id);
  assert.ok(v2.approved_utc);
  assert.equal((await rest('GET', '/api/v1/maps/active', operatorToken)).body.id, v2.id);
  const res = await fetch(`${base}/api/v1/maps/${map.id}/versions/${v2.id}/export/map.pgm`, { headers: { Authorization: `Bearer ${operatorToken}` } });
  const saved = Buffer.from(await res.arrayBuffer());
  const path = join(work, 'v2.pgm');
  writeFileSync(path, saved);
  const after2 = readPgm(path);
  const at = (img, c, r) => img.pixels[r * img.width + c];
  for (let c = wall.c0; c <= wall.c1; c++) {
    for (const r of [wall.row, wall.row + 1]) assert.notEqual(at(after2, c, r), 0, `cell ${c},${r} still a wall`);
  }
  let twin = 0;
  for (let c = wall.c0; c <= wall.c1; c++) twin += at(after2, c, wall.twinRow) === 0 || at(after2, c, wall.twinRow + 1) === 0;
  assert.equal(twin, wall.c1 - wall.c0 + 1, 'the other wall of the pair is kept');
  const zones = (await rest('GET', `/api/v1/maps/${map.id}/zones`, operatorToken)).body;
  assert.deepEqual(zones.map((z) => [z.name, z.kind]), [['stairs', 'keep_out']]);
});

e2e("editor: on the chair's map add Kitchen with a heading, undo/redo, save, approve, activate", async () => {
  const live = await newPage(operatorToken);
  await live.goto(`${base}/${flatLink}`);

  // The editor opens the saved map. Add Kitchen: press on it, drag north for its heading.
  await live.waitForFunction(() => window.autochairEditor?.ready);
  await live.waitForFunction(() => /Showing flat v1/.test(document.querySelector('[data-testid=status]').textContent));
  await live.click('[data-testid=layer-places]');
  await live.click('[data-testid=tool-place]');
  await dragOnEditor(live, [KITCHEN.x, KITCHEN.y], [KITCHEN.x, KITCHEN.y + 1.0]);
  await live.waitForSelector('[data-testid=place-dialog][open]');
  assert.equal(await live.inputValue('[data-testid=place-heading]'), '90');
  await live.fill('[data-testid=place-name]', 'Kitchen');
  await live.click('[data-testid=place-ok]');
  await live.waitForSelector('[data-testid="place-Kitchen"]');
  await live.click('[data-testid=undo]');
  await live.waitForSelector('[data-testid="place-Kitchen"]', { state: 'detached' });
  await live.click('[data-testid=redo]');
  await live.waitForSelector('[data-testid="place-Kitchen"]');
  assert.match(await live.textContent('[data-testid="place-Kitchen"]'), /Kitchen · 9.5\d, 3.0\d · 90°/);
  await live.click('[data-testid=save]');
  await live.waitForFunction(() => /Saved places and zones/.test(document.querySelector('[data-testid=status]').textContent));
  await live.click('[data-testid=approve]');
  await live.waitForFunction(() => /approved/.test(document.querySelector('[data-testid=status]').textContent));
  await live.click('[data-testid=activate]');
  await live.waitForFunction(() => /now the map the chair drives on/.test(document.querySelector('[data-testid=status]').textContent));
  await shot(live, 'editor-kitchen-desktop');
  await live.context().close();

  const active = (await rest('GET', '/api/v1/maps/active', operatorToken)).body;
  const places = (await rest('GET', `/api/v1/maps/${active.map}/destinations`, operatorToken)).body;
  assert.equal(places.length, 1);
  assert.equal(places[0].name, 'Kitchen');
  assert.ok(Math.abs(places[0].pose.yaw - Math.PI / 2) < 0.01);
});

e2e('rider: single-switch access, Tab steps through the big buttons and Enter presses', async () => {
  const rider = await newPage(riderToken, TABLET);
  await rider.goto(`${base}/rider.html`);
  await rider.waitForSelector('[data-testid="place-Kitchen"]');
  const seen = [];
  for (let i = 0; i < 12 && seen.at(-1) !== 'place-Kitchen'; i++) {
    await rider.keyboard.press('Tab');
    seen.push(await rider.evaluate(() => document.activeElement?.dataset.testid || document.activeElement?.tagName));
  }
  assert.equal(seen[0], 'stop', `STOP comes first: ${seen}`);
  assert.equal(seen.at(-1), 'place-Kitchen', `Tab reaches Kitchen: ${seen}`);
  await rider.keyboard.press('Enter');
  await rider.waitForSelector('[data-testid=confirm]');
  assert.equal(await rider.evaluate(() => document.activeElement.dataset.testid), 'confirm-yes');
  await rider.keyboard.press('Tab');
  await rider.keyboard.press('Enter');  // "Cancel": no trip
  await rider.waitForSelector('[data-testid=confirm]', { state: 'detached' });
  assert.equal((await status()).mission, 'idle');
});

e2e('rider: tap Kitchen and watch the chair arrive in the live view', async () => {
  const rider = await newPage(riderToken, TABLET);
  await rider.goto(`${base}/rider.html`);
  await rider.click('[data-testid="place-Kitchen"]');
  await rider.click('[data-testid=confirm-yes]');
  const live = await newPage(operatorToken, DESKTOP);
  await live.goto(`${base}/live.html`);
  await rider.waitForFunction(() => /Going to Kitchen|Finding the way to Kitchen/.test(document.querySelector('[data-testid=mission-state]').textContent));
  await until('the chair to move off', async () => (await status()).pose.x > START.x + 1.5, 20000);
  await shot(rider, 'rider-driving-tablet');
  await shot(live, 'live-driving-desktop');
  await live.waitForFunction(() => /^arrived/.test(document.querySelector('[data-testid=mission]').textContent), null, { timeout: 60000 });
  const s = await status();
  assert.ok(Math.hypot(s.pose.x - KITCHEN.x, s.pose.y - KITCHEN.y) < 0.4, JSON.stringify(s.pose));
  await rider.waitForFunction(() => /Arrived at Kitchen/.test(document.querySelector('[data-testid=mission-state]').textContent));
  await shot(rider, 'rider-arrived-tablet');
  await shot(live, 'live-arrived-desktop');
  await rider.context().close();
  await live.context().close();
});

e2e('rider: tap on the map to go back, press STOP mid-way, the chair stops; resume', async () => {
  const rider = await newPage(riderToken, TABLET);
  await rider.goto(`${base}/rider.html`);
  await rider.waitForFunction(() => window.autochairRider.ready);
  const [cx, cy] = await rider.evaluate(([x, y]) => window.autochairRider.clientOf(x, y), [START.x, START.y]);
  await rider.mouse.click(cx, cy);
  await rider.click('[data-testid=confirm-yes]');
  await rider.waitForFunction(() => /Going to|Finding the way/.test(document.querySelector('[data-testid=mission-state]').textContent));
  await until('the chair to be mid-way', async () => {
    const s = await status();
    return s.mission === 'driving' && s.pose.x < KITCHEN.x - 1.5;
  }, 30000, 100);
  await rider.click('[data-testid=stop]');
  await rider.waitForSelector('[data-testid=estop-banner]:not([hidden])');
  // Stopped: the pose holds still, well short of the goal.
  const stopped = await until('the chair to stand still', async () => {
    const a = (await status()).pose;
    await new Promise((r) => setTimeout(r, 700));
    const b = await status();
    return Math.hypot(a.x - b.pose.x, a.y - b.pose.y) < 0.01 ? b : null;
  }, 10000, 0);
  assert.equal(stopped.estop.latched, true);
  assert.equal(stopped.mission, 'stopped');
  assert.ok(stopped.pose.x > START.x + 1.0, `stopped mid-way, at x = ${stopped.pose.x}`);
  await rider.waitForFunction(() => /Stopped/.test(document.querySelector('[data-testid=mission-state]').textContent));
  await shot(rider, 'rider-stopped-tablet');
  await rider.click('[data-testid=resume]');
  await rider.waitForSelector('[data-testid=estop-banner]', { state: 'hidden' });
  await rider.context().close();
});

e2e('editor tools: brush, polygon, slow zone, drag a place; all undone, nothing saved', async () => {
  const page = await newPage(operatorToken);
  await page.goto(`${base}/${flatLink}`);
  await page.waitForFunction(() => /Showing flat v1/.test(document.querySelector('[data-testid=status]').textContent));
  await page.click('[data-testid=layer-cells]');
  await page.click('[data-testid=tool-brush]');
  await page.click('[data-testid=value-occupied]');
  await dragOnEditor(page, [3.0, 1.0], [4.0, 1.5]);
  await page.click('[data-testid=tool-polygon]');
  for (const p of [[2, 4], [3, 4], [3, 5]]) {
    const [x, y] = await page.evaluate(([px, py]) => window.autochairEditor.clientOf(px, py), p);
    await page.mouse.click(x, y);
  }
  await page.keyboard.press('Enter');
  await page.click('[data-testid=layer-zones]');
  await page.selectOption('[data-testid=zone-kind]', 'slow');
  await page.fill('[data-testid=zone-speed]', '0.3');
  await page.click('[data-testid=tool-rectangle]');
  await dragOnEditor(page, [7, 1], [8, 2]);
  await page.waitForSelector('[data-testid="zone-slow 1"]');
  assert.match(await page.textContent('[data-testid="zone-slow 1"]'), /0.3 m\/s/);
  await page.click('[data-testid=layer-places]');
  await page.click('[data-testid=tool-move]');
  await dragOnEditor(page, [KITCHEN.x, KITCHEN.y], [KITCHEN.x + 0.5, KITCHEN.y - 0.5]);
  await page.waitForFunction(() => /Kitchen · 10.0\d, 2.5\d/.test(document.querySelector('[data-testid="place-Kitchen"]').textContent));
  const labels = await page.$$eval('[data-testid=history] li', (l) => l.map((li) => li.textContent));
  assert.equal(labels.length, 4, labels.join(' | '));
  assert.match(labels[0], /^brush occupied \(\d+ cells\)$/);
  assert.match(labels[1], /^polygon occupied, 3 corners$/);
  assert.match(labels[2], /^zone slow 1$/);
  assert.match(labels[3], /^move Kitchen$/);
  for (let i = 0; i < 4; i++) await page.keyboard.press('Control+Z');
  assert.deepEqual(await page.$$eval('[data-testid=history] li.undone', (l) => l.length), 4);
  assert.match(await page.textContent('[data-testid="place-Kitchen"]'), /Kitchen · 9.5\d, 3.0\d/);
  assert.ok(await page.isDisabled('[data-testid=save]'));
});

e2e('live view: the joystick drives the chair while held and stops it when let go', async () => {
  const live = await newPage(operatorToken);
  await live.goto(`${base}/live.html`);
  await live.locator('[data-testid=joystick]').scrollIntoViewIfNeeded();
  const box = await live.locator('[data-testid=joystick]').boundingBox();
  const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
  const before = (await status()).pose;
  await live.mouse.move(cx, cy);
  await live.mouse.down();
  await live.mouse.move(cx, cy - box.height * 0.4, { steps: 3 });  // forward, slowly
  await until('the chair to drive by hand', async () => (await status()).teleop, 5000, 100);
  await new Promise((r) => setTimeout(r, 800));
  await live.mouse.up();
  const still = await until('the chair to stop after release', async () => {
    const a = (await status()).pose;
    await new Promise((r) => setTimeout(r, 500));
    const b = await status();
    return !b.teleop && Math.hypot(a.x - b.pose.x, a.y - b.pose.y) < 0.01 ? b : null;
  }, 5000, 0);
  assert.equal(still.estop.latched, false);
  const moved = Math.hypot(still.pose.x - before.x, still.pose.y - before.y);
  assert.ok(moved > 0.05, `the joystick moved the chair ${moved} m`);
});

e2e('the viewer role cannot edit (and sees that plainly)', async () => {
  const page = await newPage(viewerToken);
  await page.goto(`${base}/editor.html`);
  await page.waitForFunction(() => window.autochairEditor.ready);
  assert.equal(await page.textContent('[data-testid=role]'), 'viewer');
  assert.ok(await page.isVisible('[data-testid=readonly]'));
  for (const id of ['save', 'approve', 'activate', 'import', 'undo', 'tool-line']) {
    assert.equal(await page.isVisible(`[data-testid=${id}]`), false, `${id} is shown to a viewer`);
  }
  // Dragging on the map pans; nothing is painted, nothing enters the history.
  const box = await page.locator('[data-testid=editor-canvas]').boundingBox();
  await page.mouse.move(box.x + 100, box.y + 100);
  await page.mouse.down();
  await page.mouse.move(box.x + 300, box.y + 200, { steps: 4 });
  await page.mouse.up();
  assert.equal(await page.$$eval('[data-testid=history] li', (l) => l.length), 1);  // "no changes yet"
  await shot(page, 'editor-viewer-desktop');
  // The server refuses too, whatever the page shows.
  const code = await page.evaluate(async () => {
    const r = await fetch('/api/v1/maps/1/destinations', { method: 'POST', headers: { Authorization: `Bearer ${localStorage.getItem('autochair.token')}`, 'Content-Type': 'application/json' }, body: '{"name":"x","pose":{"x":0,"y":0}}' });
    return r.status;
  });
  assert.equal(code, 403);
  await page.goto(`${base}/rider.html`);
  await page.waitForSelector('[data-testid="place-Kitchen"]');
  assert.ok(await page.isDisabled('[data-testid="place-Kitchen"]'));
  assert.ok(await page.isVisible('[data-testid=stop]'), 'STOP is there for every role');
  await page.context().close();
});

e2e('editor on a touch tablet: pinch zooms, two fingers pan, neither ever paints', async () => {
  const page = await newPage(operatorToken, TABLET, { hasTouch: true });
  await page.goto(`${base}/${flatLink}`);
  await page.waitForFunction(() => /Showing flat v1/.test(document.querySelector('[data-testid=status]').textContent));
  // Buttons by mouse: a synthetic tap sent within Chromium's gesture window right after a
  // multi-finger gesture is swallowed (a person's finger takes longer to get there).
  await page.click('[data-testid=layer-cells]');
  await page.click('[data-testid=tool-brush]');
  await page.click('[data-testid=value-occupied]');
  const cdp = await page.context().newCDPSession(page);
  // Chromium's own touch input. touchStart/touchMove list the fingers down, [x, y, id] (id
  // defaults to the index); touchEnd lists the fingers that lift ([]: all of them).
  const touch = (type, fingers) => cdp.send('Input.dispatchTouchEvent',
    { type, touchPoints: fingers.map(([x, y, id], i) => ({ x, y, id: id ?? i })) });
  const box = await page.locator('[data-testid=editor-canvas]').boundingBox();
  const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
  const viewOf = () => page.evaluate(() => window.autochairEditor.view);
  const untouched = async (what) => {
    assert.equal(await page.evaluate(() => window.autochairEditor.painted), 0, `${what} painted cells`);
    assert.equal(await page.evaluate(() => window.autochairEditor.drafting), false, `${what} left a stroke open`);
    assert.deepEqual(await page.$$eval('[data-testid=history] li', (l) => l.map((li) => li.textContent)), ['no changes yet'], what);
  };

  // Pinch out with the brush selected. The first finger lands a moment early and moves, as
  // fingers do: the brush starts a stroke, and the second finger cancels it.
  const before = await viewOf();
  await touch('touchStart', [[cx - 30, cy]]);
  await touch('touchMove', [[cx - 36, cy + 2]]);
  assert.equal(await page.evaluate(() => window.autochairEditor.drafting), true, 'the first finger began a stroke');
  await touch('touchStart', [[cx - 36, cy + 2], [cx + 30, cy]]);
  for (let i = 1; i <= 8; i++) await touch('touchMove', [[cx - 36 - 12 * i, cy + 2], [cx + 30 + 12 * i, cy]]);
  await touch('touchEnd', [[cx + 126, cy, 1]]);  // one finger lifts first, the other moves on
  await touch('touchMove', [[cx - 150, cy + 20, 0]]);
  await touch('touchEnd', []);
  const zoomed = await viewOf();
  assert.ok(zoomed.scale > before.scale * 2, `pinch zoomed ${before.scale} -> ${zoomed.scale}`);
  await untouched('the pinch');

  // Two fingers moving together pan the map and keep the zoom.
  await touch('touchStart', [[cx - 50, cy], [cx + 50, cy]]);
  for (let i = 1; i <= 6; i++) await touch('touchMove', [[cx - 50 + 20 * i, cy + 10 * i], [cx + 50 + 20 * i, cy + 10 * i]]);
  await touch('touchEnd', []);
  const panned = await viewOf();
  assert.ok(Math.abs(panned.tx - zoomed.tx - 120) < 2 && Math.abs(panned.ty - zoomed.ty - 60) < 2,
    `two-finger pan moved by ${panned.tx - zoomed.tx}, ${panned.ty - zoomed.ty}`);
  assert.ok(Math.abs(panned.scale / zoomed.scale - 1) < 0.01, 'a pan keeps the zoom');
  await untouched('the two-finger pan');

  // One finger pans with the pan tool ...
  await page.click('[data-testid=tool-pan]');
  await touch('touchStart', [[cx, cy]]);
  for (let i = 1; i <= 4; i++) await touch('touchMove', [[cx - 25 * i, cy]]);
  await touch('touchEnd', []);
  const dragged = await viewOf();
  assert.ok(Math.abs(dragged.tx - panned.tx + 100) < 2, `one finger pans with the pan tool: ${JSON.stringify([panned, dragged])}`);
  await untouched('the one-finger pan');
  await shot(page, 'editor-touch-zoomed-tablet');

  // ... and paints with the brush: touch works for drawing too (then undone).
  await page.click('[data-testid=tool-brush]');
  await touch('touchStart', [[cx, cy]]);
  for (let i = 1; i <= 4; i++) await touch('touchMove', [[cx + 10 * i, cy + 5 * i]]);
  await touch('touchEnd', []);
  assert.ok(await page.evaluate(() => window.autochairEditor.painted) > 0, 'one finger paints with the brush');
  assert.match(await page.textContent('[data-testid=history] li'), /^brush occupied/);
  await page.click('[data-testid=undo]');
  assert.equal(await page.evaluate(() => window.autochairEditor.painted), 0);
});

e2e('screenshots of every page, desktop 1280x800 and tablet 1024x768', async () => {
  for (const [size, viewport] of [['desktop', DESKTOP], ['tablet', TABLET]]) {
    const login = await newPage(null, viewport);
    await login.goto(`${base}/`);
    await shot(login, `login-${size}`);
    await login.context().close();
    for (const [name, token] of [['rider', riderToken], ['live', operatorToken], ['editor', operatorToken]]) {
      const page = await newPage(token, viewport);
      await page.goto(`${base}/${name}.html`);
      if (name === 'editor') await page.waitForFunction(() => window.autochairEditor.ready);
      else await page.waitForFunction(() => document.querySelector('canvas').width > 1);
      await page.waitForTimeout(1200);  // live data and map tiles
      await shot(page, `${name}-${size}`);
      await page.context().close();
    }
  }
});

// The second chair: a door ahead and a person walking beyond it.
let doorChair;
const DOOR_WORLD = join(here, 'e2e_door_world.json');

e2e('live view: the person walking and the door ahead are drawn, the door with its width', async () => {
  await halt(server);  // the first chair is done: its simulator's CPU goes to this one
  doorChair = await launch(DOOR_WORLD, join(work, 'door-data'));
  const at = doorChair.base;
  const live = await newPage(doorChair.token, DESKTOP, { at });
  // What the WebSocket brings: the tracked people and the door.
  const seen = { moving: 0, door: null };
  live.on('websocket', (ws) => ws.on('framereceived', (f) => {
    if (typeof f.payload !== 'string') return;
    const m = JSON.parse(f.payload);
    if (m.topic === 'obstacles') seen.moving = Math.max(seen.moving, m.msg.moving.length);
    if (m.topic === 'door' && m.msg.door) seen.door = m.msg.door;
  }));
  await live.goto(`${at}/live.html`);
  // The person is tracked and drawn before the chair moves.
  await live.waitForFunction(() => window.autochairLive.drawn.people.length > 0, null, { timeout: 20000 });
  assert.ok(seen.moving >= 1);
  assert.match(await live.textContent('[data-testid=people]'), /^1 walking \(fastest \d\.\d m\/s\)$/);
  const r = await rest('POST', '/api/v1/door/traverse', doorChair.token, undefined, at);
  assert.equal(r.status, 202, JSON.stringify(r.body));
  await live.waitForFunction(() => window.autochairLive.drawn.door && window.autochairLive.drawn.people.length > 0,
    null, { timeout: 20000 });
  await shot(live, 'live-obstacles-desktop');
  // The door in the frames: its posts 0.90 m apart at x = 4.5; on the page, that width.
  assert.ok(seen.door, 'a door frame arrived');
  assert.ok(Math.abs(seen.door.width_m - 0.9) < 0.05, `door width ${seen.door.width_m}`);
  for (const post of [seen.door.left, seen.door.right]) assert.ok(Math.abs(post[0] - 4.5) < 0.15, `door post ${post}`);
  const drawn = await live.evaluate(() => window.autochairLive.drawn);
  assert.match(drawn.door.label, /^door 0\.(8[5-9]|9[0-5]) m$/);
  assert.match(await live.textContent('[data-testid=door]'), /^door \w+, 0\.\d\d m wide$/);
  const person = drawn.people[0];
  assert.ok(person.speed > 0.3 && person.speed < 1.2, `person speed ${person.speed}`);
  // The canvas itself: the door's colour between the posts, the person's yellow inside the
  // disc (on the side away from the velocity arrow).
  const pixel = (x, y) => live.evaluate(([px, py]) => [...document.querySelector('[data-testid=live-map]')
    .getContext('2d').getImageData(Math.round(px), Math.round(py), 1, 1).data], [x, y]);
  const d = await live.evaluate(() => window.autochairLive.drawn.door);
  const [dr, dg, db] = await pixel(d.x, d.y);
  assert.ok(dr < 60 && dg > 120 && db > 110, `door pixel ${[dr, dg, db]}`);
  const p = await live.evaluate(() => window.autochairLive.drawn.people[0]);
  const len = Math.hypot(p.ax - p.x, p.ay - p.y) || 1;
  const [pr, pg, pb] = await pixel(p.x - ((p.ax - p.x) / len) * p.r * 0.5, p.y - ((p.ay - p.y) / len) * p.r * 0.5);
  assert.ok(pr > 180 && pg > 130 && pb < 100, `person pixel ${[pr, pg, pb]}`);
});

e2e('rider: when the chair goes away the page says so loudly, and STOP keeps trying until it is back', async () => {
  const at = doorChair.base;
  const rider = await newPage(doorChair.token, TABLET, { at });
  let stopTries = 0;
  rider.on('request', (req) => { if (req.url().endsWith('/api/v1/stop')) stopTries++; });
  await rider.goto(`${at}/rider.html`);
  await rider.waitForFunction(() => window.autochairRider.ready);
  assert.equal(await rider.isVisible('[data-testid=connection-lost]'), false);
  await halt(doorChair.proc, 'SIGKILL');  // the chair's computer loses power

  await rider.waitForSelector('[data-testid=connection-lost]:not([hidden])', { timeout: 8000 });
  const banner = await rider.$eval('[data-testid=connection-lost]', (b) => {
    const s = getComputedStyle(b);
    return { role: b.getAttribute('role'), text: b.textContent.trim(), size: parseFloat(s.fontSize), background: s.backgroundColor, top: b.getBoundingClientRect().top };
  });
  assert.equal(banner.role, 'alert');
  assert.match(banner.text, /Connection lost/);
  assert.ok(banner.size >= 20 && banner.top < 120, `banner ${JSON.stringify(banner)}`);
  assert.match(banner.background, /^rgb\((1[5-9]\d|2\d\d), \d{1,2}, \d{1,2}\)$/, 'the banner is red');
  assert.ok(await rider.isVisible('[data-testid=stop]'), 'STOP stays on screen');
  await rider.click('[data-testid=stop]');
  await until('STOP to be tried again and again', async () => stopTries >= 3, 10000, 100);
  assert.match(await rider.textContent('#toast'), /STOP did not reach the chair \(try \d+\); still trying/);
  await shot(rider, 'rider-connection-lost-tablet');

  // The chair comes back on the same port: the STOP that kept trying gets through, and the
  // banner goes.
  doorChair = await launch(DOOR_WORLD, join(work, 'door-data'), doorChair.port);
  const token = await rider.evaluate(() => localStorage.getItem('autochair.token'));
  await until('the STOP to reach the chair', async () => (await rest('GET', '/api/v1/status', token, undefined, at)).body.estop?.latched, 15000);
  assert.match((await rest('GET', '/api/v1/status', token, undefined, at)).body.estop.reason, /STOP pressed on the tablet/);
  await rider.waitForSelector('[data-testid=connection-lost]', { state: 'hidden', timeout: 15000 });
  await rider.waitForFunction(() => /STOP: the chair is stopping/.test(document.querySelector('#toast')?.textContent));
  await rider.waitForSelector('[data-testid=estop-banner]:not([hidden])');
});

e2e('no page threw a script error', async () => {
  assert.deepEqual(logs.filter((l) => l.startsWith('pageerror')), []);
});
