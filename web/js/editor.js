// The caregiver's map editor: paint cells (brush, line, rectangle, polygon) as free, wall or
// unknown; draw keep-out and slow zones; name places with a heading; undo and redo every
// change before saving; save as a new version, approve, make active; import and export.
// Changes stay in the browser (the history) until Save; the origin and resolution are locked.

import { api, can, fetchBlob, importMap } from './api.js';
import { $, el, startPage, wireStop } from './shell.js';
import { Geometry, decodeGray, cellsFromTrinary, paintCells, bytesToBase64 } from './grid.js';
import { applyEdit, brushCells } from './edits.js';
import { MapView } from './view.js';
import { placeIcon } from './words.js';

const ed = {
  account: null, maps: [], map: null, versions: [], version: null, active: null,
  geo: null, baseCells: null, cells: null, parentCells: null,
  zones: [], places: [],  // as stored on the server
  history: [], cursor: 0,  // history.slice(0, cursor) is applied
  layer: 'cells', tool: 'line', value: 'occupied',
  draft: null,  // the shape being drawn
};
let tmpKey = 0;
const canvasImage = { canvas: null, diff: null };

// ---------- history ----------

function applied() {
  return ed.history.slice(0, ed.cursor);
}

function push(entry) {
  ed.history = ed.history.slice(0, ed.cursor);
  ed.history.push(entry);
  ed.cursor = ed.history.length;
  changed();
}

function undo() {
  if (ed.cursor > 0) { ed.cursor--; changed(); }
}
function redo() {
  if (ed.cursor < ed.history.length) { ed.cursor++; changed(); }
}

// The places and zones as they will be after saving.
function effective() {
  const places = new Map(ed.places.map((p) => [`id:${p.id}`, { ...p, key: `id:${p.id}` }]));
  let zones = ed.zones.map((z) => ({ ...z, key: `id:${z.id}` }));
  for (const e of applied()) {
    if (e.kind === 'place') places.set(e.key, { key: e.key, name: e.name, pose: e.pose });
    else if (e.kind === 'place-move') places.set(e.key, { ...places.get(e.key), pose: e.pose });
    else if (e.kind === 'place-delete') places.delete(e.key);
    else if (e.kind === 'zone') zones.push({ ...e.zone, key: e.key });
    else if (e.kind === 'zone-delete') zones = zones.filter((z) => z.key !== e.key);
  }
  return { places: [...places.values()], zones };
}

function changed() {
  rebuildCells();
  renderSide();
  view.redraw();
}

function rebuildCells() {
  if (!ed.geo) return;
  ed.cells = Int8Array.from(ed.baseCells);
  for (const e of applied()) if (e.kind === 'paint') applyEdit(ed.geo, ed.cells, e.op);
  const { width, height } = ed.geo;
  if (!canvasImage.canvas || canvasImage.canvas.width !== width || canvasImage.canvas.height !== height) {
    canvasImage.canvas = new OffscreenCanvas(width, height);
    canvasImage.diff = new OffscreenCanvas(width, height);
  }
  const image = new ImageData(width, height);
  paintCells(image, ed.cells);
  canvasImage.canvas.getContext('2d').putImageData(image, 0, 0);
  // Differences from the parent version (saved ones) and from this version (pending ones).
  const diff = new ImageData(width, height);
  const reference = $('#compare').checked && ed.parentCells ? ed.parentCells : ed.baseCells;
  for (let i = 0; i < ed.cells.length; i++) {
    if (ed.cells[i] !== reference[i] || ed.cells[i] !== ed.baseCells[i]) {
      diff.data.set(ed.cells[i] !== ed.baseCells[i] ? [255, 120, 0, 150] : [220, 0, 200, 150], i * 4);
    }
  }
  canvasImage.diff.getContext('2d').putImageData(diff, 0, 0);
}

// ---------- drawing ----------

