// The live view: the chair on its map with path, local costmap and scan, the people it avoids
// and the door it found, small plots, mapping mode and the hand-driving joystick for operators.

import { api, importMap, Telemetry } from './api.js';
import { $, startPage, toast, wireStop } from './shell.js';
import { LiveMap } from './livemap.js';
import { MapView, drawChair } from './view.js';
import { Geometry, decodeGray, cellsFromCosts, encodePgm, mapServerYaml, bytesToBase64 } from './grid.js';

const state = { pose: null, path: null, scan: null, local: null, status: null, obstacles: null, door: null };
// What the last frame drew of people and the door, in screen pixels (for the browser tests).
let drawn = { people: [], door: null, points: 0 };
const live = new LiveMap(() => view.refit());

// The local costmap as a transparent overlay: obstacles red, inflation orange, free clear.
const LOCAL_RGBA = (() => {
  const lut = new Uint8ClampedArray(256 * 4);
  for (let c = 1; c < 255; c++) {
    lut.set(c >= 253 ? [220, 40, 40, 210] : [240, 150, 40, Math.round(40 + (c / 252) * 120)], c * 4);
  }
  return lut;
})();

async function setLocal(header, payload) {
  const { gray } = await decodeGray(new Blob([payload], { type: 'image/png' }));
  const image = new ImageData(header.width, header.height);
  for (let y = 0; y < header.height; y++) {
    const row = header.height - 1 - y;
    for (let x = 0; x < header.width; x++) {
      const c = gray[y * header.width + x];
      image.data.set(LOCAL_RGBA.subarray(c * 4, c * 4 + 4), (row * header.width + x) * 4);
    }
  }
  const canvas = new OffscreenCanvas(header.width, header.height);
  canvas.getContext('2d').putImageData(image, 0, 0);
  state.local = { canvas, geo: new Geometry(header.width, header.height, header.resolution, header.origin) };
  view.redraw();
}

