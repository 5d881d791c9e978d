// A canvas that shows a grid image with pan and zoom: mouse wheel, two-finger pinch, right or
// middle drag, Space + drag, or the "pan" tool. One pixel per cell, no smoothing. Tools get
// single-pointer presses only: a second finger cancels the stroke in progress (a pinch never
// paints), and so does Escape.

export class MapView {
  // draw(ctx, view): paints the content with ctx already scaled to image coordinates.
  // overlay(ctx, view): paints in screen pixels after (markers, labels).
  // autoFit(): the image box to show until the user pans or zooms, or null.
  constructor(canvas, { draw, overlay, tool = null, autoFit = null } = {}) {
    this.autoFit = autoFit;
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.draw = draw;
    this.overlay = overlay;
    this.tool = tool;  // {down(u, v, ev), move(u, v, ev), up(u, v, ev), cancel(), hover(u, v)}
    this.scale = 1;
    this.tx = 0;
    this.ty = 0;
    this.contentSize = [1, 1];
    this.pointers = new Map();
    this.panMode = false;  // true: the primary button pans (the pan tool)
    this.spaceDown = false;
    this.stroke = false;
    this.userMoved = false;  // true once the user panned or zoomed: no more automatic fitting
    this.listen();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this.dpr = dpr;
    this.refit();
    if (!this.fitted) this.fitBox(0, 0, ...this.contentSize, 0.025);
    this.redraw();
  }

  // Shows autoFit()'s box, unless the user has moved the view.
  refit() {
    const box = this.userMoved ? null : this.autoFit?.();
    if (box) this.fitBox(...box);
    else this.redraw();
  }

  // Shows the whole content (width x height cells), centred.
  fit(width, height) {
    this.contentSize = [width, height];
    this.fitBox(0, 0, width, height, 0.025);
  }

  // Shows the image box [u0, v0] .. [u1, v1] (cells) whole, with a margin, centred.
  fitBox(u0, v0, u1, v1, margin = 0.08) {
    const w = this.canvas.width / this.dpr, h = this.canvas.height / this.dpr;
    if (w < 2 || h < 2 || u1 <= u0 || v1 <= v0) return;
    this.scale = Math.min(w / (u1 - u0), h / (v1 - v0)) * (1 - 2 * margin);
    this.tx = w / 2 - ((u0 + u1) / 2) * this.scale;
    this.ty = h / 2 - ((v0 + v1) / 2) * this.scale;
    this.fitted = true;
    this.redraw();
  }

  // Centres image point (u, v) at `scale` screen pixels per cell.
  focus(u, v, scale = this.scale) {
    const w = this.canvas.width / this.dpr, h = this.canvas.height / this.dpr;
    this.scale = scale;
    this.tx = w / 2 - u * scale;
    this.ty = h / 2 - v * scale;
    this.redraw();
  }

  toImage(sx, sy) {
    return [(sx - this.tx) / this.scale, (sy - this.ty) / this.scale];
  }
  toScreen(u, v) {
    return [u * this.scale + this.tx, v * this.scale + this.ty];
  }

