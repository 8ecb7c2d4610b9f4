// Render report.html pages in headless Chromium (Debian's `chromium`, driven by puppeteer-core
// over the DevTools protocol; no browser is downloaded) and fail on:
//   - any console error, page error, or request for anything but the page itself (the page
//     must need no network and no other file), or any <script> in the page;
//   - a missing figure: every figure report.json (beside the page) calls for must be there,
//     with an <svg>, a non-empty <title> and a caption, and drawn at a non-zero size;
//   - an element outside the page: nothing wider than the viewport, no element's box past
//     the page's left or right edge, no SVG text outside its figure.
// Keeps a full-page screenshot of each page, light and dark, in SCREENSHOT_DIR.
//
// usage: node render.js SCREENSHOT_DIR PAGE.html...   (env CHROMIUM: the browser, default
// /usr/bin/chromium; NODE_PATH must reach puppeteer-core)
"use strict";
const fs = require("fs");
const path = require("path");
const puppeteer = require("puppeteer-core");

const [outDir, ...pages] = process.argv.slice(2);
if (!outDir || pages.length === 0) {
  console.error("usage: node render.js SCREENSHOT_DIR PAGE.html...");
  process.exit(2);
}
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
if (!fs.existsSync(chromium)) {
  console.error(`chromium is missing (${chromium}): apt-get install -y chromium`);
  process.exit(1);
}
fs.mkdirSync(outDir, { recursive: true });

const slug = (prefix, name) => `${prefix}-${name.replace(/[^A-Za-z0-9]/g, "-")}`;

// The figure ids a report calls for (src/emit/html/page.rs names them).
function expectedFigures(report) {
  const ids = [];
  for (const s of report.segments || []) {
    const id = slug("segment", s.name);
    if ((s.prisms || []).length) ids.push(`${id}-views`, `${id}-iso`);
    if ((s.variables || []).length) ids.push(`${id}-variables`);
    if (s.fea && (s.fea.levels || []).length) ids.push(`${id}-convergence`);
    if (s.fea && s.fea.loop && s.fea.loop.iterations.length) ids.push(`${id}-loop`);
  }
  for (const b of report.body || []) {
    const id = slug("body", b.name);
    ids.push(`${id}-views`, `${id}-iso`);
  }
  for (const m of report.molds || []) {
    const id = slug("mold", m.name);
    ids.push(`${id}-assembly`);
    if (m.parts.some((p) => p.bounds)) ids.push(`${id}-parts`);
  }
  return ids;
}

async function check(browser, file) {
  const failures = [];
  const page = await browser.newPage();
  await page.setViewport({ width: 1000, height: 800 });
  const url = "file://" + path.resolve(file);
  page.on("console", (m) => {
    if (m.type() === "error") failures.push(`console error: ${m.text()}`);
  });
  page.on("pageerror", (e) => failures.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => failures.push(`request failed: ${r.url()}`));
  page.on("request", (r) => {
    if (r.url() !== url) failures.push(`the page requests ${r.url()}: it must need no other file`);
  });
  await page.goto(url, { waitUntil: "load" });
  const report = JSON.parse(fs.readFileSync(path.join(path.dirname(file), "report.json"), "utf8"));
  const expected = expectedFigures(report);
  const result = await page.evaluate((expected) => {
    const problems = [];
    if (document.scripts.length) problems.push(`${document.scripts.length} <script> element(s)`);
    const width = document.documentElement.clientWidth;
    if (document.documentElement.scrollWidth > width + 1)
      problems.push(`the page is ${document.documentElement.scrollWidth} px wide in a ${width} px window`);
    for (const id of expected) {
      const fig = document.getElementById(id);
      if (!fig) { problems.push(`missing figure #${id}`); continue; }
      const svg = fig.querySelector("svg");
      const title = svg && svg.querySelector("title");
      if (!svg || !title || !title.textContent.trim()) problems.push(`figure #${id} has no <svg> with a <title>`);
      if (!fig.querySelector("figcaption")) problems.push(`figure #${id} has no caption`);
      const r = svg ? svg.getBoundingClientRect() : { width: 0, height: 0 };
      if (r.width < 50 || r.height < 20) problems.push(`figure #${id} is drawn ${r.width} x ${r.height} px`);
    }
    const figures = document.querySelectorAll("figure").length;
    for (const el of document.body.querySelectorAll("*")) {
      if (el.closest("svg") && el.tagName.toLowerCase() !== "svg") continue;
      const r = el.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) continue;
      if (r.left < -1 || r.right > width + 1)
        problems.push(`<${el.tagName.toLowerCase()}${el.id ? " #" + el.id : ""}> spans x ${Math.round(r.left)}..${Math.round(r.right)} px, outside the ${width} px page`);
    }
    for (const svg of document.querySelectorAll("figure svg")) {
      const box = svg.getBoundingClientRect();
      for (const t of svg.querySelectorAll("text")) {
        const r = t.getBoundingClientRect();
        if (r.left < box.left - 1 || r.right > box.right + 1 || r.top < box.top - 1 || r.bottom > box.bottom + 1)
          problems.push(`text "${t.textContent}" in #${svg.parentElement.id} lies outside its figure`);
      }
    }
    return { problems, figures };
  }, expected);
  failures.push(...result.problems);
  const stem = path.basename(path.dirname(file));
  const shots = [];
  for (const scheme of ["light", "dark"]) {
    await page.emulateMediaFeatures([{ name: "prefers-color-scheme", value: scheme }]);
    const shot = path.join(outDir, `${stem}${scheme === "dark" ? "-dark" : ""}.png`);
    await page.screenshot({ path: shot, fullPage: true });
    shots.push(shot);
  }
  await page.close();
  return { failures, figures: result.figures, expected: expected.length, shots };
}

(async () => {
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  let failed = 0;
  try {
    for (const file of pages) {
      const size = fs.statSync(file).size;
      const r = await check(browser, file);
      if (r.failures.length) {
        failed++;
        console.log(`FAIL ${file}`);
        for (const f of r.failures.slice(0, 40)) console.log(`  ${f}`);
        if (r.failures.length > 40) console.log(`  ... and ${r.failures.length - 40} more`);
      } else {
        console.log(`ok   ${file}: ${r.figures} figures (${r.expected} expected), ${(size / 1024).toFixed(0)} KiB`);
      }
      console.log(`     screenshots: ${r.shots.join(", ")}`);
    }
  } finally {
    await browser.close();
  }
  console.log(`screenshots kept in ${path.resolve(outDir)}`);
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
