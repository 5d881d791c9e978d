// The rider's tablet page: big targets, destinations, tap-on-map go, STOP from every state.

import { api, can, Telemetry } from './api.js';
import { $, el, startPage, toast, confirmDialog, wireStop } from './shell.js';
import { missionWords, placeIcon, remainingLength } from './words.js';
import { LiveMap } from './livemap.js';
import { MapView, drawChair } from './view.js';

const state = { goal: null, lastEvent: null, status: null, pose: null, path: null, startLength: 0 };
let account;
const live = new LiveMap(() => view.refit());

const view = new MapView($('#map'), {
  autoFit: () => (live.geo && live.pending === 0 ? live.wallBounds() : null),
  draw(ctx) {
    if (live.canvas) ctx.drawImage(live.canvas, 0, 0);
  },
  overlay(ctx, v) {
    const geo = live.geo;
    if (!geo) return;
    if (state.path?.length) {
      ctx.strokeStyle = '#1763d1';
      ctx.lineWidth = 4;
      ctx.beginPath();
      state.path.forEach(([x, y], i) => {
        const [sx, sy] = v.toScreen(...geo.toImage(x, y));
        i ? ctx.lineTo(sx, sy) : ctx.moveTo(sx, sy);
      });
      ctx.stroke();
    }
    for (const d of places) {
      const [sx, sy] = v.toScreen(...geo.toImage(d.pose.x, d.pose.y));
      ctx.font = '22px sans-serif';
      ctx.textAlign = 'center';
      ctx.fillText(placeIcon(d.name), sx, sy + 8);
      ctx.font = 'bold 14px sans-serif';
      ctx.fillStyle = '#222';
      ctx.fillText(d.name, sx, sy + 26);
    }
    if (state.pose) drawChair(ctx, v, geo, state.pose);
  },
  tool: {
    down(u, v) { this.start = [u, v]; },
    async up(u, v) {
      if (!this.start || !live.geo || !can(account.role, 'rider')) return;
      if (Math.hypot(u - this.start[0], v - this.start[1]) * view.scale > 12) return;  // a drag
      const [x, y] = live.geo.toWorld(u, v);
      if (await confirmDialog('Go to the point you tapped?', 'Go there')) {
        goTo({ pose: { x, y, yaw: state.pose ? state.pose.yaw : 0 } });
      }
    },
  },
});

let places = [];

async function loadPlaces() {
  const box = $('#places');
  try {
    const active = await api('GET', '/api/v1/maps/active');
    if (!active) {
      box.replaceChildren(el('p', { class: 'hint' }, 'No map is active yet: a caregiver approves and activates one in the map editor.'));
      return;
    }
    places = await api('GET', `/api/v1/maps/${active.map}/destinations`);
    if (!places.length) {
      box.replaceChildren(el('p', { class: 'hint' }, 'No places are named on this map yet.'));
      return;
    }
    box.replaceChildren(...places.map((d) => el('button', {
      class: 'big place', 'data-testid': `place-${d.name}`, disabled: !can(account.role, 'rider'),
      onclick: async () => {
        if (await confirmDialog(`Go to ${d.name}?`, `Go to ${d.name}`)) goTo({ destination: d.name });
      },
    }, el('span', { class: 'icon' }, placeIcon(d.name)), el('span', {}, d.name))));
    view.redraw();
  } catch (e) {
    box.replaceChildren(el('p', { class: 'error' }, `Places could not be loaded: ${e.message}`));
  }
}

async function goTo(spec) {
  try {
    await api('POST', '/api/v1/goals', spec);
    state.startLength = 0;
  } catch (e) {
    toast(e.code === 'estop_latched' ? 'The chair is stopped: press Resume first.' : `The chair did not start: ${e.message}`, 'bad');
  }
}

// The goal's name; a destination the server resolved to a pose is found among the places.
// After the trip the server clears the goal: the last one names the outcome ("Arrived at ...").
function named(goal) {
  if (goal?.goal) state.lastGoal = goal.goal;
  const g = goal?.goal || (goal?.mission !== 'idle' ? state.lastGoal : null);
  if (!g) return goal;
  if (g.name) return { ...goal, goal: g };
  const place = places.find((p) => Math.hypot(p.pose.x - g.pose.x, p.pose.y - g.pose.y) < 0.01);
  return { ...goal, goal: place ? { ...g, name: place.name } : g };
}