const view = new MapView($('#canvas'), {
  draw(ctx) {
    if (!canvasImage.canvas) return;
    ctx.drawImage(canvasImage.canvas, 0, 0);
    ctx.drawImage(canvasImage.diff, 0, 0);
  },
  overlay(ctx, v) {
    if (!ed.geo) return;
    const screen = (x, y) => v.toScreen(...ed.geo.toImage(x, y));
    const { places, zones } = effective();
    for (const z of zones) {
      ctx.beginPath();
      z.polygon.forEach(([x, y], i) => (i ? ctx.lineTo(...screen(x, y)) : ctx.moveTo(...screen(x, y))));
      ctx.closePath();
      ctx.fillStyle = z.kind === 'slow' ? 'rgba(230,160,0,.25)' : 'rgba(220,20,40,.25)';
      ctx.strokeStyle = z.kind === 'slow' ? '#b86e00' : '#c0162c';
      ctx.lineWidth = 2;
      ctx.setLineDash([6, 4]);
      ctx.fill();
      ctx.stroke();
      ctx.setLineDash([]);
      const [lx, ly] = screen(...z.polygon[0]);
      ctx.fillStyle = ctx.strokeStyle;
      ctx.font = 'bold 12px sans-serif';
      ctx.fillText(`${z.name}${z.kind === 'slow' ? ` (${z.speed_limit} m/s)` : ''}`, lx + 4, ly - 4);
    }
    for (const p of places) {
      const [sx, sy] = screen(p.pose.x, p.pose.y);
      ctx.strokeStyle = '#1763d1';
      ctx.fillStyle = '#1763d1';
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(sx, sy, 8, 0, 2 * Math.PI);
      ctx.fill();
      ctx.beginPath();
      ctx.moveTo(sx, sy);
      ctx.lineTo(sx + 24 * Math.cos(p.pose.yaw), sy - 24 * Math.sin(p.pose.yaw));
      ctx.stroke();
      ctx.font = 'bold 14px sans-serif';
      ctx.fillStyle = '#0b2a5c';
      ctx.fillText(`${placeIcon(p.name)} ${p.name}`, sx + 10, sy - 10);
    }
    const d = ed.draft;
    if (d) {
      ctx.strokeStyle = ed.layer === 'zones' ? '#c0162c' : '#ff7800';
      ctx.lineWidth = 2;
      ctx.beginPath();
      if (d.points) d.points.forEach(([x, y], i) => (i ? ctx.lineTo(...screen(x, y)) : ctx.moveTo(...screen(x, y))));
      if (d.rect) {
        const [ax, ay] = screen(...d.rect[0]), [bx, by] = screen(...d.rect[1]);
        ctx.rect(Math.min(ax, bx), Math.min(ay, by), Math.abs(bx - ax), Math.abs(by - ay));
      }
      if (d.hover && d.points) ctx.lineTo(...screen(...d.hover));
      ctx.stroke();
      if (d.heading != null) {
        const [sx, sy] = screen(...d.at);
        ctx.beginPath();
        ctx.moveTo(sx, sy);
        ctx.lineTo(sx + 30 * Math.cos(d.heading), sy - 30 * Math.sin(d.heading));
        ctx.stroke();
      }
    }
  },
});

function world(u, v) {
  return ed.geo.toWorld(u, v).map((n) => Math.round(n * 1000) / 1000);
}

const round3 = (n) => Math.round(n * 1000) / 1000;

// ---------- tools ----------

