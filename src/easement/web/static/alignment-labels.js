// easement web page, Alignment view: placing text on a drawing — labels that avoid each other and the lines,
// positions spread apart, tick decimals and a round scale-bar length.

/** Positions (sorted, px) moved apart to at least `gap`, each cluster centred on its mean. */
export function spread(positions, gap) {
  const out = positions.slice();
  for (let round = 0; round < positions.length; round++) {
    const moved = out.slice();
    let start = 0;
    for (let i = 1; i <= positions.length; i++) {
      if (i < positions.length && moved[i] - moved[i - 1] < gap - 1e-9) continue;
      const count = i - start;
      if (count > 1) {
        const centre = positions.slice(start, i).reduce((a, b) => a + b, 0) / count;
        for (let j = start; j < i; j++) moved[j] = centre + gap * (j - start - 0.5 * (count - 1));
      }
      start = i;
    }
    if (moved.every((v, i) => v === out[i])) break;
    moved.forEach((v, i) => { out[i] = v; });
  }
  return out;
}

/** Place labels (boxes in px) where they overlap neither each other nor the drawing's points. */
export class LabelPlacer {
  constructor(bounds, cell = 16) {
    this.bounds = bounds;
    this.cell = cell;
    this.grid = new Map();
    this.boxes = [];
  }

  /** An obstacle point (px); segments are added as points every few px. */
  addPoint(x, y) {
    const key = `${Math.floor(x / this.cell)},${Math.floor(y / this.cell)}`;
    if (!this.grid.has(key)) this.grid.set(key, []);
    this.grid.get(key).push([x, y]);
  }

  /** A polyline obstacle; only its segments near the bounds count (a zoomed plan reaches far outside them). */
  addPolyline(points, step = 5) {
    const b = this.bounds, m = 20;
    for (let i = 0; i < points.length; i++) {
      const [x, y] = points[i];
      const [u, v] = i + 1 < points.length ? points[i + 1] : [x, y];
      if (Math.max(x, u) < b.x0 - m || Math.min(x, u) > b.x1 + m || Math.max(y, v) < b.y0 - m
        || Math.min(y, v) > b.y1 + m) continue;
      this.addPoint(x, y);
      if (i + 1 < points.length) {
        const count = Math.floor(Math.hypot(u - x, v - y) / step);
        for (let j = 1; j < count; j++) this.addPoint(x + (u - x) * j / count, y + (v - y) * j / count);
      }
    }
  }

  addBox(box) { this.boxes.push(box); }

  cost(box) {
    const b = this.bounds;
    if (box.x0 < b.x0 + 2 || box.x1 > b.x1 - 2 || box.y0 < b.y0 + 2 || box.y1 > b.y1 - 2) return Infinity;
    let cost = 0;
    for (const other of this.boxes) {
      if (box.x0 < other.x1 + 3 && other.x0 < box.x1 + 3 && box.y0 < other.y1 + 2 && other.y0 < box.y1 + 2) cost += 100;
    }
    const m = 3;
    for (let cx = Math.floor((box.x0 - m) / this.cell); cx <= Math.floor((box.x1 + m) / this.cell); cx++) {
      for (let cy = Math.floor((box.y0 - m) / this.cell); cy <= Math.floor((box.y1 + m) / this.cell); cy++) {
        for (const [x, y] of this.grid.get(`${cx},${cy}`) || []) {
          if (x > box.x0 - m && x < box.x1 + m && y > box.y0 - m && y < box.y1 + m) cost += 1;
        }
      }
    }
    return cost;
  }

  /** The first candidate box that collides with nothing, else the least colliding one; it is kept. */
  place(candidates) {
    let best = null, bestCost = Infinity;
    for (const box of candidates) {
      const c = this.cost(box);
      if (c < bestCost) { best = box; bestCost = c; }
      if (c === 0) break;
    }
    if (best) this.boxes.push(best);
    return best;
  }
}

/** The decimals that tell equally spaced ticks apart (0 for 100, 1 for 2.5, 2 for 0.25, ...). */
export function tickDecimals(ticks) {
  const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : 1;
  for (let d = 0; d < 4; d++) if (Math.abs(Math.round(step * 10 ** d) - step * 10 ** d) < 1e-6) return d;
  return 4;
}

export const textWidth = (text, size = 11) => text.length * size * 0.6 + 6;
export const niceLength = (target) => {
  const power = Math.pow(10, Math.floor(Math.log10(target)));
  return [1, 2, 5, 10].map((f) => f * power).filter((v) => v <= target).pop() || power;
};