function render() {
  const words = missionWords(named(state.goal), state.lastEvent);
  $('#state').textContent = words.text;
  $('#state-card').dataset.tone = words.tone;
  const active = !!state.goal?.active;
  const key = JSON.stringify(state.goal?.goal);
  if (key !== state.goalKey) {
    state.goalKey = key;
    state.startLength = 0;  // a new trip: progress counts from its start
  }
  $('#cancel').hidden = !active || !can(account.role, 'rider');
  let fraction = 0;
  let text = '';
  if (active && state.path?.length && state.pose) {
    const left = remainingLength(state.path, state.pose.x, state.pose.y);
    state.startLength = Math.max(state.startLength, left);
    fraction = state.startLength > 0 ? 1 - left / state.startLength : 0;
    text = `${left.toFixed(1)} m to go`;
  } else if (state.goal?.mission === 'arrived') {
    fraction = 1;
  }
  $('#progress-bar').style.width = `${Math.round(fraction * 100)}%`;
  $('#progress-text').textContent = text;
  const estop = state.status?.estop;
  $('#estop').hidden = !estop?.latched;
  if (estop?.latched) $('#estop-text').textContent = `The chair is stopped (${estop.reason || 'STOP'}).`;
  document.body.classList.toggle('stopped', !!estop?.latched);
}

wireStop($('#stop'), 'on the tablet');

$('#resume').addEventListener('click', async () => {
  try {
    await api('POST', '/api/v1/resume');
  } catch (e) {
    toast(`Resume failed: ${e.message}`, 'bad');
  }
});

$('#cancel').addEventListener('click', async () => {
  try {
    await api('POST', '/api/v1/goals/cancel');
  } catch (e) {
    toast(`Cancel failed: ${e.message}`, 'bad');
  }
});

$('#door').addEventListener('click', async () => {
  try {
    await api('POST', '/api/v1/door/traverse');
  } catch (e) {
    if (e.status === 501) {
      $('#door-note').textContent = 'Not available yet: this chair cannot go through doors by itself in this version.';
      $('#door').classList.add('unavailable');
    } else {
      toast(`The chair did not start: ${e.message}`, 'bad');
    }
  }
});

// The door traversal's state in plain words for the rider.
function doorWords(msg) {
  const width = msg.door ? ` (${msg.door.width_m.toFixed(2)} m wide)` : '';
  switch (msg.phase) {
    case 'searching': return 'Looking for the door ahead…';
    case 'aligning': return `Door found${width}: lining up to go straight through.`;
    case 'passing': return `Going through the door${width}.`;
    case 'passed': return 'Through the door.';
    case 'cancelled': return 'Door traversal stopped.';
    case 'failed':
      if (msg.failure === 'door_too_narrow') return `This door is too narrow for the chair${width}.`;
      if (msg.failure === 'door_lost') return 'No door found ahead. Face the door and try again.';
      return "Couldn't get through the door: the way is blocked.";
    default: return '';
  }
}

// For scripts and the browser tests: where a world point is on the page.
window.autochairRider = {
  clientOf(x, y) {
    const r = $('#map').getBoundingClientRect();
    const [sx, sy] = view.toScreen(...live.geo.toImage(x, y));
    return [r.left + sx, r.top + sy];
  },
  get ready() { return !!live.geo && !!view.fitted && live.pending === 0; },
};

async function main() {
  account = await startPage();
  loadPlaces();
  new Telemetry(['status', 'goal', 'events', 'pose', 'path', 'map', 'door'], {
    onConnection(ok) {
      $('#conn').hidden = ok;
      document.body.classList.toggle('offline', !ok);
    },
    onMessage(topic, msg) {
      if (topic === 'status') { state.status = msg; state.goal = msg; }
      else if (topic === 'goal') {
        const changed = state.goal?.goal?.name !== msg.goal?.name || !state.goal?.active;
        if (changed && msg.active) state.startLength = 0;
        state.goal = msg;
      } else if (topic === 'events') {
        if (msg.events.length) state.lastEvent = msg.events[msg.events.length - 1];
      } else if (topic === 'pose') {
        state.pose = msg.pose;
        view.redraw();
      } else if (topic === 'path') {
        state.path = msg.poses;
        view.redraw();
      } else if (topic === 'door') {
        if (!msg.available) {
          $('#door-note').textContent = 'Not available yet: door detection is not in this version.';
          $('#door').classList.add('unavailable');
        } else {
          $('#door-note').textContent = doorWords(msg);
        }
      }
      render();
    },
    onBinary(topic, header, payload) {
      if (topic === 'map') live.addTile(header, payload);
    },
  }, { throttleMs: { status: 250, pose: 100 } });
}

main();
