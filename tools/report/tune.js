// The interactive part of a quadsmc tune folder's report.html (docs/outputs.md, "Sweep and
// tune folders"): per controller the best cost so far against the evaluation (a step line) and
// every evaluation's own cost (dots; failed candidates, which cost the penalty, are left out
// and counted in the answer above), logarithmic when every cost is positive; controllers
// toggled on and off. The data are the JSON in <script id="report-data">, written by
// tools/plot/tune_page.py.
(function () {
  "use strict";

  const { fmt, fitWidth, chartWidth } = window.quadsmcPage;
  const data = window.quadsmcPage.data();
  const CHART_HEIGHT = 260;

  window.quadsmcPage.controlBar(data.controllers.map((c) => ({
    name: c.name, color: c.color, note: " (" + c.failed + " of " + c.evaluations + " failed)",
  })), "drag: zoom · double-click: every evaluation" +
    (data.decimated ? " · display: min and max of every " + data.bucket + " evaluations" : ""));

  function chart(title, yLabel, key, dots) {
    const cell = document.createElement("div");
    cell.className = "chart wide";
    document.getElementById("charts").append(cell);
    const series = [{ label: "evaluation", value: (u, v) => (v == null ? "–" : String(v)) }];
    const columns = [data.evaluation];
    data.controllers.forEach((c) => {
      columns.push(c[key]);
      series.push(dots ? {
        label: c.name, stroke: c.color, paths: () => null,
        points: { show: true, size: 5, stroke: c.color, fill: c.color },
        value: (u, v) => fmt(v, 4),
      } : {
        label: c.name, stroke: c.color, width: 1.8, spanGaps: false,
        paths: uPlot.paths.stepped({ align: 1 }), points: { show: false },
        value: (u, v) => fmt(v, 4),
      });
    });
    const u = new uPlot({
      title: title, width: chartWidth(cell), height: CHART_HEIGHT,
      scales: { x: { time: false }, y: { distr: data.log ? 3 : 1 } },
      axes: [{ size: 30, label: "evaluation", labelSize: 14 },
             { size: 60, label: yLabel, labelSize: 14 }],
      cursor: { drag: { x: true, y: false } },
      series: series,
    }, columns, cell);
    fitWidth(u, cell, CHART_HEIGHT);
    window.quadsmcPage.addChart(u, data.controllers.map((c) => c.name));
  }

  chart("Convergence: best cost so far" + (data.log ? " (log)" : ""), "best cost", "best", false);
  chart("Every evaluation's cost (candidates that flew)" + (data.log ? " (log)" : ""), "cost",
        "cost", true);
  window.quadsmcPage.ready();
})();
