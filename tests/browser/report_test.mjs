// Loads quadsmc report.html pages from disk in headless Debian chromium (one browser for all)
// and checks what a reader sees: no console errors, nothing loaded from outside the file, every
// chart's canvas drawn, the answer (verdicts) on the first screen, and a controller's lines
// gone from the charts when its checkbox is cleared. KIND is the folder's: run (a `quadsmc run`
// folder: time series and trajectory), sweep or tune. Screenshots go to ARTIFACT_DIR, named
// after the kind (test artifacts).
//
// usage: node report_test.mjs ARTIFACT_DIR KIND:REPORT_HTML...
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

const here = path.dirname(new URL(import.meta.url).pathname);
const require = createRequire(path.join(here, "..", "..", "tools", "report", "package.json"));
const { chromium } = require("playwright-core");

const [artifactDir, ...pages] = process.argv.slice(2);
const KINDS = ["run", "sweep", "tune"];
if (!artifactDir || !pages.length || !pages.every((p) => KINDS.includes(p.split(":")[0]))) {
  console.error("usage: node report_test.mjs ARTIFACT_DIR KIND:REPORT_HTML... (KIND: run, sweep, tune)");
  process.exit(2);
}
// Canvases each kind of page draws at least: the paper's run 35 (time series and trajectory),
// a sweep one histogram per main metric, a tune folder its convergence and its costs.
const MIN_CHARTS = { run: 10, sweep: 3, tune: 2 };
const VIEWPORT = { width: 1280, height: 800 };
// The closed network of the test machines: no update, sync or QUIC traffic, no GPU.
const ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync"];

const failures = [];
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
}

// Pixels of each canvas whose colour is within a small distance of one of `colors` (hex).
function colorCounts(colors) {
  const rgb = colors.map((c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16)));
  return Array.from(document.querySelectorAll("canvas")).map((canvas) => {
    const ctx = canvas.getContext("2d");
    const img = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    const counts = rgb.map(() => 0);
    let painted = 0;
    for (let i = 0; i < img.length; i += 4) {
      if (img[i + 3] === 0) continue;
      if (!(img[i] > 250 && img[i + 1] > 250 && img[i + 2] > 250)) painted++;
      if (img[i + 3] < 200) continue;
      rgb.forEach((c, k) => {
        if (Math.abs(img[i] - c[0]) + Math.abs(img[i + 1] - c[1]) + Math.abs(img[i + 2] - c[2]) < 40)
          counts[k]++;
      });
    }
    return { painted, counts, trajectory: canvas.classList.contains("trajectory") };
  });
}

async function checkPage(page, kind, reportPath) {
  const shot = (name) => path.join(artifactDir, `${kind}-${name}.png`);
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const requests = [];
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(reportPath)).href, { waitUntil: "load" });
  await page.waitForSelector("body[data-report-ready=true]", { timeout: 30000 });
  await page.screenshot({ path: shot("first-screen") });

  check(errors.length === 0, `no console errors (${errors.join(" | ") || "none"})`);
  check(requests.length === 0, `nothing loaded from outside the file (${requests.join(" ") || "none"})`);

  // The answer: the first table of #answer (the run's claims, the sweep's completion counts,
  // the tune's ranking) starts inside the first viewport, and so does the sweep's verdict table.
  const answer = await page.evaluate(() => {
    const tables = document.querySelectorAll("#answer table");
    const heading = document.querySelector("#answer h2");
    if (!tables.length || !heading) return null;
    const last = tables[tables.length - 1];
    return { top: tables[0].getBoundingClientRect().top, tables: tables.length,
             lastTop: last.getBoundingClientRect().top, lastRows: last.rows.length,
             verdicts: tables[0].querySelectorAll("[class^=verdict-]").length };
  });
  check(answer !== null, "the answer section (#answer) with its table exists");
  if (answer) {
    check(answer.top < VIEWPORT.height - 100,
          `the answer's table starts within the first screen (top at ${answer.top} px)`);
    if (kind === "run") {
      check(answer.verdicts > 0, `the claims table shows verdicts (${answer.verdicts})`);
    } else if (kind === "sweep") {
      check(answer.tables === 2 && answer.lastRows > 1 && answer.lastTop < VIEWPORT.height - 60,
            `the paired verdicts start within the first screen (top at ${answer.lastTop} px, ` +
            `${answer.lastRows - 1} rows)`);
    } else {
      check(answer.lastRows > 1, `the ranking has rows (${answer.lastRows - 1})`);
    }
  }

  const pageData = await page.evaluate(() =>
    JSON.parse(document.getElementById("report-data").textContent));
  const runs = pageData.runs || pageData.controllers;
  const colors = runs.map((r) => r.color);
  const before = await page.evaluate(colorCounts, colors);
  const charts = before.filter((c) => !c.trajectory);
  check(charts.length >= MIN_CHARTS[kind], `charts drawn (${charts.length} canvases)`);
  if (kind === "run") check(before.some((c) => c.trajectory), "the trajectory view is drawn");
  before.forEach((c, i) => {
    check(c.painted > 500 && c.counts.some((n) => n > 20),
          `canvas ${i}${c.trajectory ? " (trajectory)" : ""}: ${c.painted} painted pixels, ` +
          `controller colours ${c.counts.join("/")}`);
  });

  // Clearing a controller's box removes its colour from every chart; the others stay.
  const target = runs.findIndex((r) => r.has_data !== false && r.completed !== 0);
  await page.uncheck(`input[data-controller="${runs[target].name}"]`);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const after = await page.evaluate(colorCounts, colors);
  const drawnBefore = before.reduce((s, c) => s + c.counts[target], 0);
  const drawnAfter = after.reduce((s, c) => s + c.counts[target], 0);
  check(drawnBefore > 0 && drawnAfter < drawnBefore * 0.05,
        `hiding ${runs[target].name} removes its lines (${drawnBefore} -> ${drawnAfter} pixels)`);
  const others = colors.map((_, k) => k).filter((k) => k !== target);
  check(others.every((k) => after.reduce((s, c) => s + c.counts[k], 0) > 0),
        "the other controllers stay drawn");
  await page.screenshot({ path: shot(`without-${runs[target].name}`) });
  await page.check(`input[data-controller="${runs[target].name}"]`);
  await page.screenshot({ path: shot("full"), fullPage: true });
}

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "quadsmc-chromium-"));
fs.mkdirSync(artifactDir, { recursive: true });
let context;
try {
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.QUADSMC_CHROMIUM || "/usr/bin/chromium",
    headless: true, args: ARGS, viewport: VIEWPORT, offline: true,
  });
  for (const spec of pages) {
    const kind = spec.slice(0, spec.indexOf(":"));
    const reportPath = spec.slice(spec.indexOf(":") + 1);
    console.log(`-- ${kind}: ${reportPath}`);
    const page = await context.newPage();
    await checkPage(page, kind, reportPath);
    await page.close();
  }
} finally {
  if (context) await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
console.log(failures.length ? `${failures.length} check(s) failed` : "all checks passed");
process.exit(failures.length ? 1 : 0);
