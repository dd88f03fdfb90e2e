// The 2-D scatter plot of an embedding: points coloured by group (motion), each group's points
// joined in time order; hovering or clicking a point picks it (onpick(index)).
export class Plot {
  constructor(pane, points, groups, colors) {
    this.pane = pane;
    this.points = points;
    this.groups = groups;
    this.colors = colors.map((c) => `#${c.toString(16).padStart(6, '0')}`);
    this.canvas = document.createElement('canvas');
    pane.appendChild(this.canvas);
    this.current = -1;
    this.pinned = false;
    this.onpick = null;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const [x, y] of points) {
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
    this.range = { x0, x1, y0, y1 };
    this.canvas.addEventListener('pointermove', (e) => { if (!this.pinned) this.pick(e); });
    this.canvas.addEventListener('click', (e) => { this.pinned = false; this.pick(e); this.pinned = true; });
    new ResizeObserver(() => this.draw()).observe(pane);
  }

  // Screen position of point i (equal scales on both axes, 40 px margin).
  toScreen(i) {
    const { x0, x1, y0, y1 } = this.range;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight, m = 40;
    const s = Math.min((w - 2 * m) / Math.max(x1 - x0, 1e-12), (h - 2 * m) / Math.max(y1 - y0, 1e-12));
    const cx = w / 2, cy = h / 2, mx = (x0 + x1) / 2, my = (y0 + y1) / 2;
    const [x, y] = this.points[i];
    return [cx + (x - mx) * s, cy - (y - my) * s];
  }

  pick(e) {
    const r = this.canvas.getBoundingClientRect();
    const px = e.clientX - r.left, py = e.clientY - r.top;
    let best = -1, bestD = 12 * 12;
    for (let i = 0; i < this.points.length; ++i) {
      const [x, y] = this.toScreen(i);
      const d = (x - px) ** 2 + (y - py) ** 2;
      if (d < bestD) { bestD = d; best = i; }
    }
    if (best >= 0 && best !== this.current && this.onpick) this.onpick(best);
  }

  highlight(i) {
    this.current = i;
    this.draw();
  }

  draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = this.pane.clientWidth, h = this.pane.clientHeight;
    this.canvas.width = Math.max(1, Math.round(w * dpr));
    this.canvas.height = Math.max(1, Math.round(h * dpr));
    this.canvas.style.width = `${w}px`;
    this.canvas.style.height = `${h}px`;
    const g = this.canvas.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, w, h);
    g.strokeStyle = '#e4e4e0';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(0, h / 2); g.lineTo(w, h / 2); g.moveTo(w / 2, 0); g.lineTo(w / 2, h);
    g.stroke();
    this.groups.forEach((grp, gi) => {
      g.strokeStyle = this.colors[gi];
      g.globalAlpha = 0.45;
      g.beginPath();
      for (let i = grp.start; i < grp.start + grp.count; ++i) {
        const [x, y] = this.toScreen(i);
        if (i === grp.start) g.moveTo(x, y); else g.lineTo(x, y);
      }
      g.stroke();
      g.globalAlpha = 1;
      g.fillStyle = this.colors[gi];
      for (let i = grp.start; i < grp.start + grp.count; ++i) {
        const [x, y] = this.toScreen(i);
        g.beginPath();
        g.arc(x, y, 3, 0, 2 * Math.PI);
        g.fill();
      }
    });
    if (this.current >= 0) {
      const [x, y] = this.toScreen(this.current);
      g.strokeStyle = '#111';
      g.lineWidth = 2;
      g.beginPath();
      g.arc(x, y, 7, 0, 2 * Math.PI);
      g.stroke();
    }
    g.fillStyle = '#666';
    g.font = '12px system-ui, sans-serif';
    g.fillText('MDS 1 →', w - 70, h / 2 - 6);
    g.fillText('MDS 2 ↑', w / 2 + 6, 14);
  }
}