const tools = {
  brush: {
    down(u, v) { ed.draft = { points: [world(u, v)] }; },
    move(u, v) { ed.draft.points.push(world(u, v)); },
    up() {
      const cells = brushCells(ed.geo, ed.draft.points, +$('#brush-size').value);
      ed.draft = null;
      if (cells.length) push({ kind: 'paint', op: { shape: 'cells', value: ed.value, cells }, label: `brush ${ed.value} (${cells.length} cells)` });
    },
  },
  line: {
    down(u, v) { const p = world(u, v); ed.draft = { points: [p, p] }; },
    move(u, v) { ed.draft.points[1] = world(u, v); },
    up() {
      const [from, to] = ed.draft.points;
      ed.draft = null;
      const len = Math.hypot(to[0] - from[0], to[1] - from[1]);
      push({ kind: 'paint', op: { shape: 'line', value: ed.value, from, to, width_m: +$('#line-width').value }, label: `line ${ed.value}, ${len.toFixed(2)} m` });
    },
  },
  rectangle: {
    down(u, v) { const p = world(u, v); ed.draft = { rect: [p, p] }; },
    move(u, v) { ed.draft.rect[1] = world(u, v); },
    up() {
      const [a, b] = ed.draft.rect;
      ed.draft = null;
      if (Math.abs(a[0] - b[0]) < 1e-9 && Math.abs(a[1] - b[1]) < 1e-9) return;
      const min = [Math.min(a[0], b[0]), Math.min(a[1], b[1])], max = [Math.max(a[0], b[0]), Math.max(a[1], b[1])];
      if (ed.layer === 'zones') {
        addZone([min, [max[0], min[1]], max, [min[0], max[1]]]);
      } else {
        push({ kind: 'paint', op: { shape: 'rectangle', value: ed.value, min, max }, label: `rectangle ${ed.value}` });
      }
    },
  },
  polygon: {
    down() {},
    up(u, v) {
      const p = world(u, v);
      if (!ed.draft) ed.draft = { points: [] };
      const pts = ed.draft.points;
      const [fx, fy] = pts.length ? view.toScreen(...ed.geo.toImage(...pts[0])) : [0, 0];
      const [sx, sy] = view.toScreen(u, v);
      if (pts.length >= 3 && Math.hypot(sx - fx, sy - fy) < 10) return finishPolygon();
      pts.push(p);
      $('#finish').hidden = false;
    },
    hover(u, v) {
      if (ed.draft?.points) { ed.draft.hover = world(u, v); view.redraw(); }
    },
    keep: true,  // the draft lives across presses
  },
  place: {
    down(u, v) { ed.draft = { at: world(u, v), heading: 0 }; },
    move(u, v) {
      const [x, y] = world(u, v);
      if (Math.hypot(x - ed.draft.at[0], y - ed.draft.at[1]) > 0.1) {
        ed.draft.heading = Math.atan2(y - ed.draft.at[1], x - ed.draft.at[0]);
      }
    },
    up() {
      const { at, heading } = ed.draft;
      askPlace(at, heading);
    },
  },
  move: {
    down(u, v) {
      const [sx, sy] = view.toScreen(u, v);
      const hit = effective().places.find((p) => {
        const [px, py] = view.toScreen(...ed.geo.toImage(p.pose.x, p.pose.y));
        return Math.hypot(px - sx, py - sy) < 16;
      });
      ed.draft = hit ? { moving: hit, at: [hit.pose.x, hit.pose.y] } : null;
    },
    move(u, v) { if (ed.draft) ed.draft.at = world(u, v); },
    up() {
      if (!ed.draft) return;
      const { moving, at } = ed.draft;
      ed.draft = null;
      push({ kind: 'place-move', key: moving.key, pose: { x: at[0], y: at[1], yaw: moving.pose.yaw }, label: `move ${moving.name}` });
    },
  },
};

function finishPolygon() {
  const pts = ed.draft?.points || [];
  ed.draft = null;
  $('#finish').hidden = true;
  if (pts.length < 3) { view.redraw(); return; }
  if (ed.layer === 'zones') addZone(pts);
  else push({ kind: 'paint', op: { shape: 'polygon', value: ed.value, points: pts }, label: `polygon ${ed.value}, ${pts.length} corners` });
}

function addZone(polygon) {
  const kind = $('#zone-kind').value;
  const count = effective().zones.filter((z) => z.kind === kind).length + 1;
  const name = $('#zone-name').value.trim() || `${kind === 'slow' ? 'slow' : 'keep-out'} ${count}`;
  const zone = { name, kind, speed_limit: kind === 'slow' ? +$('#zone-speed').value : 0, polygon: polygon.map((p) => p.map(round3)) };
  $('#zone-name').value = '';
  push({ kind: 'zone', key: `tmp:${++tmpKey}`, zone, label: `zone ${name}` });
}

