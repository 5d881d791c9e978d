// The map edit operations of the API (POST /api/v1/maps/{map}/versions), applied in the browser
// to preview them the way the server will: world coordinates in metres, cells by floor().

import { FREE, OCCUPIED, UNKNOWN } from './grid.js';

const VALUE = { free: FREE, occupied: OCCUPIED, unknown: UNKNOWN };

function cellIndex(geo, x, y) {
  return [Math.floor((x - geo.origin[0]) / geo.resolution), Math.floor((y - geo.origin[1]) / geo.resolution)];
}

function set(geo, cells, col, row, v) {
  if (col < 0 || row < 0 || col >= geo.width || row >= geo.height) return;
  cells[(geo.height - 1 - row) * geo.width + col] = v;
}

// Every cell a straight line between two cells passes through (Bresenham).
export function cellsOnLine([x0, y0], [x1, y1], visit) {
  const dx = Math.abs(x1 - x0), dy = -Math.abs(y1 - y0);
  const sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  let err = dx + dy;
  for (;;) {
    visit(x0, y0);
    if (x0 === x1 && y0 === y1) return;
    const e2 = 2 * err;
    if (e2 >= dy) { err += dy; x0 += sx; }
    if (e2 <= dx) { err += dx; y0 += sy; }
  }
}

export function pointInPolygon(points, x, y) {
  let inside = false;
  for (let i = 0, j = points.length - 1; i < points.length; j = i++) {
    const [xi, yi] = points[i], [xj, yj] = points[j];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

export function applyEdit(geo, cells, op) {
  const v = VALUE[op.value];
  const res = geo.resolution;
  if (op.shape === 'cells') {
    for (const [c, r] of op.cells) set(geo, cells, c, r, v);
  } else if (op.shape === 'line') {
    const [ax, ay] = op.from, [bx, by] = op.to;
    const len = Math.hypot(bx - ax, by - ay);
    const n = len > 0 ? [-(by - ay) / len, (bx - ax) / len] : [0, 1];
    const k = Math.ceil((op.width_m || 0) / 2 / res);
    for (let s = -k; s <= k; s++) {
      const ox = n[0] * s * res, oy = n[1] * s * res;
      cellsOnLine(cellIndex(geo, ax + ox, ay + oy), cellIndex(geo, bx + ox, by + oy),
        (c, r) => set(geo, cells, c, r, v));
    }
  } else if (op.shape === 'rectangle') {
    const [c0, r0] = cellIndex(geo, Math.min(op.min[0], op.max[0]), Math.min(op.min[1], op.max[1]));
    const [c1, r1] = cellIndex(geo, Math.max(op.min[0], op.max[0]), Math.max(op.min[1], op.max[1]));
    for (let r = Math.max(0, r0); r <= Math.min(geo.height - 1, r1); r++) {
      for (let c = Math.max(0, c0); c <= Math.min(geo.width - 1, c1); c++) set(geo, cells, c, r, v);
    }
  } else if (op.shape === 'polygon') {
    const xs = op.points.map((p) => p[0]), ys = op.points.map((p) => p[1]);
    const [c0, r0] = cellIndex(geo, Math.min(...xs), Math.min(...ys));
    const [c1, r1] = cellIndex(geo, Math.max(...xs), Math.max(...ys));
    for (let r = Math.max(0, r0); r <= Math.min(geo.height - 1, r1); r++) {
      for (let c = Math.max(0, c0); c <= Math.min(geo.width - 1, c1); c++) {
        const x = geo.origin[0] + (c + 0.5) * res, y = geo.origin[1] + (r + 0.5) * res;
        if (pointInPolygon(op.points, x, y)) set(geo, cells, c, r, v);
      }
    }
  }
}

// The API cells a round brush of `radius_m` covers along a stroke of world points.
export function brushCells(geo, points, radiusM) {
  const seen = new Set();
  const out = [];
  const rc = Math.max(0, Math.round(radiusM / geo.resolution - 0.5));
  const stamp = (c, r) => {
    for (let dr = -rc; dr <= rc; dr++) {
      for (let dc = -rc; dc <= rc; dc++) {
        if (dc * dc + dr * dr > rc * rc + rc) continue;
        const cc = c + dc, rr = r + dr;
        if (cc < 0 || rr < 0 || cc >= geo.width || rr >= geo.height) continue;
        const key = rr * geo.width + cc;
        if (!seen.has(key)) { seen.add(key); out.push([cc, rr]); }
      }
    }
  };
  for (let i = 0; i < points.length; i++) {
    const a = cellIndex(geo, ...points[Math.max(0, i - 1)]);
    const b = cellIndex(geo, ...points[i]);
    cellsOnLine(a, b, stamp);
  }
  return out;
}
