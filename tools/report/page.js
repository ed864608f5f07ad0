// What the interactive pages of a quadsmc report.html share (docs/outputs.md, "report.html"):
// the page's data, base64 float32 decoding, number formatting, buttons, one checkbox per
// controller, chart widths that follow the window, and the flag the browser test waits for.
// Each page's own script (report.js, sweep.js, tune.js) runs after this one.
window.quadsmcPage = (function () {
  "use strict";

  function data() {
    return JSON.parse(document.getElementById("report-data").textContent);
  }

  // A base64 little-endian float32 array (tools/plot: _b64) as numbers, NaN as null (a gap).
  function decode(b64) {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    const f = new Float32Array(bytes.buffer);
    const out = new Array(f.length);
    for (let i = 0; i < f.length; i++) out[i] = Number.isNaN(f[i]) ? null : f[i];
    return out;
  }

  function fmt(v, digits) {
    if (v == null || !Number.isFinite(v)) return "–";
    return Number(v.toPrecision(digits || 4)).toString();
  }

  function button(text, onClick) {
    const b = document.createElement("button");
    b.type = "button";
    b.textContent = text;
    b.addEventListener("click", onClick);
    return b;
  }

  // A row of checkboxes, one per entry {name, color, note}: onChange(name, checked). Each box
  // carries data-controller, which the browser test clicks.
  function toggles(entries, onChange) {
    const row = document.createElement("span");
    row.className = "toggles";
    entries.forEach((e) => {
      const label = document.createElement("label");
      label.className = "toggle";
      const box = document.createElement("input");
      box.type = "checkbox";
      box.checked = true;
      box.dataset.controller = e.name;
      box.addEventListener("change", () => onChange(e.name, box.checked));
      const swatch = document.createElement("span");
      swatch.className = "swatch";
      swatch.style.background = e.color;
      label.append(box, swatch, document.createTextNode(" " + e.name + (e.note || "")));
      row.append(label);
    });
    return row;
  }

  function chartWidth(container) {
    return Math.max(280, Math.floor(container.getBoundingClientRect().width) - 4);
  }

  // Charts (and other drawings) that follow the window's width: fn() is called after a resize.
  const resizers = [];
  let resizeTimer = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => resizers.forEach((fn) => fn()), 150);
  });
  function onResize(fn) { resizers.push(fn); }
  function fitWidth(u, container, height) {
    onResize(() => u.setSize({ width: chartWidth(container), height: height }));
  }

  // The controls of a page whose charts have one series per controller: a checkbox per entry
  // {name, color, note} that shows or hides that controller's series in every chart passed to
  // addChart, and a line of hints under them.
  const perController = [];  // {u, names}: names[k] is the controller of series k + 1
  function controlBar(entries, hintText) {
    const controls = document.getElementById("controls");
    controls.append(toggles(entries, (name, on) => {
      perController.forEach((c) => {
        c.names.forEach((n, k) => { if (n === name) c.u.setSeries(k + 1, { show: on }); });
      });
    }));
    const hint = document.createElement("span");
    hint.className = "hint";
    hint.textContent = hintText;
    controls.append(hint);
  }
  function addChart(u, names) { perController.push({ u: u, names: names }); }

  function ready() {
    document.body.dataset.reportReady = "true";  // the browser test waits for it
  }

  return { data, decode, fmt, button, toggles, chartWidth, onResize, fitWidth, controlBar,
           addChart, ready };
})();
