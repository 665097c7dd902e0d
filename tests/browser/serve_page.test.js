// The serve page in a real browser: headless Chromium drives every control
// through the page's own inputs (keys on sliders, selects, colour inputs,
// mouse drags, buttons), and after each step checks that the panels changed
// as the control says and that each panel is exactly the API's render of the
// request the page sent. No console errors allowed. Writes a screenshot.
//   node serve_page.test.js SHADELAB_BINARY [SCREENSHOT.png]
"use strict";
const assert = require("assert");
const { execFileSync, execSync } = require("child_process");
const fs = require("fs");
const path = require("path");
const { startServer, openPage, panels, apiHash, pngSize } = require("./harness.js");

const shadelab = path.resolve(process.argv[2] || "");
const screenshot = process.argv[3] || path.join(process.cwd(), "serve-page.png");
const steps = [];  // [control, step] for docs/serve.md

async function main() {
  const server = await startServer(shadelab, ["--threads", "2"]);
  const { browser, page, problems, posts } = await openPage(server.url);
  let current = [];
  const settled = () => page.waitForFunction(() => window.shadelab && window.shadelab.settled(), { timeout: 90000, polling: 50 });

  // One step: do `act`, wait for the page to catch up, check that the page
  // asked for its panels only through POST /api/panels (one request per
  // state), every panel against the API's /api/render of its own request,
  // then the step's own expectations.
  async function step(control, name, act, check, { mustChange = "mesh" } = {}) {
    const before = current;
    const mark = posts.length;
    await act();
    await new Promise((r) => setTimeout(r, 30));
    await settled();
    const sent = posts.slice(mark);
    assert.ok(sent.every((p) => p === "/api/panels"), name + ": the page sent " + sent.join(", ") + ", not only /api/panels");
    if (mustChange) assert.ok(sent.length >= 1, name + ": the page sent no /api/panels request");
    const status = await page.$eval("#status", (s) => (s.className === "error" ? s.textContent : ""));
    assert.strictEqual(status, "", name + ": the page shows an error");
    current = await panels(page);
    for (const p of current)
      assert.strictEqual(p.hash, await apiHash(page, p.request), name + ": the " + p.kind + " " + p.mode + " panel is not the API's render of its request");
    if (mustChange && before.length === current.length) {
      const kinds = mustChange === "all" ? null : mustChange.split(",");
      current.forEach((p, i) => {
        if (!kinds || kinds.includes(p.kind)) assert.notStrictEqual(p.hash, before[i].hash, name + ": the " + p.kind + " " + p.mode + " panel did not change");
      });
    }
    if (check) await check(current, before);
    steps.push([control, name]);
    console.log("ok  " + control + ": " + name);
  }
  const mesh = () => current.filter((p) => p.kind === "mesh");
  const pressKeys = async (sel, key, n) => { await page.focus(sel); for (let i = 0; i < n; i++) await page.keyboard.press(key); };
  const setColour = (sel, value) => page.$eval(sel, (el, v) => { el.value = v; el.dispatchEvent(new Event("input", { bubbles: true })); }, value);
  async function drag(dx, dy) {
    const box = await (await page.$('#panels img[data-kind="mesh"][data-mode="phong"]')).boundingBox();
    const x = box.x + box.width / 2, y = box.y + box.height / 2;
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let i = 1; i <= 6; i++) await page.mouse.move(x + (dx * i) / 6, y + (dy * i) / 6);
    await page.mouse.up();
  }
  const info = await (await fetch(server.url + "api/models")).json();

  await step("page load", "opens with the analytic sphere: 3 mesh panels, the exact render, 3 heatmaps", async () => {
    await page.goto(server.url + "#size=240x180", { waitUntil: "load" });
  }, (ps) => {
    assert.deepStrictEqual(ps.map((p) => p.kind), ["mesh", "mesh", "mesh", "exact", "heatmap", "heatmap", "heatmap"]);
    assert.deepStrictEqual(mesh().map((p) => p.request.shading.mode), ["flat", "gouraud", "phong"]);
    for (const p of mesh()) assert.match(p.caption, /224 triangles · RMSE 0\.\d{4}/, "caption: mode, triangles, error");
  }, { mustChange: null });

  await step("source", "source = model: three panels of the first model of --models", () => page.select("#source", "model"), (ps) => {
    assert.strictEqual(ps.length, 3);
    for (const p of ps) { assert.strictEqual(p.request.model, "sphere12.obj"); assert.match(p.caption, /120 triangles/); }
  }, { mustChange: null });
  await step("model", "model = torus.obj", () => page.select("#model", "torus.obj"), (ps) => {
    for (const p of ps) { assert.strictEqual(p.request.model, "torus.obj"); assert.match(p.caption, /4096 triangles/); }
  });
  await step("source", "source = analytic shape: seven panels again", () => page.select("#source", "shape"), (ps) => {
    assert.strictEqual(ps.length, 7);
  }, { mustChange: null });
  await step("shape", "shape = torus", () => page.select("#shape", "torus:0,0,0,1,0.35"), (ps) => {
    for (const p of ps) assert.strictEqual(p.request.shape, "torus:0,0,0,1,0.35");
  }, { mustChange: "mesh,exact" });
  await step("level", "level 16 -> 12 (four ArrowLeft on the slider)", () => pressKeys("#level", "ArrowLeft", 4), () => {
    for (const p of mesh()) { assert.strictEqual(p.request.level, 12); assert.match(p.caption, /144 triangles/); }
  });
  await step("shape", "shape = sphere", () => page.select("#shape", "sphere:0,0,0,1"), null, { mustChange: "mesh,exact" });

  const first = info.illumination[0].name;
  for (const m of info.illumination.slice(1).concat(info.illumination.slice(0, 1))) {
    await step("illumination model", "model = " + m.name, () => page.select("#lighting", m.name), () => {
      for (const p of current) assert.strictEqual(p.request.shading.lighting, m.name);
    }, { mustChange: m.name === first ? "mesh" : "mesh" });
    for (const param of m.params) {
      await step("illumination parameter", m.name + ": " + param.name + " up by 5 steps", () => pressKeys("#param-" + param.name, "ArrowRight", 5), () => {
        for (const p of mesh()) assert.ok(p.request.material.params[param.name] > param.default || param.default >= param.max);
      });
    }
  }
  if (!info.illumination.some((m) => m.params.length)) console.log("note: no illumination model declares parameters, so there is no parameter control to drive");

  for (const [id, key, presses, expect] of [["ka", "ka", 5, 0.15], ["kd", "kd", -10, 0.6], ["ks", "ks", -10, 0.5], ["m", "shininess", 20, 60], ["ia", "ia", -20, 0.8]]) {
    await step(id === "m" ? "m" : id.replace("k", "k_").replace("ia", "I_a"), id + " -> " + expect, () => pressKeys("#" + id, presses > 0 ? "ArrowRight" : "ArrowLeft", Math.abs(presses)), () => {
      for (const p of mesh()) assert.ok(Math.abs((id === "ia" ? p.request.ambient : p.request.material[key]) - expect) < 1e-9, JSON.stringify(p.request));
    });
  }

  await step("terms", "unlit mask: every panel black and white", () => page.select("#terms", "mask"), () => {
    for (const p of mesh()) { assert.strictEqual(p.request.shading.mode, "mask"); assert.ok(p.onlyBlackWhite, p.mode + " is not a mask"); }
  }, { mustChange: "mesh" });
  await step("terms", "ambient only: one flat colour on black", () => page.select("#terms", "ambient"), () => {
    for (const p of mesh()) { assert.deepStrictEqual(p.request.shading.terms, ["ambient"]); assert.strictEqual(p.colours, 2, p.mode + " has shading"); }
  });
  await step("terms", "+ diffuse", () => page.select("#terms", "diffuse"), () => {
    for (const p of mesh()) { assert.deepStrictEqual(p.request.shading.terms, ["ambient", "diffuse"]); assert.ok(p.colours > 2); }
  });
  await step("copy command", "with terms ambient+diffuse: a gen line and one render per mode; running them gives the panels", async () => {
    await page.click("#copy");
    await page.waitForFunction(() => document.body.dataset.copied === "1");
  }, async () => {
    const text = await page.evaluate(() => navigator.clipboard.readText());
    assert.strictEqual(text, await page.evaluate(() => window.shadelab.commandFor()));
    assert.match(text, /^shadelab gen sphere .* -o mesh\.obj\nshadelab render mesh\.obj --mode flat --terms ambient,diffuse /);
    const work = fs.mkdtempSync(path.join(server.dir, "copy-"));
    execSync(text.replace(/^shadelab /gm, JSON.stringify(shadelab) + " "), { cwd: work, stdio: "pipe" });
    for (const p of mesh()) {
      const api = path.join(work, "api-" + p.mode + ".png");
      const res = await fetch(server.url + "api/render", { method: "POST", body: JSON.stringify(p.request) });
      fs.writeFileSync(api, Buffer.from(await res.arrayBuffer()));
      const d = JSON.parse(execFileSync(shadelab, ["diff", path.join(work, p.mode + ".png"), api, "--json"]).toString());
      assert.strictEqual(d.over_threshold, 0, p.mode + ": the command's render differs from the panel: " + JSON.stringify(d));
    }
  }, { mustChange: null });
  await step("terms", "+ specular (all terms)", () => page.select("#terms", "specular"), (ps) => {
    for (const p of mesh()) assert.deepStrictEqual(p.request.shading.terms, ["ambient", "diffuse", "specular"]);
  });

  for (const [i, types] of [[1, ["directional", "spot", "off", "point"]], [2, ["point", "off", "directional"]]]) {
    for (const t of types) {
      await step("light type", "light " + i + " type = " + t, () => page.select("#l" + i + "-type", t), () => {
        const ls = mesh()[0].request.lights;
        if (t === "off") assert.strictEqual(ls.length, 1);
        else assert.strictEqual(ls[i === 1 ? 0 : ls.length - 1].type, t);
      });
    }
    for (const [a, axis] of ["x", "y", "z"].entries()) {
      await step("light position", "light " + i + " " + axis + " +1.0 (ten ArrowRight)", async () => pressKeys("#l" + i + "-" + axis, "ArrowRight", 10), (ps, before) => {
        const now = mesh()[0].request.lights[i - 1], was = before.find((p) => p.kind === "mesh").request.lights[i - 1];
        const key = now.type === "directional" ? "direction" : "position";
        assert.ok(Math.abs(now[key][a] - was[key][a] - 1) < 1e-9, JSON.stringify([now, was]));
      }, { mustChange: i === 1 ? "mesh" : "mesh" });
    }
    await step("light colour", "light " + i + " colour", () => setColour("#l" + i + "-color", i === 1 ? "#ffcc88" : "#2040ff"), () => {
      assert.deepStrictEqual(mesh()[0].request.lights[i - 1].color, i === 1 ? [1, 0.8, 0.5333] : [0.1255, 0.251, 1]);
    });
  }

  await step("light drag", "drag on the Phong panel with 'drag moves light 1': light 1 moves, the camera does not", async () => {
    await page.click("#drag-light");
    await drag(60, 30);
  }, (ps, before) => {
    const b = before.find((p) => p.kind === "mesh").request, a = mesh()[0].request;
    assert.notDeepStrictEqual(a.lights[0].position, b.lights[0].position);
    assert.deepStrictEqual(a.camera, b.camera);
  });
  await step("camera orbit", "drag on the Phong panel: the camera orbits its target", async () => {
    await page.click("#drag-camera");
    await drag(-80, 20);
  }, (ps, before) => {
    const b = before.find((p) => p.kind === "mesh").request, a = mesh()[0].request;
    assert.ok(a.camera && a.camera.eye, "no camera in the request");
    assert.notDeepStrictEqual(a.camera, b.camera);
    assert.deepStrictEqual(a.lights, b.lights);
  }, { mustChange: "all" });
  await step("panel size", "panel size 320x240", () => page.select("#size", "320x240"), () => {
    for (const p of current.filter((q) => q.kind !== "heatmap")) assert.deepStrictEqual([p.width, p.height], [320, 240]);
  }, { mustChange: "all" });

  const beforeReload = current.map((p) => p.hash);
  const url = page.url();
  assert.match(url, /m=60/);
  await step("URL state", "reload the page's URL: the same state and the same panels", () => page.goto("about:blank").then(() => page.goto(url, { waitUntil: "load" })), (ps) => {
    assert.deepStrictEqual(ps.map((p) => p.hash), beforeReload);
  }, { mustChange: null });

  const downloads = fs.mkdtempSync(path.join(server.dir, "downloads-"));
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
  await step("download figure", "download figure: one labelled PNG of all panels", async () => {
    await page.click("#download");
    await page.waitForFunction(() => document.body.dataset.figure);
  }, async () => {
    const file = path.join(downloads, "shadelab-figure.png");
    for (let i = 0; i < 100 && !fs.existsSync(file); i++) await new Promise((r) => setTimeout(r, 100));
    const [w, h] = pngSize(file);
    assert.strictEqual(w + "x" + h, await page.evaluate(() => document.body.dataset.figure));
    assert.ok(w >= 4 * 320 && h >= 2 * 240, "figure " + w + "x" + h + " does not hold 4 x 2 panels");
  }, { mustChange: null });
  await step("copy command", "with all terms: one shadelab compare line that runs", async () => {
    await page.click("#copy");
    await page.waitForFunction(() => document.body.dataset.copied === "1");  // a fresh page after the reload
  }, async () => {
    const text = await page.evaluate(() => navigator.clipboard.readText());
    assert.match(text, /^shadelab compare --shape sphere:0,0,0,1 --levels 12 --size 320x240 .*--shininess 60 .*--eye .* -o figure\.png$/);
    const work = fs.mkdtempSync(path.join(server.dir, "compare-"));
    execSync(text.replace(/^shadelab /, JSON.stringify(shadelab) + " "), { cwd: work, stdio: "pipe" });
    const [w] = pngSize(path.join(work, "figure.png"));
    assert.ok(w > 3 * 320);
  }, { mustChange: null });

  // The screenshot for docs/serve.md: the default view at 480x360.
  await page.goto(server.url + "#size=480x360", { waitUntil: "load" });
  await page.reload({ waitUntil: "load" });
  await settled();
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log("screenshot: " + screenshot);

  assert.deepStrictEqual(problems, [], "the page logged errors");
  await browser.close();
  server.child.kill("SIGTERM");
  const code = await new Promise((r) => server.child.on("exit", r));
  assert.strictEqual(code, 0, "serve did not exit cleanly on SIGTERM");
  fs.rmSync(server.dir, { recursive: true, force: true });
  console.log("\n| control | step |\n|---|---|");
  for (const [c, s] of steps) console.log("| " + c + " | " + s + " |");
  console.log("PASS: " + steps.length + " steps");
}

main().catch((e) => { console.error("FAIL: " + (e.stack || e)); process.exit(1); });
