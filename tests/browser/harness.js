// What the browser tests share: a `shadelab serve` child on an ephemeral
// port with a models folder of generated OBJs, the page in headless
// Chromium, and helpers to wait for the page and read its panels.
"use strict";
const { spawn, execFileSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const { launch } = require("./chromium.js");

function startServer(shadelab, extraArgs = []) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "shadelab-serve-browser-"));
  const models = path.join(dir, "models");
  fs.mkdirSync(models);
  execFileSync(shadelab, ["gen", "sphere", "--segments", "12", "--rings", "6", "-o", path.join(models, "sphere12.obj")], { stdio: "pipe" });
  execFileSync(shadelab, ["gen", "torus", "-o", path.join(models, "torus.obj")], { stdio: "pipe" });
  const child = spawn(shadelab, ["serve", "--port", "0", "--models", models, ...extraArgs], { stdio: ["ignore", "pipe", "pipe"] });
  // A failing test exits early: never leave the server running.
  process.on("exit", () => { if (child.exitCode === null) child.kill("SIGKILL"); });
  let stderr = "";
  child.stderr.on("data", (d) => { stderr += d; });
  return new Promise((resolve, reject) => {
    let out = "";
    const timer = setTimeout(() => reject(new Error("serve printed no URL: " + stderr)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve({ child, url: m[0], port: Number(m[1]), dir, models, stderr: () => stderr }); }
    });
    child.on("exit", (code) => reject(new Error("serve exited with " + code + ": " + stderr)));
  });
}

async function openPage(url) {
  const browser = await launch();
  const page = await browser.newPage();
  const problems = [];
  const posts = [];  // the path of every POST the page sends, in order
  page.on("request", (r) => { if (r.method() === "POST") posts.push(new URL(r.url()).pathname); });
  page.on("console", (m) => { if (m.type() === "error" || m.type() === "warning") problems.push(m.type() + ": " + m.text()); });
  page.on("pageerror", (e) => problems.push("pageerror: " + e.message));
  page.on("requestfailed", (r) => problems.push("request failed: " + r.url() + " " + (r.failure() || {}).errorText));
  await browser.defaultBrowserContext().overridePermissions(url.replace(/\/$/, ""), ["clipboard-read", "clipboard-write", "clipboard-sanitized-write"]);
  return { browser, page, problems, posts };
}

// Waits until the page has shown a new generation of panels (or an error) after `action`.
async function settle(page, action) {
  const before = await page.evaluate(() => document.body.dataset.idle || "");
  await action();
  await page.waitForFunction((b) => document.body.dataset.idle && document.body.dataset.idle !== b, { timeout: 60000 }, before);
  const error = await page.evaluate(() => document.getElementById("status").className === "error" && document.getElementById("status").textContent);
  if (error) throw new Error("the page shows an error: " + error);
}

// In the page: the SHA-256 of an image's decoded RGB pixels (through a
// canvas), so a panel and the API's PNG compare by pixels whatever their
// encoding (/api/panels sends encode_png_fast PNGs, /api/render encode_png ones).
// (Made in the page through puppeteer, not eval: the page's CSP forbids eval.)
const pixelHashMaker = () => async function pixelHash(img) {
  const c = document.createElement("canvas");
  c.width = img.naturalWidth;
  c.height = img.naturalHeight;
  const g = c.getContext("2d");
  g.drawImage(img, 0, 0);
  const px = g.getImageData(0, 0, c.width, c.height).data;
  const rgb = new Uint8Array(px.length / 4 * 3);
  for (let i = 0, j = 0; i < px.length; i += 4) { rgb[j++] = px[i]; rgb[j++] = px[i + 1]; rgb[j++] = px[i + 2]; }
  const colours = new Set();
  for (let i = 0; i < rgb.length; i += 3) colours.add((rgb[i] << 16) | (rgb[i + 1] << 8) | rgb[i + 2]);
  const digest = await crypto.subtle.digest("SHA-256", rgb);
  return { hash: Array.from(new Uint8Array(digest)).map((b) => b.toString(16).padStart(2, "0")).join(""), colours };
};

// The panels as displayed: kind, mode, the request, the caption, the hash
// of its pixels and its size, and a pixel summary.
async function panels(page) {
  return page.evaluate(async (pixelHash) => {
    const out = [];
    for (const img of document.querySelectorAll("#panels img")) {
      const { hash, colours } = await pixelHash(img);
      out.push({ kind: img.dataset.kind, mode: img.dataset.mode, request: JSON.parse(img.dataset.request),
                 caption: img.nextElementSibling.textContent, hash, width: img.naturalWidth, height: img.naturalHeight,
                 colours: colours.size, onlyBlackWhite: [...colours].every((v) => v === 0 || v === 0xffffff) });
    }
    return out;
  }, await page.evaluateHandle(pixelHashMaker));
}

// The API's own render of a request body (POST /api/render), decoded in the
// page as the panels are: the hash of its pixels.
async function apiHash(page, body) {
  return page.evaluate(async (pixelHash, body) => {
    const res = await fetch("/api/render", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
    if (res.status !== 200) throw new Error("API " + res.status + ": " + (await res.text()));
    const img = new Image();
    img.src = URL.createObjectURL(await res.blob());
    await img.decode();
    const { hash } = await pixelHash(img);
    URL.revokeObjectURL(img.src);
    return hash;
  }, await page.evaluateHandle(pixelHashMaker), body);
}

function pngSize(file) {
  const b = fs.readFileSync(file);
  if (b.subarray(0, 8).toString("hex") !== "89504e470d0a1a0a") throw new Error(file + " is not a PNG");
  return [b.readUInt32BE(16), b.readUInt32BE(20)];
}

module.exports = { startServer, openPage, settle, panels, apiHash, pngSize };
