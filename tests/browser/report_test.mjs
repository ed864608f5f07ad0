// Loads a quadsmc report.html from disk in headless Debian chromium and checks what a reader
// sees: no console errors, every chart's canvas drawn, the verdicts on the first screen, and a
// controller's lines gone from the charts when its checkbox is cleared. Screenshots go to the
// folder given as the second argument (test artifacts).
//
// usage: node report_test.mjs REPORT_HTML ARTIFACT_DIR
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

const here = path.dirname(new URL(import.meta.url).pathname);
const require = createRequire(path.join(here, "..", "..", "tools", "report", "package.json"));
const { chromium } = require("playwright-core");

const [reportPath, artifactDir] = process.argv.slice(2);
if (!reportPath || !artifactDir) {
  console.error("usage: node report_test.mjs REPORT_HTML ARTIFACT_DIR");
  process.exit(2);
}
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

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "quadsmc-chromium-"));
fs.mkdirSync(artifactDir, { recursive: true });
let context;
try {
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.QUADSMC_CHROMIUM || "/usr/bin/chromium",
    headless: true, args: ARGS, viewport: VIEWPORT, offline: true,
  });
  const page = context.pages()[0] || await context.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const requests = [];
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(reportPath)).href, { waitUntil: "load" });
  await page.waitForSelector("body[data-report-ready=true]", { timeout: 30000 });
  await page.screenshot({ path: path.join(artifactDir, "report-first-screen.png") });

  check(errors.length === 0, `no console errors (${errors.join(" | ") || "none"})`);
  check(requests.length === 0, `nothing loaded from outside the file (${requests.join(" ") || "none"})`);

  // The verdicts: the claims table of #answer starts inside the first viewport.
  const answer = await page.evaluate(() => {
    const table = document.querySelector("#answer table");
    const heading = document.querySelector("#answer h2");
    if (!table || !heading) return null;
    const r = table.getBoundingClientRect();
    return { top: r.top, heading: heading.textContent,
             verdicts: table.querySelectorAll("[class^=verdict-]").length };
  });
  check(answer !== null, "the answer section (#answer) with its claims table exists");
  if (answer) {
    check(answer.top < VIEWPORT.height - 100,
          `the claims table starts within the first screen (top at ${answer.top} px)`);
    check(answer.verdicts > 0, `the claims table shows verdicts (${answer.verdicts})`);
  }

  const runs = await page.evaluate(() =>
    JSON.parse(document.getElementById("report-data").textContent).runs);
  const colors = runs.map((r) => r.color);
  const before = await page.evaluate(colorCounts, colors);
  const charts = before.filter((c) => !c.trajectory);
  check(charts.length >= 10, `time-series charts drawn (${charts.length} canvases)`);
  check(before.some((c) => c.trajectory), "the trajectory view is drawn");
  before.forEach((c, i) => {
    check(c.painted > 500 && c.counts.some((n) => n > 20),
          `canvas ${i}${c.trajectory ? " (trajectory)" : ""}: ${c.painted} painted pixels, ` +
          `controller colours ${c.counts.join("/")}`);
  });

  // Clearing a controller's box removes its colour from every chart; the others stay.
  const target = runs.findIndex((r) => r.has_data);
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
  await page.screenshot({ path: path.join(artifactDir, `report-without-${runs[target].name}.png`) });
  await page.check(`input[data-controller="${runs[target].name}"]`);
  await page.screenshot({ path: path.join(artifactDir, "report-full.png"), fullPage: true });
} finally {
  if (context) await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
console.log(failures.length ? `${failures.length} check(s) failed` : "all checks passed");
process.exit(failures.length ? 1 : 0);