function askPlace(at, heading) {
  const dlg = $('#place-dialog');
  $('#place-name').value = '';
  $('#place-heading').value = Math.round((heading * 180) / Math.PI);
  dlg.returnValue = '';
  dlg.onclose = () => {
    ed.draft = null;
    const name = $('#place-name').value.trim();
    if (dlg.returnValue === 'ok' && name) {
      const yaw = round3((+$('#place-heading').value * Math.PI) / 180);
      push({ kind: 'place', key: `tmp:${++tmpKey}`, name, pose: { x: at[0], y: at[1], yaw }, label: `place ${name}, heading ${$('#place-heading').value}°` });
    } else {
      view.redraw();
    }
  };
  dlg.showModal();
  $('#place-name').focus();
}

function setTool(name) {
  if (ed.draft && tools[ed.tool]?.keep) finishPolygon();
  ed.tool = name;
  ed.draft = null;
  view.panMode = name === 'pan';
  view.tool = name === 'pan' || !canEdit() ? null : { ...tools[name], cancel: () => { ed.draft = null; } };
  for (const b of document.querySelectorAll('[data-tool]')) b.setAttribute('aria-pressed', String(b.dataset.tool === name));
}

function setLayer(layer) {
  ed.layer = layer;
  for (const b of document.querySelectorAll('[data-layer]')) b.setAttribute('aria-pressed', String(b.dataset.layer === layer));
  for (const b of document.querySelectorAll('[data-tool]')) {
    b.hidden = b.dataset.layers ? !b.dataset.layers.split(' ').includes(layer) : false;
  }
  for (const d of document.querySelectorAll('[data-for-layer]')) d.hidden = d.dataset.forLayer !== layer;
  const first = { cells: 'line', zones: 'rectangle', places: 'place' }[layer];
  setTool(first);
}

function canEdit() {
  return ed.account && can(ed.account.role, 'operator');
}

// ---------- side panel ----------

function renderSide() {
  const hist = $('#history');
  hist.replaceChildren(...ed.history.map((e, i) => el('li', { class: i < ed.cursor ? '' : 'undone' }, e.label)));
  if (!ed.history.length) hist.append(el('li', { class: 'undone' }, 'no changes yet'));
  $('#undo').disabled = ed.cursor === 0;
  $('#redo').disabled = ed.cursor === ed.history.length;
  const { places, zones } = effective();
  const editable = canEdit();
  $('#places').replaceChildren(...places.map((p) => el('li', { 'data-testid': `place-${p.name}` },
    `${placeIcon(p.name)} ${p.name} · ${p.pose.x.toFixed(2)}, ${p.pose.y.toFixed(2)} · ${Math.round(p.pose.yaw * 180 / Math.PI)}° `,
    editable ? el('button', { class: 'small', title: `delete ${p.name}`, onclick: () => push({ kind: 'place-delete', key: p.key, label: `delete place ${p.name}` }) }, '✕') : '')));
  $('#zones').replaceChildren(...zones.map((z) => el('li', { 'data-testid': `zone-${z.name}` },
    `${z.kind === 'slow' ? '🐢' : '⛔'} ${z.name}${z.kind === 'slow' ? ` · ${z.speed_limit} m/s` : ''} `,
    editable ? el('button', { class: 'small', title: `delete ${z.name}`, onclick: () => push({ kind: 'zone-delete', key: z.key, label: `delete zone ${z.name}` }) }, '✕') : '')));
  const v = ed.version;
  const pending = ed.cursor > 0;
  $('#save').disabled = !pending || !v;
  $('#approve').disabled = !v || pending || !!v.approved_utc;
  $('#activate').disabled = !v || pending || !v.approved_utc || ed.active?.id === v.id;
  $('#approve').textContent = v?.approved_utc ? 'Approved ✓' : 'Approve';
  $('#activate').textContent = v && ed.active?.id === v.id ? 'Active ✓' : 'Make active';
  if (v) {
    $('#version-info').textContent = `v${v.number} · ${v.source} by ${v.author}${v.note ? ` · “${v.note}”` : ''}` +
      `${v.approved_utc ? ` · approved by ${v.approved_by}` : ' · not approved'}${ed.active?.id === v.id ? ' · ACTIVE' : ''}`;
    $('#geometry').textContent = `${v.width} × ${v.height} cells · ${v.resolution} m/cell · origin (${+v.origin[0].toFixed(4)}, ${+v.origin[1].toFixed(4)}) m · locked`;
  }
}

