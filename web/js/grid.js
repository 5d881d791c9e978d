// Occupancy grids and costmaps as the browser holds them: one byte per cell, rows stored top
// (largest y) first like the map image, so a row of the array is a row of the canvas.
// World (x, y) in metres maps to image coordinates (u, v) in cells: u = (x - ox) / res,
// v = height - (y - oy) / res. Cell (col, row) of the API has row counted from the bottom.

export const FREE = 0;
export const OCCUPIED = 100;
export const UNKNOWN = -1;

export class Geometry {
  constructor(width, height, resolution, origin) {
    this.width = width;
    this.height = height;
    this.resolution = resolution;
    this.origin = origin;  // [x, y] of the lower-left corner, m
  }
  toImage(x, y) {
    return [(x - this.origin[0]) / this.resolution, this.height - (y - this.origin[1]) / this.resolution];
  }
  toWorld(u, v) {
    return [this.origin[0] + u * this.resolution, this.origin[1] + (this.height - v) * this.resolution];
  }
  // The API's cell [col, row-from-bottom] of image coordinates; null outside the grid.
  cellOf(u, v) {
    const col = Math.floor(u);
    const row = this.height - 1 - Math.floor(v);
    if (col < 0 || row < 0 || col >= this.width || row >= this.height) return null;
    return [col, row];
  }
  same(other) {
    return other && other.width === this.width && other.height === this.height &&
      other.resolution === this.resolution && other.origin[0] === this.origin[0] &&
      other.origin[1] === this.origin[1];
  }
}

// Decodes a PNG (or any image the browser reads) into its gray levels, one byte per pixel.
export async function decodeGray(blob) {
  const bitmap = await createImageBitmap(blob);
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const ctx = canvas.getContext('2d', { willReadFrequently: true });
  ctx.drawImage(bitmap, 0, 0);
  const rgba = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
  const gray = new Uint8Array(bitmap.width * bitmap.height);
  for (let i = 0; i < gray.length; i++) gray[i] = rgba[i * 4];
  return { width: bitmap.width, height: bitmap.height, gray };
}

// A map_server trinary image (0 occupied, 254 free, 205 unknown) as cell values.
export function cellsFromTrinary(gray) {
  const cells = new Int8Array(gray.length);
  for (let i = 0; i < gray.length; i++) {
    const g = gray[i];
    cells[i] = g <= 50 ? OCCUPIED : g >= 250 ? FREE : UNKNOWN;
  }
  return cells;
}

// Costmap bytes (0 free .. 252 graded, 253 inscribed, 254 lethal, 255 unknown) as cell values:
// what a saved map keeps of the chair's costmap.
export function cellsFromCosts(costs) {
  const cells = new Int8Array(costs.length);
  for (let i = 0; i < costs.length; i++) {
    const c = costs[i];
    cells[i] = c === 255 ? UNKNOWN : c === 254 ? OCCUPIED : FREE;
  }
  return cells;
}

const CELL_RGB = { [FREE]: [250, 250, 247], [OCCUPIED]: [30, 32, 38], [UNKNOWN]: [170, 176, 186] };

export function paintCells(image, cells) {
  const d = image.data;
  for (let i = 0; i < cells.length; i++) {
    const rgb = CELL_RGB[cells[i]] || CELL_RGB[UNKNOWN];
    d[i * 4] = rgb[0];
    d[i * 4 + 1] = rgb[1];
    d[i * 4 + 2] = rgb[2];
    d[i * 4 + 3] = 255;
  }
}

// One colour per cost: free white, graded costs from pale to deep blue, inscribed violet,
// lethal near-black, unknown grey.
export const COST_RGBA = (() => {
  const lut = new Uint8ClampedArray(256 * 4);
  for (let c = 0; c < 256; c++) {
    let rgba;
    if (c === 0) rgba = [250, 250, 247, 255];
    else if (c <= 252) {
      const t = c / 252;
      rgba = [Math.round(235 - 150 * t), Math.round(240 - 120 * t), 255, 255];
    } else if (c === 253) rgba = [150, 110, 220, 255];
    else if (c === 254) rgba = [30, 32, 38, 255];
    else rgba = [170, 176, 186, 255];
    lut.set(rgba, c * 4);
  }
  return lut;
})();

// Writes a costmap tile (rows bottom first, as the server sends them) into an RGBA image
// whose rows are top first.
export function blitCostTile(image, imageHeight, tile, costs, lut = COST_RGBA) {
  const d = image.data;
  const w = image.width;
  for (let y = 0; y < tile.height; y++) {
    const row = imageHeight - 1 - (tile.y + y);
    for (let x = 0; x < tile.width; x++) {
      const c = costs[y * tile.width + x];
      d.set(lut.subarray(c * 4, c * 4 + 4), (row * w + tile.x + x) * 4);
    }
  }
}

// A binary map_server PGM (P5) of cell values in trinary mode.
export function encodePgm(width, height, cells) {
  const header = new TextEncoder().encode(`P5\n${width} ${height}\n255\n`);
  const out = new Uint8Array(header.length + width * height);
  out.set(header, 0);
  for (let i = 0; i < cells.length; i++) {
    out[header.length + i] = cells[i] === OCCUPIED ? 0 : cells[i] === FREE ? 254 : 205;
  }
  return out;
}

export function mapServerYaml(imageName, resolution, origin) {
  return `image: ${imageName}\nmode: trinary\nresolution: ${resolution}\n` +
    `origin: [${origin[0]}, ${origin[1]}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n`;
}

export function bytesToBase64(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  }
  return btoa(s);
}
