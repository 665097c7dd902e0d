// Input-to-panels latency of the serve page, through the browser: a key on
// the m slider, until every panel shows the new state (the page's own
// stats: performance.now() at the input event to the panels shown), and
// where that time went: the server's stages (its Server-Timing header) and
// the browser's (request issued, first and last byte, multipart parsed,
// PNGs decoded, panels in the page). Medians over the rounds.
// A benchmark, not a test: it prints numbers and asserts nothing.
//   node latency_bench.js SHADELAB_BINARY [ROUNDS]
"use strict";
const path = require("path");
const { startServer, openPage } = require("./harness.js");

const shadelab = path.resolve(process.argv[2] || "");
const rounds = Number(process.argv[3] || 30);

function summary(ms) {
  const s = [...ms].sort((a, b) => a - b);
  const q = (f) => s[Math.min(s.length - 1, Math.floor(f * s.length))];
  return "median " + q(0.5).toFixed(1) + " ms, p90 " + q(0.9).toFixed(1) + " ms, min " + s[0].toFixed(1) + " ms (n=" + s.length + ")";
}

const median = (v) => { const s = [...v].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
// Medians of each stage, milliseconds. Server (Server-Timing): parse, queue,
// mesh and exact renders, finish (diffs + heatmaps + PNGs, wall; heatmap and
// encode are their sums over the panels). Browser: input -> request issued,
// issued -> first byte (the server's time and the socket), first -> last
// byte (transfer), last byte -> multipart parsed, -> PNGs decoded, -> shown.
function breakdown(timings) {
  const t = timings.filter((x) => x && x.server && x.responseEnd);
  if (!t.length) return "no stage timings";
  const stage = (f) => median(t.map(f)).toFixed(1);
  const server = ["parse", "queue", "mesh", "exact", "heatmap", "encode", "finish"].map((k) => k + " " + stage((x) => x.server[k] || 0)).join(", ");
  return "stages (median ms): server: " + server + " | browser: issue " + stage((x) => x.issued - x.input) +
         ", to first byte " + stage((x) => x.responseStart - x.issued) + ", transfer " + stage((x) => x.responseEnd - x.responseStart) +
         ", parse " + stage((x) => x.received - x.responseEnd) + ", decode " + stage((x) => x.decoded - x.blobs) +
         ", show " + stage((x) => x.shown - x.decoded);
}

async function main() {
  const server = await startServer(shadelab);
  const { browser, page } = await openPage(server.url);
  const settled = () => page.waitForFunction(() => window.shadelab.settled(), { timeout: 60000, polling: "raf" });
  for (const [label, hash] of [["sphere, 7 panels (3 modes + exact + 3 heatmaps)", "#size=480x360"],
                               ["model torus.obj, 3 panels", "#size=480x360&src=model&model=torus.obj"]]) {
    await page.goto("about:blank");
    await page.goto(server.url + hash, { waitUntil: "load" });
    await settled();
    await page.focus("#m");
    // Alternating keys (m up, down, ...): after the first two, each state's
    // renders come from the server's frame cache; then keys one way only
    // (m up each time): every state is new, every frame rendered.
    const measure = async (key) => {
      const single = [], timings = [];
      for (let i = 0; i < rounds; i++) {
        await page.keyboard.press(key(i));
        await settled();
        single.push(await page.evaluate(() => window.shadelab.stats.latencies.at(-1)));
        timings.push(await page.evaluate(() => window.shadelab.stats.timings.at(-1)));
      }
      return { single, timings };
    };
    const alternating = await measure((i) => (i % 2 ? "ArrowLeft" : "ArrowRight"));
    const fresh = await measure(() => "ArrowRight");
    // A slider held down: a key every 16 ms for a second; how long after the
    // last input the panels show it, and how many states were shown at all.
    const shownBefore = await page.evaluate(() => window.shadelab.stats.generations);
    for (let i = 0; i < 60; i++) { await page.keyboard.press("ArrowRight"); await new Promise((r) => setTimeout(r, 16)); }
    const t0 = Date.now();
    await settled();
    const tail = Date.now() - t0;
    const shown = (await page.evaluate(() => window.shadelab.stats.generations)) - shownBefore;
    console.log(label + ": one input -> all panels: " + summary(alternating.single) + "; 60 inputs in ~1 s: " + shown +
                " states shown, last input -> panels " + tail + " ms after the key stream ended");
    console.log("  " + breakdown(alternating.timings));
    console.log("  every state new (m up each time): " + summary(fresh.single));
    console.log("  " + breakdown(fresh.timings));
  }
  await browser.close();
  server.child.kill("SIGTERM");
}
main().catch((e) => { console.error(e); process.exit(1); });
