// ROS map_server files for the browser tests: read a PGM and its YAML, and find a double wall
// (two parallel walls a few cells apart with free floor between, as SLAM leaves them).

import { readFileSync } from 'node:fs';

export function readPgm(path) {
  const bytes = readFileSync(path);
  const fields = [];
  let i = 0;
  while (fields.length < 4) {
    while (/\s/.test(String.fromCharCode(bytes[i]))) i++;
    if (bytes[i] === 0x23) { while (bytes[i] !== 0x0a) i++; continue; }  // comment
    let s = '';
    while (!/\s/.test(String.fromCharCode(bytes[i]))) s += String.fromCharCode(bytes[i++]);
    fields.push(s);
  }
  i++;  // the single whitespace after maxval
  if (fields[0] !== 'P5' || fields[3] !== '255') throw new Error(`${path}: not an 8-bit binary PGM`);
  const width = +fields[1], height = +fields[2];
  return { width, height, pixels: bytes.subarray(i, i + width * height) };
}

export function readYaml(path) {
  const text = readFileSync(path, 'utf8');
  const res = +/resolution:\s*([-\d.e]+)/.exec(text)[1];
  const o = /origin:\s*\[\s*([-\d.e]+)\s*,\s*([-\d.e]+)/.exec(text);
  return { resolution: res, origin: [+o[1], +o[2]] };
}

// The longest horizontal double wall: two walls (each a band of 2 rows with an occupied cell,
// pixel < 50, in every column) `gap` = 3..5 rows apart, with no occupied cell between them, over
// at least `minCells` columns in a row. Real SLAM walls are jagged, hence the bands. Returns
// {row, twinRow, c0, c1} (image rows and columns: the first wall at rows row..row+1, the
// second at twinRow..twinRow+1), or null.
export function findDoubleWall({ width, height, pixels }, minCells = 20) {
  const occ = (c, r) => pixels[r * width + c] < 50;
  const band = (c, r) => occ(c, r) || occ(c, r + 1);
  let best = null;
  for (let gap = 3; gap <= 5; gap++) {
    for (let r = 0; r + gap + 1 < height; r++) {
      let start = -1;
      for (let c = 0; c <= width; c++) {
        let ok = c < width && band(c, r) && band(c, r + gap);
        for (let k = 2; ok && k < gap; k++) ok = !occ(c, r + k);
        if (ok && start < 0) start = c;
        if (!ok && start >= 0) {
          const len = c - start;
          if (len >= minCells && (!best || len > best.c1 - best.c0 + 1)) best = { row: r, twinRow: r + gap, c0: start, c1: c - 1 };
          start = -1;
        }
      }
    }
  }
  return best;
}