  redraw() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      const { ctx, dpr } = this;
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.fillStyle = '#dfe3ea';
      ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
      ctx.imageSmoothingEnabled = false;
      ctx.setTransform(this.scale * dpr, 0, 0, this.scale * dpr, this.tx * dpr, this.ty * dpr);
      this.draw?.(ctx, this);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      this.overlay?.(ctx, this);
    });
  }

  zoomAt(sx, sy, factor) {
    this.userMoved = true;
    const s = Math.min(64, Math.max(0.05, this.scale * factor));
    const k = s / this.scale;
    this.tx = sx - (sx - this.tx) * k;
    this.ty = sy - (sy - this.ty) * k;
    this.scale = s;
    this.redraw();
  }

  local(ev) {
    const r = this.canvas.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }

  cancelStroke() {
    if (this.stroke) {
      this.stroke = false;
      this.tool?.cancel?.();
      this.redraw();
    }
  }

  listen() {
    const c = this.canvas;
    c.style.touchAction = 'none';
    c.addEventListener('contextmenu', (ev) => ev.preventDefault());
    c.addEventListener('wheel', (ev) => {
      ev.preventDefault();
      const [sx, sy] = this.local(ev);
      this.zoomAt(sx, sy, Math.exp(-ev.deltaY * 0.0015));
    }, { passive: false });
    window.addEventListener('keydown', (ev) => {
      if (ev.code === 'Space' && ev.target === document.body) { this.spaceDown = true; ev.preventDefault(); }
      if (ev.key === 'Escape') this.cancelStroke();
    });
    window.addEventListener('keyup', (ev) => { if (ev.code === 'Space') this.spaceDown = false; });

    c.addEventListener('pointerdown', (ev) => {
      c.setPointerCapture(ev.pointerId);
      const p = this.local(ev);
      this.pointers.set(ev.pointerId, p);
      if (this.pointers.size >= 2) {
        this.cancelStroke();  // a pinch never paints
        this.pinch = this.pinchState();
        return;
      }
      const panning = ev.button === 1 || ev.button === 2 || this.panMode || this.spaceDown || !this.tool;
      if (panning) {
        this.drag = { start: p, tx: this.tx, ty: this.ty };
        return;
      }
      if (ev.button === 0) {
        this.stroke = true;
        this.tool.down?.(...this.toImage(...p), ev);
        this.redraw();
      }
    });
    c.addEventListener('pointermove', (ev) => {
      const p = this.local(ev);
      if (!this.pointers.has(ev.pointerId)) {
        this.tool?.hover?.(...this.toImage(...p), ev);
        return;
      }
      this.pointers.set(ev.pointerId, p);
      if (this.pinch && this.pointers.size >= 2) {
        const now = this.pinchState();
        const k = now.dist / this.pinch.dist;
        this.zoomAt(now.cx, now.cy, k);
        this.tx += now.cx - this.pinch.cx;
        this.ty += now.cy - this.pinch.cy;
        this.pinch = now;
        this.redraw();
      } else if (this.drag) {
        this.userMoved = true;
        this.tx = this.drag.tx + p[0] - this.drag.start[0];
        this.ty = this.drag.ty + p[1] - this.drag.start[1];
        this.redraw();
      } else if (this.stroke) {
        this.tool.move?.(...this.toImage(...p), ev);
        this.redraw();
      }
    });
    const end = (ev, cancelled) => {
      if (!this.pointers.has(ev.pointerId)) return;
      const p = this.local(ev);
      this.pointers.delete(ev.pointerId);
      if (this.pointers.size < 2) this.pinch = null;
      if (this.pointers.size === 0) this.drag = null;
      if (this.stroke) {
        this.stroke = false;
        if (cancelled) this.tool.cancel?.();
        else this.tool.up?.(...this.toImage(...p), ev);
        this.redraw();
      }
    };
    c.addEventListener('pointerup', (ev) => end(ev, false));
    c.addEventListener('pointercancel', (ev) => end(ev, true));
  }

  pinchState() {
    const [a, b] = [...this.pointers.values()];
    return { dist: Math.max(1, Math.hypot(a[0] - b[0], a[1] - b[1])), cx: (a[0] + b[0]) / 2, cy: (a[1] + b[1]) / 2 };
  }
}

// The chair's footprint (ChairModel defaults: 1.07 m x 0.66 m, centred on the drive axle) and
// heading, in screen pixels, at world pose (x, y, yaw).
export function drawChair(ctx, view, geo, pose, { length = 1.07, width = 0.66, color = '#0a7d45' } = {}) {
  const [u, v] = geo.toImage(pose.x, pose.y);
  const [sx, sy] = view.toScreen(u, v);
  const px = view.scale / geo.resolution;  // screen pixels per metre
  ctx.save();
  ctx.translate(sx, sy);
  ctx.rotate(-pose.yaw);
  ctx.fillStyle = color + 'cc';
  ctx.strokeStyle = '#05391f';
  ctx.lineWidth = 2;
  const l = Math.max(length * px, 14), w = Math.max(width * px, 9);
  ctx.beginPath();
  ctx.rect(-l / 2, -w / 2, l, w);
  ctx.fill();
  ctx.stroke();
  ctx.beginPath();  // heading arrow
  ctx.moveTo(l / 2 + 8, 0);
  ctx.lineTo(l / 2 - 4, -w / 3);
  ctx.lineTo(l / 2 - 4, w / 3);
  ctx.closePath();
  ctx.fillStyle = '#05391f';
  ctx.fill();
  ctx.restore();
}
