// The interactive part of a quadsmc sweep folder's report.html (docs/outputs.md, "Sweep and
// tune folders"): per main metric a histogram of the completed runs, one stepped series per
// controller on common bins (logarithmic where the values span more than 30x), and the
// divergence times; controllers toggled on and off. The data are the JSON in
// <script id="report-data">, written by tools/plot/sweep_page.py.
(function () {
  "use strict";

  const { fmt, fitWidth, chartWidth } = window.quadsmcPage;
  const data = window.quadsmcPage.data();
  const CHART_HEIGHT = 190;

  window.quadsmcPage.controlBar(data.controllers.map((c) => ({
    name: c.name, color: c.color, note: " (" + c.completed + "/" + data.samples + " completed)",
  })), "histograms of the completed runs on common bins · drag: zoom · double-click: whole " +
    "range · a diverged run has no metrics (counted in the answer above)");

  // One histogram: a stepped outline per controller over the bin edges, lightly filled; the
  // first edge twice, so that each outline rises from zero there and falls to zero at the last.
  function histogram(host, title, xLabel, h, missing) {
    if (!h.edges.length) {
      const p = document.createElement("p");
      p.textContent = title + ": no completed run has a value.";
      host.append(p);
      return;
    }
    const cell = document.createElement("div");
    cell.className = "chart";
    host.append(cell);
    const columns = [[h.edges[0]].concat(h.edges)];
    const series = [{ label: xLabel, value: (u, v) => fmt(v, 4) }];
    const names = [];
    data.controllers.forEach((c) => {
      const counts = h.counts[c.name] || [];
      columns.push(counts.length ? [0].concat(counts, [0]) : columns[0].map(() => null));
      names.push(c.name);
      const gone = missing && missing[c.name] ? ", " + missing[c.name] + " without value" : "";
      series.push({
        label: c.name + gone, stroke: c.color, fill: c.color + "26", width: 1.5,
        paths: uPlot.paths.stepped({ align: 1 }), points: { show: false },
        value: (u, v) => (v == null ? "–" : String(v)),
      });
    });
    const u = new uPlot({
      title: title, width: chartWidth(cell), height: CHART_HEIGHT,
      scales: { x: { time: false, distr: h.log ? 3 : 1 }, y: { range: (u, lo, hi) => [0, Math.max(1, hi) * 1.08] } },
      axes: [{ size: 30 }, { size: 40, label: "runs", labelSize: 14 }],
      cursor: { drag: { x: true, y: false } },
      series: series,
    }, columns, cell);
    fitWidth(u, cell, CHART_HEIGHT);
    window.quadsmcPage.addChart(u, names);
  }

  const host = document.getElementById("charts");
  let window_ = null, grid = null;
  data.metrics.forEach((m) => {
    const win = m.name.split(".")[0];
    if (win !== window_) {
      window_ = win;
      const h = document.createElement("h3");
      h.textContent = win.replace(/_/g, " ");
      grid = document.createElement("div");
      grid.className = "chart-grid";
      host.append(h, grid);
    }
    const title = m.name.split(".").slice(1).join(" ").replace(/_/g, " ") +
      " [" + m.unit + "]" + (m.log ? " (log bins)" : "");
    histogram(grid, title, "value", m, m.missing);
  });
  if (data.divergence) {
    const h = document.createElement("h3");
    h.textContent = "When the diverged runs stopped";
    const g = document.createElement("div");
    g.className = "chart-grid";
    host.append(h, g);
    histogram(g, "end of a diverged flight [s]", "t [s]", data.divergence, null);
  }
  window.quadsmcPage.ready();
})();
