// The chair's global costmap as the WebSocket topic "map" sends it: PNG tiles of costs with
// the grid's geometry. Keeps one canvas (one pixel per cell) and the raw costs.

import { Geometry, COST_RGBA, blitCostTile, decodeGray } from './grid.js';

export class LiveMap {
  constructor(onChange) {
    this.onChange = onChange;
    this.geo = null;
    this.canvas = null;
    this.costs = null;  // rows bottom first, as the server's cells
    this.queue = Promise.resolve();
    this.pending = 0;  // tiles received but not drawn yet
  }

  // A binary "map" frame: {width, height, resolution, origin, tile: {x, y, width, height}}.
  addTile(header, payload) {
    this.pending++;
    this.queue = this.queue.then(async () => {
      const geo = new Geometry(header.width, header.height, header.resolution, header.origin);
      if (!geo.same(this.geo)) {
        this.geo = geo;
        this.canvas = new OffscreenCanvas(geo.width, geo.height);
        this.image = new ImageData(geo.width, geo.height);
        this.costs = new Uint8Array(geo.width * geo.height).fill(255);
      }
      const { gray } = await decodeGray(new Blob([payload], { type: 'image/png' }));
      const t = header.tile;
      for (let y = 0; y < t.height; y++) {
        this.costs.set(gray.subarray(y * t.width, (y + 1) * t.width), (t.y + y) * geo.width + t.x);
      }
      blitCostTile(this.image, geo.height, t, gray, COST_RGBA);
      this.canvas.getContext('2d').putImageData(this.image, 0, 0);
      this.version = header.version;
    }).catch((e) => console.error('map tile', e)).finally(() => {
      this.pending--;
      if (this.geo) this.onChange?.(this);
    });
  }

  // The image box [u0, v0, u1, v1] of the walls (lethal cells): what is worth showing.
  wallBounds() {
    const { width, height } = this.geo;
    let u0 = width, v0 = height, u1 = 0, v1 = 0;
    for (let i = 0; i < this.costs.length; i++) {
      if (this.costs[i] !== 254) continue;
      const c = i % width, r = height - 1 - Math.floor(i / width);
      u0 = Math.min(u0, c); u1 = Math.max(u1, c + 1); v0 = Math.min(v0, r); v1 = Math.max(v1, r + 1);
    }
    return u1 > u0 ? [u0, v0, u1, v1] : [0, 0, width, height];
  }

  // Cost rows top first (as an image), for saving the map.
  costsTopFirst() {
    const { width, height } = this.geo;
    const out = new Uint8Array(width * height);
    for (let r = 0; r < height; r++) {
      out.set(this.costs.subarray((height - 1 - r) * width, (height - r) * width), r * width);
    }
    return out;
  }
}
