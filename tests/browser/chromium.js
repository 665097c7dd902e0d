// Launches the Debian Chromium headless for the tests: no browser download
// (puppeteer-core), no sandbox when root, and every background service off
// (the test machine has no network; Chromium's update, sync and component
// traffic would only fail). A fresh profile each time.
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");

const CHROMIUM = process.env.SHADELAB_CHROMIUM || "/usr/bin/chromium";

async function launch() {
  const puppeteer = require("puppeteer-core");
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "shadelab-chromium-"));
  const args = ["--headless=new", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--disable-default-apps", "--disable-extensions",
                "--user-data-dir=" + profile];
  if (process.getuid && process.getuid() === 0) args.push("--no-sandbox");
  const browser = await puppeteer.launch({ executablePath: CHROMIUM, headless: true, args, defaultViewport: { width: 2100, height: 1100 } });
  browser.on("disconnected", () => { try { fs.rmSync(profile, { recursive: true, force: true, maxRetries: 3 }); } catch (e) { /* Chromium still writing */ } });
  return browser;
}

module.exports = { launch, CHROMIUM };