function status(text, kind = '') {
  $('#status').textContent = text;
  $('#status').className = `status-line ${kind === 'bad' ? 'error' : ''}`;
}

// ---------- loading ----------

async function loadMaps(selectMap, selectVersion) {
  ed.maps = await api('GET', '/api/v1/maps');
  ed.active = await api('GET', '/api/v1/maps/active');
  const sel = $('#map-select');
  sel.replaceChildren(...ed.maps.map((m) => el('option', { value: m.id }, `${m.name} (${m.versions} versions)`)));
  if (!ed.maps.length) {
    sel.append(el('option', { value: '' }, 'no maps yet: import one'));
    status('No maps yet. Import a ROS map, or save the chair’s map from the live view.');
    return;
  }
  const mapId = selectMap || ed.active?.map || ed.maps[ed.maps.length - 1].id;
  sel.value = mapId;
  await loadMap(+sel.value, selectVersion);
}

async function loadMap(mapId, versionId) {
  ed.map = ed.maps.find((m) => m.id === mapId);
  ed.versions = await api('GET', `/api/v1/maps/${mapId}/versions`);
  const sel = $('#version-select');
  sel.replaceChildren(...ed.versions.map((v) => el('option', { value: v.id },
    `v${v.number} · ${v.source}${v.approved_utc ? ' · approved' : ''}${ed.active?.id === v.id ? ' · active' : ''}`)));
  const vid = versionId || ed.versions[ed.versions.length - 1]?.id;
  if (!vid) return;
  sel.value = vid;
  await loadVersion(+vid);
}

async function gridOf(version) {
  const blob = await fetchBlob(`/api/v1/maps/${version.map}/versions/${version.id}/export/map.png?mode=trinary`);
  return cellsFromTrinary((await decodeGray(blob)).gray);
}

async function loadVersion(versionId) {
  const v = ed.versions.find((x) => x.id === versionId);
  status(`Loading v${v.number}…`);
  const [cells, zones, places] = await Promise.all([
    gridOf(v),
    api('GET', `/api/v1/maps/${v.map}/zones`),
    api('GET', `/api/v1/maps/${v.map}/destinations`),
  ]);
  const parent = ed.versions.find((x) => x.id === v.parent);
  ed.parentCells = parent ? await gridOf(parent) : null;
  $('#compare').disabled = !parent;
  const fresh = !ed.geo || ed.version?.map !== v.map;
  ed.version = v;
  ed.geo = new Geometry(v.width, v.height, v.resolution, v.origin);
  ed.baseCells = cells;
  ed.zones = zones;
  ed.places = places;
  ed.history = [];
  ed.cursor = 0;
  if (fresh) view.fit(v.width, v.height);
  history.replaceState(null, '', `?map=${v.map}&version=${v.id}`);
  changed();
  status(`Showing ${ed.map.name} v${v.number}.`);
}

// ---------- save, approve, activate ----------