const view = new MapView($('#map'), {
  autoFit: () => (live.geo && live.pending === 0 ? live.wallBounds() : null),
  draw(ctx) {
    if (!live.canvas) return;
    ctx.drawImage(live.canvas, 0, 0);
    const l = state.local;
    if (l) {
      const g = live.geo;
      const [u0, v0] = g.toImage(l.geo.origin[0], l.geo.origin[1] + l.geo.height * l.geo.resolution);
      const k = l.geo.resolution / g.resolution;
      ctx.drawImage(l.canvas, u0, v0, l.geo.width * k, l.geo.height * k);
    }
  },
  overlay(ctx, v) {
    const geo = live.geo;
    if (!geo) return;
    const screen = (x, y) => v.toScreen(...geo.toImage(x, y));
    if (state.path?.length) {
      ctx.strokeStyle = '#1763d1';
      ctx.lineWidth = 3;
      ctx.beginPath();
      state.path.forEach(([x, y], i) => (i ? ctx.lineTo(...screen(x, y)) : ctx.moveTo(...screen(x, y))));
      ctx.stroke();
    }
    const s = state.scan, p = state.pose;
    if (s && p) {
      ctx.fillStyle = '#d11f6b';
      s.ranges.forEach((r, i) => {
        if (r == null || r < 0 || r >= s.range_max) return;
        const a = p.yaw + s.angle_min + i * s.angle_increment;
        const [sx, sy] = screen(p.x + r * Math.cos(a), p.y + r * Math.sin(a));
        ctx.fillRect(sx - 1.5, sy - 1.5, 3, 3);
      });
    }
    const goal = state.status?.goal;
    if (goal) {
      const [gx, gy] = screen(goal.pose.x, goal.pose.y);
      ctx.strokeStyle = '#1763d1';
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(gx, gy, 9, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.fillStyle = '#123';
      ctx.font = 'bold 13px sans-serif';
      ctx.fillText(goal.name || 'goal', gx + 12, gy + 4);
    }
    if (p) drawChair(ctx, v, geo, p);
    // What the chair avoids and the door it found go on top: they are what to look at.
    const px = v.scale / geo.resolution;  // screen pixels per metre
    drawn = { people: [], door: null, points: 0 };
    const o = state.obstacles;
    if (o) {
      ctx.fillStyle = '#ffffff';
      ctx.strokeStyle = '#1e2026';
      ctx.lineWidth = 1;
      for (const [x, y] of o.points) {
        const [sx, sy] = screen(x, y);
        ctx.fillRect(sx - 2, sy - 2, 4, 4);
        ctx.strokeRect(sx - 2, sy - 2, 4, 4);
      }
      drawn.points = o.points.length;
      for (const m of o.moving) drawn.people.push(drawPerson(ctx, screen, px, m));
    }
    if (state.door) drawn.door = drawDoor(ctx, screen, state.door);
  },
});

// A person as the tracker sees them: a disc of their radius and an arrow to where they will be
// in a second.
function drawPerson(ctx, screen, px, m) {
  const [sx, sy] = screen(m.x, m.y);
  const [ax, ay] = screen(m.x + m.vx, m.y + m.vy);
  const r = Math.max(m.radius * px, 6);
  ctx.fillStyle = 'rgba(255, 212, 0, 0.8)';
  ctx.strokeStyle = '#1e2026';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(sx, sy, r, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  const len = Math.hypot(ax - sx, ay - sy);
  if (len > 2) {
    const ux = (ax - sx) / len, uy = (ay - sy) / len;
    ctx.beginPath();
    ctx.moveTo(sx, sy);
    ctx.lineTo(ax, ay);
    ctx.stroke();
    ctx.beginPath();  // arrow head
    ctx.moveTo(ax, ay);
    ctx.lineTo(ax - 9 * ux - 5 * uy, ay - 9 * uy + 5 * ux);
    ctx.lineTo(ax - 9 * ux + 5 * uy, ay - 9 * uy - 5 * ux);
    ctx.closePath();
    ctx.fillStyle = '#1e2026';
    ctx.fill();
  }
  return { x: sx, y: sy, r, ax, ay, speed: Math.hypot(m.vx, m.vy) };
}

// The detected door: its clear opening as a thick segment between the posts (on a white halo,
// to stand out on the costmap's colours), and its width beside the upper post.
function drawDoor(ctx, screen, door) {
  const [lx, ly] = screen(...door.left), [rx, ry] = screen(...door.right);
  ctx.lineCap = 'round';
  for (const [color, width] of [['#ffffff', 10], ['#009e8f', 6]]) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(lx, ly);
    ctx.lineTo(rx, ry);
    ctx.stroke();
  }
  ctx.lineCap = 'butt';
  ctx.fillStyle = '#00594f';
  for (const [x, y] of [[lx, ly], [rx, ry]]) {
    ctx.beginPath();
    ctx.arc(x, y, 5, 0, 2 * Math.PI);
    ctx.fill();
  }
  const label = `door ${door.width_m.toFixed(2)} m`;
  const [tx, ty] = ly < ry ? [lx, ly] : [rx, ry];
  ctx.font = 'bold 14px sans-serif';
  const w = ctx.measureText(label).width;
  ctx.fillStyle = 'rgba(255, 255, 255, 0.9)';
  ctx.fillRect(tx - w / 2 - 4, ty - 32, w + 8, 20);
  ctx.fillStyle = '#00594f';
  ctx.fillText(label, tx - w / 2, ty - 17);
  return { x: (lx + rx) / 2, y: (ly + ry) / 2, label };
}

window.autochairLive = {
  get drawn() { return drawn; },
};

class Plot {
  constructor(canvas, color) {
    this.canvas = canvas;
    this.color = color;
    this.values = [];
  }
  add(v) {
    this.values.push(v);
    if (this.values.length > 200) this.values.shift();
    const ctx = this.canvas.getContext('2d');
    const { width: w, height: h } = this.canvas;
    ctx.clearRect(0, 0, w, h);
    const max = Math.max(1e-3, ...this.values.map(Math.abs));
    ctx.strokeStyle = this.color;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    this.values.forEach((y, i) => {
      const px = (i / 199) * w, py = h - 4 - (Math.max(0, y) / max) * (h - 16);
      i ? ctx.lineTo(px, py) : ctx.moveTo(px, py);
    });
    ctx.stroke();
    ctx.fillStyle = '#333';
    ctx.font = '11px sans-serif';
    ctx.fillText(`now ${v.toFixed(2)} · max ${max.toFixed(2)}`, 4, 11);
  }
}
const speedPlot = new Plot($('#plot-speed'), '#0a7d45');
const loopPlot = new Plot($('#plot-loop'), '#7a3cc2');

function renderStatus(s) {
  $('#mode').textContent = s.mode;
  $('#mission').textContent = s.mission + (s.failure ? ` (${s.failure.message})` : '');
  $('#goal').textContent = s.goal ? `${s.goal.name || 'a point'} at ${s.goal.pose.x.toFixed(2)}, ${s.goal.pose.y.toFixed(2)}` : 'none';
  $('#pose').textContent = s.pose ? `x ${s.pose.x.toFixed(2)} m, y ${s.pose.y.toFixed(2)} m, heading ${(s.pose.yaw * 180 / Math.PI).toFixed(0)}°` : 'unknown';
  $('#confidence').textContent = `${Math.round(s.confidence * 100)} %`;
  $('#estop').textContent = s.estop.latched ? `LATCHED: ${s.estop.reason}` : 'released';
  $('#estop').classList.toggle('bad', s.estop.latched);
  $('#faults').textContent = s.faults.length ? s.faults.map((f) => f.code).join(', ') : 'none';
  loopPlot.add(s.loop.last_tick_ms);
}

wireStop($('#stop'), 'in the live view');
$('#resume').addEventListener('click', () => api('POST', '/api/v1/resume').catch((e) => toast(e.message, 'bad')));

$('#mapping').addEventListener('click', async () => {
  try {
    await api('PUT', '/api/v1/mode', { mode: 'mapping' });
    $('#mapping-note').textContent = 'Mapping mode is on.';
  } catch (e) {
    $('#mapping-note').textContent = e.status === 501
      ? 'Mapping mode: not available yet (this version has no SLAM). The chair keeps its current map.'
      : `Mapping mode refused: ${e.message}`;
  }
});

// Dead-man joystick: sends {linear, angular} every 100 ms while held; on release one zero
// command, and the server stops the chair 300 ms after the last message anyway.
(function joystick() {
  const pad = $('#joystick'), knob = pad.querySelector('.knob');
  let timer = null, cmd = { linear: 0, angular: 0 };
  const send = () => api('POST', '/api/v1/teleop', cmd).then(() => { $('#teleop-note').textContent = ''; })
    .catch((e) => { $('#teleop-note').textContent = `Not driving: ${e.message}`; });
  const move = (ev) => {
    const r = pad.getBoundingClientRect();
    const dx = Math.max(-1, Math.min(1, (ev.clientX - r.left - r.width / 2) / (r.width / 2)));
    const dy = Math.max(-1, Math.min(1, (ev.clientY - r.top - r.height / 2) / (r.height / 2)));
    knob.style.transform = `translate(${dx * 40}px, ${dy * 40}px)`;
    cmd = { linear: +(-dy * 0.5).toFixed(2), angular: +(-dx * 0.8).toFixed(2) };
  };
  const release = () => {
    if (!timer) return;
    clearInterval(timer);
    timer = null;
    knob.style.transform = '';
    cmd = { linear: 0, angular: 0 };
    send();
  };
  pad.addEventListener('pointerdown', (ev) => {
    pad.setPointerCapture(ev.pointerId);
    move(ev);
    send();
    timer = setInterval(send, 100);
  });
  pad.addEventListener('pointermove', (ev) => timer && move(ev));
  pad.addEventListener('pointerup', release);
  pad.addEventListener('pointercancel', release);
  window.addEventListener('blur', release);
})();

$('#capture').addEventListener('click', async () => {
  const note = $('#capture-note');
  if (!live.geo) {
    note.textContent = 'No map received yet.';
    return;
  }
  const name = $('#capture-name').value.trim();
  const g = live.geo;
  const pgm = encodePgm(g.width, g.height, cellsFromCosts(live.costsTopFirst()));
  $('#capture').disabled = true;
  note.textContent = 'Saving…';
  try {
    const version = await importMap(name, mapServerYaml(`${name}.pgm`, g.resolution, g.origin), bytesToBase64(pgm),
      'saved from the live view', (job) => { note.textContent = `Saving… ${Math.round(job.progress * 100)} %`; });
    note.replaceChildren(`Saved as map “${name}”, version ${version.number}. `,
      Object.assign(document.createElement('a'), { href: `editor.html?map=${version.map}&version=${version.id}`, textContent: 'Open it in the editor' }));
  } catch (e) {
    note.textContent = `Not saved: ${e.message}`;
  } finally {
    $('#capture').disabled = false;
  }
});

async function main() {
  await startPage();
  new Telemetry(['status', 'pose', 'path', 'scan', 'local_costmap', 'map', 'door', 'obstacles'], {
    onConnection(ok) { $('#conn').hidden = ok; },
    onMessage(topic, msg) {
      if (topic === 'status') { state.status = msg; renderStatus(msg); }
      else if (topic === 'pose') {
        state.pose = msg.pose;
        speedPlot.add(Math.abs(msg.velocity?.linear || 0));
        view.redraw();
      } else if (topic === 'path') { state.path = msg.poses; view.redraw(); }
      else if (topic === 'scan') { state.scan = msg.scan; view.redraw(); }
      else if (topic === 'door') {
        state.door = msg.door;
        $('#door').textContent = msg.door ? `door ${msg.phase}, ${msg.door.width_m.toFixed(2)} m wide` : `no door (${msg.phase})`;
        view.redraw();
      } else if (topic === 'obstacles') {
        state.obstacles = msg;
        const fastest = Math.max(0, ...msg.moving.map((m) => Math.hypot(m.vx, m.vy)));
        $('#people').textContent = msg.moving.length
          ? `${msg.moving.length} walking (fastest ${fastest.toFixed(1)} m/s)`
          : 'nobody walking in view';
        view.redraw();
      }
    },
    onBinary(topic, header, payload) {
      if (topic === 'map') live.addTile(header, payload);
      else if (topic === 'local_costmap') setLocal(header, payload);
    },
  }, { throttleMs: { status: 200, scan: 200, obstacles: 200 } });
}

main();
