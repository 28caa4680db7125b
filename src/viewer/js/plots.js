// The plots of the paper's Figs. 5-7 against time, one cursor at the timeline's time;
// clicking a plot seeks. Two runs are overlaid (the second dashed).

const PANELS = [
  { title: 'Force in f1 [N] (thin: reference)', series: [['Fx', '#d32f2f', 'F_x'], ['Fy', '#388e3c', 'F_y'],
    ['Fz', '#1565c0', 'F_z']], references: true },
  { title: 'Tilt of the button axis [deg]', series: [['tilt_deg', '#6d4c41', 'tilt']] },
  { title: 'ZYZ read-out of Q [deg]', series: [['phi_deg', '#d32f2f', 'φ'], ['theta_deg', '#388e3c', 'θ'],
    ['psi_deg', '#1565c0', 'ψ']] },
  { title: 'Angular velocity about the button axis (redundant) [rad/s]',
    series: [['omega_redundant', '#8e24aa', 'ω']] },
];
const DASH = [[], [6, 4]];
const MARGIN = { left: 48, right: 10, top: 16, bottom: 14 };

export class Plots {
  constructor(runs, container, duration, onSeek) {
    this.runs = runs;
    this.duration = duration;
    this.panels = PANELS.map((panel) => {
      const cell = document.createElement('div');  // sized by the grid; the canvas fills it
      cell.className = 'plot-cell';
      const canvas = document.createElement('canvas');
      canvas.className = 'plot';
      // The cursor: an element over the canvas, moved by a transform, so that a frame of
      // the playback redraws no plot (and lays nothing out).
      const cursor = document.createElement('div');
      cursor.className = 'plot-cursor';
      cursor.style.top = `${MARGIN.top}px`;
      cursor.style.bottom = `${MARGIN.bottom}px`;
      cell.append(canvas, cursor);
      container.appendChild(cell);
      canvas.addEventListener('click', (e) => {
        const r = canvas.getBoundingClientRect();
        onSeek(this.timeAt((e.clientX - r.left) * canvas.width / r.width));
      });
      return { ...panel, canvas, cursor, drawn: false };
    });
    this.time = 0;
  }

  x(t) { return MARGIN.left + (t / this.duration) * (this.width - MARGIN.left - MARGIN.right); }
  timeAt(px) {
    return Math.min(this.duration, Math.max(0, (px - MARGIN.left) / (this.width - MARGIN.left - MARGIN.right)
      * this.duration));
  }

  resize() {
    for (const p of this.panels) {
      p.canvas.width = Math.max(100, p.canvas.clientWidth);
      p.canvas.height = Math.max(60, p.canvas.clientHeight);
      this.width = p.canvas.width;
      this.drawCurves(p);
      p.drawn = true;
    }
    this.draw(this.time);
  }

