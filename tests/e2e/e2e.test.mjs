// Browser tests of the web app against a real autochaird: the simulated chair in a small test
// world (e2e_world.json, no people), a temporary data folder, a free loopback port, and
// Debian's Chromium driven by playwright-core. The tests run in order and share the server:
// each step builds on the one before, as a caregiver and a rider would.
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

function startServer() {
  return new Promise((resolvePromise, reject) => {
    const config = join(work, 'config.json');
    writeFileSync(config, JSON.stringify({ server: { web_dir: join(source, 'web') }, log: { level: 'warning' } }));
    server = spawn(bin, ['--config', config, '--port', '0', '--data-dir', join(work, 'data'),
      '--world', join(here, 'e2e_world.json')], { stdio: ['ignore', 'pipe', 'pipe'] });
    let text = '';
    const timer = setTimeout(() => reject(new Error(`autochaird did not start:\n${text}`)), 20000);
    const onData = (chunk) => {
      text += chunk;
      logs.push(String(chunk));
      const token = /operator token[^\n]*\n\s*(\S+)/.exec(text);
      const port = /open http:\/\/localhost:(\d+)/.exec(text);
      if (token && port) {
        clearTimeout(timer);
        operatorToken = token[1];
        base = `http://127.0.0.1:${port[1]}`;
        resolvePromise();
      }
    };
    server.stdout.on('data', onData);
    server.stderr.on('data', onData);
    server.on('exit', (code) => reject(new Error(`autochaird exited with ${code}:\n${text}`)));
  });
}

async function rest(method, path, token, body) {
  const res = await fetch(base + path, {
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

async function newPage(token, viewport = DESKTOP) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  openPages.add(page);
  page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
  page.setDefaultTimeout(15000);
  if (token) {
    await page.goto(`${base}/index.html`);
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
  server?.kill('SIGTERM');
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

e2e('no page threw a script error', async () => {
  assert.deepEqual(logs.filter((l) => l.startsWith('pageerror')), []);
});
