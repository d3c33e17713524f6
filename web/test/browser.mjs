// The viewer in Debian's chromium (headless, SwiftShader WebGL) through puppeteer-core, against the bridge and a
// daemon on the virtual rig: no console errors; the HUD shows RUNNING and the speed; the daemon held at roll +20°
// and -20° (reset --x0-deg with run.autostart = false: the model waits in READY at x0) gives screenshots whose frame-coloured pixels move right and left;
// chase and rider screenshots; replay of a CSV to its last row.
// Usage: node browser.mjs URL BIKESIMCTL SOCKET OUT_DIR REPLAY_CSV [expected speed m/s]
import { execFileSync } from "node:child_process";
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { launchChromium, openPage, screenshotPixels } from "./chromium.mjs";

const [url, ctl, socket, outDir, replayCsv, speedText = "5.00"] = process.argv.slice(2);
mkdirSync(outDir, { recursive: true });
let failures = 0;
const check = (what, ok) => { console.log(`${ok ? "ok  " : "FAIL"} - ${what}`); if (!ok) failures++; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const ctlRun = (...args) => execFileSync(ctl, ["--socket", socket, ...args], { encoding: "utf8" });

const browser = await launchChromium();
const consoleErrors = [];
try {
  const page = await openPage(browser, url, consoleErrors);
  const text = (id) => page.$eval(`#${id}`, (e) => e.textContent);
  const waitFor = async (what, fn, timeout_ms = 60000) => {
    const end = Date.now() + timeout_ms;
    while (Date.now() < end) { if (await fn()) return true; await sleep(100); }
    return false;
  };
  check("HUD shows RUNNING", await waitFor("running", async () => (await text("hud-state")) === "RUNNING"));
  check(`HUD shows the speed ${speedText} m/s (${await text("hud-speed")})`, (await text("hud-speed")).startsWith(speedText));
  check(`HUD shows a pose rate (${await text("hud-rate")})`, await waitFor("rate", async () => parseInt(await text("hud-rate")) > 0));

  // Pixel centroid of the (red) frame colour, computed in the page from the screenshot PNG.
  const centroid = async (png) => page.evaluate(({ data: d, width }) => {
    let n = 0, sx = 0, sy = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
      if (r > 110 && r > 2.2 * gg && r > 2.2 * b) { const p = i / 4; sx += p % width; sy += Math.floor(p / width); n++; }
    }
    return { n, x: sx / n, y: sy / n };
  }, await screenshotPixels(page, png));

  const holdAt = async (rollDeg) => {
    ctlRun("reset", "--x0-deg", `${rollDeg},0,0,0`);
    let shown = "";
    const ok = await waitFor(`roll ${rollDeg}`, async () => {
      shown = `HUD roll ${await text("hud-roll")}, state ${await text("hud-state")}`;
      return Math.abs(parseFloat(await text("hud-roll")) - rollDeg) < 1.5 && (await text("hud-state")) === "READY";
    });
    check(`held at roll ${rollDeg}°: ${shown}`, ok);
    await sleep(500); // the interpolation and the chase camera settle
    await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "hidden")));
    const png = await page.screenshot({ type: "png" });
    await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "")));
    writeFileSync(join(outDir, `roll${rollDeg > 0 ? "+" : ""}${rollDeg}.png`), png);
    return centroid(png);
  };
  const right = await holdAt(20);
  const left = await holdAt(-20);
  console.log(JSON.stringify({ right, left }));
  check(`frame pixels found in both (${right.n}, ${left.n})`, right.n > 500 && left.n > 500);
  // Chase camera behind the bicycle: a lean to the right (phi > 0, Meijaard's convention) moves the frame right.
  check(`roll +20° puts the frame right of roll -20° (centroid x ${right.x.toFixed(1)} vs ${left.x.toFixed(1)} px)`,
    right.x - left.x > 10);
  ctlRun("reset");
  ctlRun("resume");
  await waitFor("running again", async () => (await text("hud-state")) === "RUNNING");
  await sleep(1500);
  writeFileSync(join(outDir, "viewer-chase.png"), await page.screenshot({ type: "png" }));
  await page.click("#camera-button");
  check("camera switches to the rider's view", (await text("camera-button")) === "camera: rider");
  await sleep(800);
  writeFileSync(join(outDir, "viewer-rider.png"), await page.screenshot({ type: "png" }));
  await page.click("#camera-button");

  // Replay: a fig3a-rig-log-style CSV at 4x reaches its last row.
  await page.select("#replay-speed", "4");
  const input = await page.$("#replay-file");
  await input.uploadFile(replayCsv);
  const reached = await waitFor("replay end", () => page.evaluate(() => {
    const r = window.__bikesim.replay;
    return r.rows > 0 && r.done && r.row === r.rows - 1;
  }), 30000);
  const replay = await page.evaluate(() => window.__bikesim.replay);
  check(`replay of ${replayCsv} reaches its last row (row ${replay.row + 1} of ${replay.rows}${replay.error ? ", " + replay.error : ""})`, reached);
  writeFileSync(join(outDir, "viewer-replay.png"), await page.screenshot({ type: "png" }));
  const stats = await page.evaluate(() => ({ fps: window.__bikesim.stats.fps, rigs: window.__bikesim.stats.rigs }));
  console.log(JSON.stringify(stats));
} finally {
  await browser.close();
}
check(`no console errors (${consoleErrors.join(" | ")})`, consoleErrors.length === 0);
console.log(`${failures === 0 ? "PASS" : "FAIL"}: browser (${failures} failed checks)`);
process.exit(failures ? 1 : 0);
