// What the browser tests share: a `shadelab serve` child on an ephemeral
// port with a models folder of generated OBJs, the page in headless
// Chromium, and helpers to wait for the page and read its panels.
"use strict";
const { spawn, execFileSync } = require("child_process");
const crypto = require("crypto");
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
  page.on("console", (m) => { if (m.type() === "error" || m.type() === "warning") problems.push(m.type() + ": " + m.text()); });
  page.on("pageerror", (e) => problems.push("pageerror: " + e.message));
  page.on("requestfailed", (r) => problems.push("request failed: " + r.url() + " " + (r.failure() || {}).errorText));
  await browser.defaultBrowserContext().overridePermissions(url.replace(/\/$/, ""), ["clipboard-read", "clipboard-write", "clipboard-sanitized-write"]);
  return { browser, page, problems };
}

// Waits until the page has shown a new generation of panels (or an error) after `action`.
async function settle(page, action) {
  const before = await page.evaluate(() => document.body.dataset.idle || "");
  await action();
  await page.waitForFunction((b) => document.body.dataset.idle && document.body.dataset.idle !== b, { timeout: 60000 }, before);
  const error = await page.evaluate(() => document.getElementById("status").className === "error" && document.getElementById("status").textContent);
  if (error) throw new Error("the page shows an error: " + error);
}

// The panels as displayed: kind, mode, the request, the caption, the PNG's
// SHA-256 and its size, and a pixel summary.
function panels(page) {
  return page.evaluate(async () => {
    const out = [];
    for (const img of document.querySelectorAll("#panels img")) {
      const bytes = await (await fetch(img.src)).arrayBuffer();
      const hash = Array.from(new Uint8Array(await crypto.subtle.digest("SHA-256", bytes))).map((b) => b.toString(16).padStart(2, "0")).join("");
      const c = document.createElement("canvas");
      c.width = img.naturalWidth;
      c.height = img.naturalHeight;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      const colours = new Set();
      for (let i = 0; i < px.length; i += 4) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      out.push({ kind: img.dataset.kind, mode: img.dataset.mode, request: JSON.parse(img.dataset.request),
                 caption: img.nextElementSibling.textContent, hash, width: img.naturalWidth, height: img.naturalHeight,
                 colours: colours.size, onlyBlackWhite: [...colours].every((v) => v === 0 || v === 0xffffff) });
    }
    return out;
  });
}

// The API's own render of a request body: its PNG's SHA-256.
async function apiHash(url, body) {
  const res = await fetch(url + "api/render", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  if (res.status !== 200) throw new Error("API " + res.status + ": " + (await res.text()));
  return crypto.createHash("sha256").update(Buffer.from(await res.arrayBuffer())).digest("hex");
}

function pngSize(file) {
  const b = fs.readFileSync(file);
  if (b.subarray(0, 8).toString("hex") !== "89504e470d0a1a0a") throw new Error(file + " is not a PNG");
  return [b.readUInt32BE(16), b.readUInt32BE(20)];
}

module.exports = { startServer, openPage, settle, panels, apiHash, pngSize };