  // The panel's curves, drawn once per size (the cursor moves over them).
  drawCurves(panel) {
    const { width, height } = panel.canvas;
    const g = panel.canvas.getContext('2d', { willReadFrequently: true });
    let lo = Infinity, hi = -Infinity;
    const curves = [];
    this.runs.forEach((run, k) => {
      for (const [name, color, label] of panel.series) {
        const y = run.values[name];
        if (!y) continue;
        curves.push({ run, k, y, color, label });
        for (let i = 0; i < run.rows; ++i) if (Number.isFinite(y[i])) { lo = Math.min(lo, y[i]); hi = Math.max(hi, y[i]); }
      }
      if (panel.references) curves.push(...this.referenceCurves(run, k));
    });
    for (const c of curves) if (c.reference) for (const v of c.y) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    const empty = !(hi >= lo);  // e.g. the tilt of a run on a robot: only a simulation knows it
    if (empty) { lo = -1; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    const pad = 0.06 * (hi - lo);
    lo -= pad; hi += pad;
    const Y = (v) => MARGIN.top + (hi - v) / (hi - lo) * (height - MARGIN.top - MARGIN.bottom);
    g.fillStyle = '#fff';
    g.fillRect(0, 0, width, height);
    g.strokeStyle = '#e3e5e8';
    g.fillStyle = '#555';
    g.font = '10px sans-serif';
    g.lineWidth = 1;
    for (let k = 0; k <= 4; ++k) {
      const v = lo + (hi - lo) * k / 4, yy = Y(v);
      g.beginPath(); g.moveTo(MARGIN.left, yy); g.lineTo(width - MARGIN.right, yy); g.stroke();
      g.fillText(v.toFixed(Math.abs(hi - lo) < 1 ? 3 : 1), 2, yy + 3);
    }
    for (const c of curves) {
      g.strokeStyle = c.color;
      g.lineWidth = c.reference ? 1 : 1.4;
      g.setLineDash(c.reference ? [2, 3] : DASH[c.k]);
      g.globalAlpha = c.k ? 0.75 : 1;
      g.beginPath();
      this.trace(g, c.run.t, c.y, c.run.rows, Y);
      g.stroke();
    }
    g.setLineDash([]);
    g.globalAlpha = 1;
    g.fillStyle = '#222';
    g.font = '11px sans-serif';
    g.fillText(panel.title, MARGIN.left, 11);
    if (empty) g.fillText('not in the log (a run on a robot: only a simulation knows it)', MARGIN.left + 10, height / 2);
    let lx = width - MARGIN.right;
    for (const [, color, label] of [...panel.series].reverse()) {
      lx -= g.measureText(label).width + 22;
      g.fillStyle = color;
      g.fillRect(lx, 5, 12, 3);
      g.fillStyle = '#222';
      g.fillText(label, lx + 15, 11);
    }
  }

  // The curve y(t) as a path, a few points per pixel column: the column's first, lowest,
  // highest and last sample (the line drawn through all of them covers the same pixels, and
  // a 250 Hz log has several samples per column). A NaN lifts the pen.
  trace(g, t, y, rows, Y) {
    let pen = false, column = NaN, lo = 0, hi = 0, iLo = 0, iHi = 0, last = 0;
    const flush = () => {  // the column's extremes in the order they came, then its last sample
      if (!pen) return;
      if (iLo < iHi) { g.lineTo(column, Y(lo)); g.lineTo(column, Y(hi)); }
      else if (iHi < iLo) { g.lineTo(column, Y(hi)); g.lineTo(column, Y(lo)); }
      g.lineTo(column, Y(last));
    };
    for (let i = 0; i < rows; ++i) {
      const v = y[i];
      if (!Number.isFinite(v)) {
        flush();
        pen = false;
        continue;
      }
      const px = Math.round(this.x(t[i]));
      if (!pen || px !== column) {
        flush();
        if (pen) g.lineTo(px, Y(v)); else g.moveTo(px, Y(v));
        pen = true;
        column = px;
        lo = hi = last = v;
        iLo = iHi = i;
        continue;
      }
      if (v < lo) { lo = v; iLo = i; }
      if (v > hi) { hi = v; iHi = i; }
      last = v;
    }
    flush();
  }

  // Per state, the task's force reference of the force-controlled directions (null: none).
  referenceCurves(run, k) {
    const refs = run.scene.force_references, states = run.scene.states;
    const index = new Map(states.map((s, i) => [s, i]));
    return PANELS[0].series.map(([, color], axis) => {
      const y = new Float64Array(run.rows);
      for (let i = 0; i < run.rows; ++i) {
        const s = index.get(run.state[i]);
        const r = s === undefined ? null : refs[s][axis];
        y[i] = r === null ? NaN : r;
      }
      return { run, k, y, color, reference: true };
    });
  }

  draw(t) {
    this.time = t;
    const x = `translateX(${this.x(t) - 0.5}px)`;
    for (const p of this.panels) if (p.drawn) p.cursor.style.transform = x;
  }
}