// The history as one save request: the edits (a new version when there are any) and every
// place and zone change. The server applies it in one transaction, so a refused save changes
// nothing and the history stays for another try.
function saveRequest() {
  const v = ed.version;
  const edits = applied().filter((e) => e.kind === 'paint').map((e) => e.op);
  const { places, zones } = effective();
  const stored = new Map(ed.places.map((p) => [`id:${p.id}`, p]));
  const body = {
    delete_destinations: ed.places.filter((p) => !places.some((q) => q.key === `id:${p.id}`)).map((p) => p.id),
    delete_zones: ed.zones.filter((z) => !zones.some((q) => q.key === `id:${z.id}`)).map((z) => z.id),
    destinations: places.filter((p) => p.key.startsWith('tmp:') ||
      JSON.stringify(stored.get(p.key).pose) !== JSON.stringify(p.pose) || stored.get(p.key).name !== p.name)
      .map((p) => (p.key.startsWith('tmp:') ? { name: p.name, pose: p.pose } : { id: stored.get(p.key).id, name: p.name, pose: p.pose })),
    zones: zones.filter((z) => z.key.startsWith('tmp:'))
      .map((z) => ({ name: z.name, kind: z.kind, speed_limit: z.speed_limit, polygon: z.polygon })),
  };
  if (edits.length) Object.assign(body, { parent: v.id, edits, note: $('#note').value.trim() });
  return body;
}

async function save() {
  const v = ed.version;
  const body = saveRequest();
  $('#save').disabled = true;
  status(body.edits ? 'Saving the map…' : 'Saving places and zones…');
  try {
    // With edits, the version route (it takes large bodies: brush strokes list their cells).
    const saved = body.edits
      ? { version: await api('POST', `/api/v1/maps/${v.map}/versions`, body) }
      : await api('POST', `/api/v1/maps/${v.map}/changes`, body);
    $('#note').value = '';
    await loadMaps(v.map, saved.version ? saved.version.id : v.id);
    status(saved.version ? `Saved as v${saved.version.number}. Approve it, then make it active.` : 'Saved places and zones.');
  } catch (e) {
    // A refusal (4xx) wrote nothing; without an answer the save may or may not have landed.
    const refused = e.status >= 400 && e.status < 500;
    status(`Not saved${refused ? ' (nothing was changed)' : ''}: ${e.message}`, 'bad');
    renderSide();
  }
}

async function approve() {
  try {
    await api('POST', `/api/v1/maps/${ed.version.map}/versions/${ed.version.id}/approve`);
    await loadMaps(ed.version.map, ed.version.id);
    status(`v${ed.version.number} approved.`);
  } catch (e) {
    status(`Not approved: ${e.message}`, 'bad');
  }
}

async function activate() {
  try {
    await api('POST', `/api/v1/maps/${ed.version.map}/versions/${ed.version.id}/activate`);
    await loadMaps(ed.version.map, ed.version.id);
    status(`v${ed.version.number} is now the map the chair drives on.`);
  } catch (e) {
    status(`Not activated: ${e.message}`, 'bad');
  }
}

async function doImport() {
  const name = $('#import-name').value.trim();
  const yamlFile = $('#import-yaml').files[0], imageFile = $('#import-image').files[0];
  const out = $('#import-status');
  if (!name || !yamlFile || !imageFile) {
    out.textContent = 'Give a name, the YAML file and its image (PGM or PNG).';
    return;
  }
  try {
    const yaml = await yamlFile.text();
    const image = bytesToBase64(new Uint8Array(await imageFile.arrayBuffer()));
    const version = await importMap(name, yaml, image, `imported from ${yamlFile.name}`,
      (job) => { out.textContent = `Importing… ${Math.round(job.progress * 100)} % (${job.stage})`; });
    out.textContent = `Imported as ${name} v${version.number}.`;
    await loadMaps(version.map, version.id);
  } catch (e) {
    out.textContent = `Import failed: ${e.message}`;
  }
}

async function exportFile(file) {
  if (!ed.version) return;
  try {
    const blob = await fetchBlob(`/api/v1/maps/${ed.version.map}/versions/${ed.version.id}/export/${file}`);
    const a = el('a', { href: URL.createObjectURL(blob), download: file });
    document.body.append(a);
    a.click();
    a.remove();
  } catch (e) {
    status(`Export failed: ${e.message}`, 'bad');
  }
}

// ---------- wiring ----------

