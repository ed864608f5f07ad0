// The interactive part of a quadsmc report.html (docs/outputs.md, "report.html"): time-series
// charts drawn with uPlot, one per signal, every controller on each; linked time cursors and
// zoom; controllers toggled on and off; a rotatable 3-D trajectory view. The data are the
// JSON in <script id="report-data">, written by tools/plot/interactive.py: float32 arrays in
// base64, min/max-decimated for display (the CSV files keep the full resolution). The shared
// helpers are page.js's.
(function () {
  "use strict";

  const { decode, fmt, button, chartWidth } = window.quadsmcPage;
  const data = window.quadsmcPage.data();
  const CHART_HEIGHT = 170;
  const REFERENCE_COLOR = "#000000";
  const ONSET_COLOR = "#7f7f7f";
  // A diverged run is clipped to the completed runs' range plus this share of it when it goes
  // more than one span beyond (as the static figures do: tools/plot/figures.py).
  const CLIP_MARGIN = 0.15;

  const time = data.time ? decode(data.time) : [];
  const runByName = {};
  data.runs.forEach((r) => { runByName[r.name] = r; });
  const shown = {};
  data.runs.forEach((r) => { shown[r.name] = true; });
  const charts = [];  // {u, lines}
  let syncing = false;
  let cursorTime = null;

  // ---------------------------------------------------------------------------------------
  // Controls: one checkbox per controller, time windows, the reading guide.

  const controls = document.getElementById("controls");
  function setTimeWindow(min, max) {
    if (!charts.length) return;
    syncing = true;
    charts.forEach((c) => c.u.setScale("x", { min: min, max: max }));
    syncing = false;
  }
  const tMin = time.length ? time[0] : 0;
  const tMax = time.length ? time[time.length - 1] : 1;

  controls.append(window.quadsmcPage.toggles(data.runs.map((r) => ({
    name: r.name, color: r.color,
    note: r.diverged ? " (diverged" + (r.divergence_time != null ?
      " at " + fmt(r.divergence_time, 4) + " s" : "") + ")" : "",
  })), (name, on) => setController(name, on)));
  const windows = document.createElement("span");
  windows.className = "windows";
  windows.append(button("whole run", () => setTimeWindow(tMin, tMax)));
  if (data.zoom) {
    windows.append(button("Fig. 6 zoom " + data.zoom[0] + "–" + data.zoom[1] + " s",
                          () => setTimeWindow(data.zoom[0], data.zoom[1])));
  }
  if (data.onset != null) {
    windows.append(button("onset ± 3 s", () => setTimeWindow(Math.max(tMin, data.onset - 3),
                                                              Math.min(tMax, data.onset + 3))));
  }
  controls.append(windows);
  const hint = document.createElement("span");
  hint.className = "hint";
  hint.textContent = "drag: zoom in time · shift + drag: pan · double-click: whole run · " +
    "the cursor is shared by every chart" +
    (data.decimated ? " · display: min and max of every " + data.bucket +
      " samples (full resolution in the CSV files)" : "");
  controls.append(hint);

  // ---------------------------------------------------------------------------------------
  // Time-series charts.

  function visibleRange(u) {
    // The indices of the x window, then the y range of the shown lines in it: references and
    // completed runs decide; a diverged run widens it unless it goes far beyond.
    const xs = u.data[0];
    const lo = u.scales.x.min, hi = u.scales.x.max;
    let i0 = 0, i1 = xs.length - 1;
    while (i0 < i1 && xs[i0] < lo) i0++;
    while (i1 > i0 && xs[i1] > hi) i1--;
    let kMin = Infinity, kMax = -Infinity, wMin = Infinity, wMax = -Infinity;
    for (let s = 1; s < u.series.length; s++) {
      if (!u.series[s].show) continue;
      const wild = u.series[s]._wild;
      const ys = u.data[s];
      for (let i = i0; i <= i1; i++) {
        const v = ys[i];
        if (v == null) continue;
        if (wild) { if (v < wMin) wMin = v; if (v > wMax) wMax = v; }
        else { if (v < kMin) kMin = v; if (v > kMax) kMax = v; }
      }
    }
    if (kMin === Infinity) { kMin = wMin; kMax = wMax; wMin = Infinity; wMax = -Infinity; }
    if (kMin === Infinity) return [0, 1];
    let span = kMax - kMin;
    // A flat line (a constant gain, a zero reference) gets a span its tick labels can show.
    const floor = 1e-6 * Math.max(Math.abs(kMin), Math.abs(kMax), 1e-3);
    if (!(span > floor)) {
      const pad = Math.max(0.1 * Math.abs(kMax), 1e-3);
      return [kMin - pad, kMax + pad];
    }
    if (wMin !== Infinity) {
      if (wMin >= kMin - span && wMax <= kMax + span) {
        kMin = Math.min(kMin, wMin);
        kMax = Math.max(kMax, wMax);
        span = kMax - kMin;
      } else {
        return [kMin - CLIP_MARGIN * span, kMax + CLIP_MARGIN * span];
      }
    }
    return [kMin - 0.05 * span, kMax + 0.05 * span];
  }

  function onsetPlugin() {
    return {
      hooks: {
        draw: [(u) => {
          if (data.onset == null) return;
          const x = u.valToPos(data.onset, "x", true);
          if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) return;
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = ONSET_COLOR;
          ctx.setLineDash([4, 3]);
          ctx.lineWidth = 1;
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.restore();
        }],
      },
    };
  }

  function panPlugin() {
    // shift + drag moves the time window of every chart (uPlot's own drag zooms).
    return {
      hooks: {
        ready: [(u) => {
          u.over.addEventListener("mousedown", (e) => {
            if (!e.shiftKey) return;
            e.stopPropagation();
            e.preventDefault();
            const x0 = e.clientX;
            const min0 = u.scales.x.min, max0 = u.scales.x.max;
            const perPx = (max0 - min0) / u.over.getBoundingClientRect().width;
            const move = (m) => {
              const dt = (m.clientX - x0) * perPx;
              setTimeWindow(min0 - dt, max0 - dt);
            };
            const up = () => {
              window.removeEventListener("mousemove", move);
              window.removeEventListener("mouseup", up);
            };
            window.addEventListener("mousemove", move);
            window.addEventListener("mouseup", up);
          }, true);
        }],
      },
    };
  }

  function makeChart(container, spec) {
    const series = [{ label: "t [s]", value: (u, v) => (v == null ? "–" : v.toFixed(3)) }];
    const columns = [time];
    const lines = [];
    spec.lines.forEach((line) => {
      const run = line.run ? runByName[line.run] : null;
      const color = run ? run.color : REFERENCE_COLOR;
      let dash = [];
      if (line.reference) dash = run ? [1.5, 2.5] : [2, 3];
      else if (run && run.dash.length) dash = run.dash.map((d) => d * 1.6);
      series.push({
        label: line.label,
        stroke: color,
        width: line.reference ? 1 : 1.3,
        dash: dash,
        points: { show: false },
        spanGaps: false,
        show: run ? shown[run.name] : true,
        value: (u, v) => fmt(v, 5),
        _wild: !!(run && run.diverged && !line.reference),
      });
      columns.push(decode(line.values));
      lines.push(line);
    });
    const opts = {
      title: spec.title,
      width: chartWidth(container),
      height: CHART_HEIGHT,
      plugins: [onsetPlugin(), panPlugin()],
      cursor: { sync: { key: "quadsmc-t", setSeries: false }, drag: { x: true, y: false } },
      scales: { x: { time: false }, y: { range: (u) => visibleRange(u) } },
      axes: [{ size: 30 }, { size: 56 }],
      series: series,
      hooks: {
        setScale: [(u, key) => {
          if (key !== "x" || syncing) return;
          syncing = true;
          charts.forEach((c) => {
            if (c.u !== u) c.u.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
          });
          syncing = false;
        }],
        setCursor: [(u) => {
          const i = u.cursor.idx;
          const t = i == null ? null : u.data[0][i];
          if (t !== cursorTime) {
            cursorTime = t;
            trajectory.draw();
          }
        }],
      },
    };
    const u = new uPlot(opts, columns, container);
    window.quadsmcPage.fitWidth(u, container, CHART_HEIGHT);
    charts.push({ u: u, lines: lines, container: container });
  }

  function setController(name, on) {
    shown[name] = on;
    charts.forEach((c) => {
      c.lines.forEach((line, k) => {
        if (line.run === name) c.u.setSeries(k + 1, { show: on });
      });
      c.u.redraw(true, true);
    });
    trajectory.draw();
  }

  // ---------------------------------------------------------------------------------------
  // The trajectory: an orthographic 3-D view, dragged to rotate; top and side views.

  const trajectory = (function () {
    const host = document.getElementById("trajectory-view");
    const traj = data.trajectory;
    if (!traj) return { draw: () => {} };
    const title = document.createElement("div");
    title.className = "traj-title";
    title.textContent = "Trajectory: reference (black, dotted) and flown paths; o start, " +
      "× where a run diverged; drag to rotate. The box fits the reference and the completed " +
      "runs: a diverged run's points beyond it are not drawn.";
    const bar = document.createElement("div");
    bar.className = "traj-bar";
    const canvas = document.createElement("canvas");
    canvas.className = "trajectory";
    host.append(title, bar, canvas);
    const view = { az: -0.95, el: 0.42 };
    bar.append(button("3-D", () => { view.az = -0.95; view.el = 0.42; draw(); }),
               button("top view (x-y)", () => { view.az = 0; view.el = Math.PI / 2; draw(); }),
               button("side view (x-z)", () => { view.az = 0; view.el = 0; draw(); }));
    const ref = traj.reference ? traj.reference.map(decode) : null;
    const paths = {};
    Object.keys(traj.runs).forEach((name) => { paths[name] = traj.runs[name].map(decode); });
    const box = traj.box;

    function norm(v, k) { return (2 * (v - box[k][0])) / (box[k][1] - box[k][0]) - 1; }
    function inside(x, y, z) {
      return x >= box[0][0] && x <= box[0][1] && y >= box[1][0] && y <= box[1][1] &&
        z >= box[2][0] && z <= box[2][1];
    }

    function draw() {
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(300, Math.floor(host.getBoundingClientRect().width) - 4);
      const h = Math.min(460, Math.max(300, Math.round(w * 0.45)));
      canvas.style.width = w + "px";
      canvas.style.height = h + "px";
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
      const ctx = canvas.getContext("2d");
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.fillStyle = "#ffffff";
      ctx.fillRect(0, 0, w, h);
      const ca = Math.cos(view.az), sa = Math.sin(view.az);
      const ce = Math.cos(view.el), se = Math.sin(view.el);
      const scale = Math.min(w, h) * 0.3;
      const cx = w / 2, cy = h / 2;
      function project(x, y, z) {
        const X = norm(x, 0), Y = norm(y, 1), Z = norm(z, 2);
        const xr = ca * X - sa * Y, yr = sa * X + ca * Y;
        return [cx + scale * 1.3 * xr, cy - scale * (Z * ce + yr * se)];
      }
      // The box's edges and the axis ends' values.
      ctx.strokeStyle = "#cccccc";
      ctx.lineWidth = 1;
      ctx.setLineDash([]);
      const corners = [];
      for (let i = 0; i < 8; i++) {
        corners.push([box[0][i & 1], box[1][(i >> 1) & 1], box[2][(i >> 2) & 1]]);
      }
      for (let i = 0; i < 8; i++) {
        for (let b = 0; b < 3; b++) {
          const j = i | (1 << b);
          if (j === i) continue;
          const p = project(...corners[i]), q = project(...corners[j]);
          ctx.beginPath();
          ctx.moveTo(p[0], p[1]);
          ctx.lineTo(q[0], q[1]);
          ctx.stroke();
        }
      }
      ctx.fillStyle = "#444444";
      ctx.font = "11px sans-serif";
      const names = ["x", "y", "z"];
      for (let k = 0; k < 3; k++) {
        const a = [box[0][0], box[1][0], box[2][0]];
        const b = a.slice();
        b[k] = box[k][1];
        const pa = project(...a), pb = project(...b);
        ctx.fillText(names[k] + " " + fmt(box[k][0], 3) + " m", pa[0] + 3, pa[1] + 12 + 12 * k);
        ctx.fillText(names[k] + " " + fmt(box[k][1], 3) + " m", pb[0] + 3, pb[1] - 3);
      }
      function line(xyz, color, dash, width, clip) {
        ctx.strokeStyle = color;
        ctx.setLineDash(dash);
        ctx.lineWidth = width;
        ctx.beginPath();
        let pen = false;
        for (let i = 0; i < xyz[0].length; i++) {
          const x = xyz[0][i], y = xyz[1][i], z = xyz[2][i];
          if (x == null || y == null || z == null || (clip && !inside(x, y, z))) {
            pen = false;
            continue;
          }
          const p = project(x, y, z);
          if (pen) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
          pen = true;
        }
        ctx.stroke();
        ctx.setLineDash([]);
      }
      if (ref) line(ref, REFERENCE_COLOR, [2, 3], 1.4, false);
      data.runs.forEach((r) => {
        const xyz = paths[r.name];
        if (!xyz || !shown[r.name]) return;
        line(xyz, r.color, r.dash.map((d) => d * 1.6), 1.3, r.diverged);
        const start = project(xyz[0][0], xyz[1][0], xyz[2][0]);
        ctx.fillStyle = r.color;
        ctx.beginPath();
        ctx.arc(start[0], start[1], 3, 0, 2 * Math.PI);
        ctx.fill();
        if (r.diverged) {
          // The last point inside the box: where the run leaves the view (or stops).
          let k = xyz[0].length - 1;
          while (k > 0 && !(xyz[0][k] != null && inside(xyz[0][k], xyz[1][k], xyz[2][k]))) k--;
          const p = project(xyz[0][k], xyz[1][k], xyz[2][k]);
          ctx.strokeStyle = r.color;
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.moveTo(p[0] - 5, p[1] - 5); ctx.lineTo(p[0] + 5, p[1] + 5);
          ctx.moveTo(p[0] - 5, p[1] + 5); ctx.lineTo(p[0] + 5, p[1] - 5);
          ctx.stroke();
          ctx.fillText(r.name + " diverged" + (r.divergence_time != null ?
            " at " + fmt(r.divergence_time, 4) + " s" : ""), p[0] + 7, p[1] - 6);
        }
        if (cursorTime != null) {
          const ts = xyz[3];
          let i = 0;
          while (i < ts.length - 1 && ts[i + 1] <= cursorTime) i++;
          if (ts[i] <= cursorTime && cursorTime <= ts[ts.length - 1]) {
            const p = project(xyz[0][i], xyz[1][i], xyz[2][i]);
            ctx.fillStyle = r.color;
            ctx.beginPath();
            ctx.arc(p[0], p[1], 5, 0, 2 * Math.PI);
            ctx.fill();
          }
        }
      });
      if (cursorTime != null) {
        ctx.fillStyle = "#222222";
        ctx.fillText("t = " + cursorTime.toFixed(2) + " s", 8, 16);
      }
    }

    let drag = null;
    canvas.addEventListener("mousedown", (e) => {
      drag = { x: e.clientX, y: e.clientY, az: view.az, el: view.el };
    });
    window.addEventListener("mousemove", (e) => {
      if (!drag) return;
      view.az = drag.az + (e.clientX - drag.x) * 0.01;
      view.el = Math.max(-Math.PI / 2, Math.min(Math.PI / 2, drag.el + (e.clientY - drag.y) * 0.01));
      draw();
    });
    window.addEventListener("mouseup", () => { drag = null; });
    return { draw: draw };
  })();

  // ---------------------------------------------------------------------------------------
  // Layout: one block per group, charts two abreast.

  const host = document.getElementById("charts");
  data.groups.forEach((group) => {
    const h = document.createElement("h3");
    h.textContent = group.title;
    const grid = document.createElement("div");
    grid.className = "chart-grid";
    host.append(h, grid);
    group.charts.forEach((spec) => {
      const cell = document.createElement("div");
      cell.className = "chart";
      grid.append(cell);
      makeChart(cell, spec);
    });
  });
  trajectory.draw();
  window.quadsmcPage.onResize(() => trajectory.draw());
  window.quadsmcPage.ready();
})();