function wire() {
  for (const b of document.querySelectorAll('[data-layer]')) b.addEventListener('click', () => setLayer(b.dataset.layer));
  for (const b of document.querySelectorAll('[data-tool]')) b.addEventListener('click', () => setTool(b.dataset.tool));
  for (const b of document.querySelectorAll('[data-value]')) {
    b.addEventListener('click', () => {
      ed.value = b.dataset.value;
      for (const o of document.querySelectorAll('[data-value]')) o.setAttribute('aria-pressed', String(o === b));
    });
  }
  for (const b of document.querySelectorAll('[data-export]')) b.addEventListener('click', () => exportFile(b.dataset.export));
  $('#zone-kind').addEventListener('change', () => { $('#zone-speed-label').hidden = $('#zone-kind').value !== 'slow'; });
  $('#finish').addEventListener('click', finishPolygon);
  $('#undo').addEventListener('click', undo);
  $('#redo').addEventListener('click', redo);
  $('#save').addEventListener('click', save);
  $('#approve').addEventListener('click', approve);
  $('#activate').addEventListener('click', activate);
  $('#import').addEventListener('click', doImport);
  $('#compare').addEventListener('change', changed);
  $('#map-select').addEventListener('change', (ev) => guard(() => loadMap(+ev.target.value)));
  $('#version-select').addEventListener('change', (ev) => guard(() => loadVersion(+ev.target.value)));
  wireStop($('#stop'), 'in the map editor');
  window.addEventListener('keydown', (ev) => {
    if (ev.target.closest('input, textarea, select, dialog')) return;
    const mod = ev.ctrlKey || ev.metaKey;
    if (mod && ev.key.toLowerCase() === 'z') { ev.preventDefault(); ev.shiftKey ? redo() : undo(); }
    else if (mod && ev.key.toLowerCase() === 'y') { ev.preventDefault(); redo(); }
    else if (ev.key === 'Enter' && ed.draft?.points && ed.tool === 'polygon') finishPolygon();
    else if (ev.key === 'Escape') { ed.draft = null; $('#finish').hidden = true; view.redraw(); }
  });
  window.addEventListener('beforeunload', (ev) => { if (ed.cursor > 0) ev.preventDefault(); });
  $('#canvas').addEventListener('pointermove', (ev) => {
    if (!ed.geo) return;
    const r = ev.target.getBoundingClientRect();
    const [x, y] = ed.geo.toWorld(...view.toImage(ev.clientX - r.left, ev.clientY - r.top));
    $('#cursor').textContent = `x ${x.toFixed(2)} m, y ${y.toFixed(2)} m`;
  });
}

async function guard(fn) {
  if (ed.cursor > 0 && !window.confirm('Discard the changes that are not saved?')) {
    $('#map-select').value = ed.version.map;
    $('#version-select').value = ed.version.id;
    return;
  }
  try {
    await fn();
  } catch (e) {
    status(e.message, 'bad');
  }
}

// For scripts and the browser tests: where a world point is on the page, and zoom to one.
window.autochairEditor = {
  clientOf(x, y) {
    const r = $('#canvas').getBoundingClientRect();
    const [sx, sy] = view.toScreen(...ed.geo.toImage(x, y));
    return [r.left + sx, r.top + sy];
  },
  focus(x, y, pixelsPerCell) { view.focus(...ed.geo.toImage(x, y), pixelsPerCell); },
  get ready() { return !!ed.geo; },
  // The view ({scale, tx, ty}: screen pixels per cell and offset) and how many cells differ
  // from the stored version, for the browser tests.
  get view() { return { scale: view.scale, tx: view.tx, ty: view.ty }; },
  get painted() { return ed.cells ? ed.cells.reduce((n, c, i) => n + (c !== ed.baseCells[i]), 0) : 0; },
  get drafting() { return !!ed.draft; },
};

async function main() {
  ed.account = await startPage();
  $('#readonly').hidden = canEdit();
  wire();
  setLayer('cells');
  const q = new URLSearchParams(location.search);
  try {
    await loadMaps(+q.get('map') || 0, +q.get('version') || 0);
  } catch (e) {
    status(`Maps could not be loaded: ${e.message}`, 'bad');
  }
  renderSide();
}

main();
