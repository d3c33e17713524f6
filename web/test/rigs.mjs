// Several rigs, one world (issue 13): the viewer in Debian's chromium (headless, SwiftShader WebGL) through
// puppeteer-core, against one bikesim-bridge (--source dds) and three daemons on one DDS domain. Checks: the page
// knows exactly the expected rig ids, a live pose places one bicycle per rig in the same frame, every rig's pose
// advances, and a screenshot shows the three frame colours (the viewer gives each rig its own colour).
// Usage: node rigs.mjs URL OUT_PNG RIG_ID...   (the camera follows the first rig id: ?rig=ID)
import { writeFileSync } from "node:fs";
import { launchChromium, openPage, screenshotPixels } from "./chromium.mjs";

const [url, outPng, ...expected] = process.argv.slice(2);
let failures = 0;
const check = (what, ok) => { console.log(`${ok ? "ok  " : "FAIL"} - ${what}`); if (!ok) failures++; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const browser = await launchChromium();
const consoleErrors = [];
try {
  const page = await openPage(browser, `${url}?rig=${encodeURIComponent(expected[0])}`, consoleErrors);
  const state = () => page.evaluate(() => ({
    rigs: [...window.__bikesim.stats.rigs].sort(), drawn: window.__bikesim.stats.drawn_rigs,
    frames: window.__bikesim.stats.frames, hudRig: document.getElementById("hud-rig").textContent,
    hudState: document.getElementById("hud-state").textContent,
  }));
  const end = Date.now() + 90000;
  let s = await state();
  while (Date.now() < end && !(s.rigs.length >= expected.length && s.drawn >= expected.length)) {
    await sleep(200);
    s = await state();
  }
  check(`the page knows the rigs ${JSON.stringify(s.rigs)} = ${JSON.stringify([...expected].sort())}`,
    JSON.stringify(s.rigs) === JSON.stringify([...expected].sort()));
  check(`one bicycle per rig placed by a live pose in the last frame (drawn_rigs ${s.drawn})`,
    s.drawn === expected.length);
  check(`the HUD follows ${expected[0]} (shows "${s.hudRig}", ${s.hudState})`, s.hudRig === expected[0]);

  // Every rig's newest pose advances (each daemon is running, none stands in for another).
  const cycles = () => page.evaluate(() => Object.fromEntries(
    window.__bikesim.stats.rigs.map((id) => [id, window.__bikesim.stats.newest_cycle?.[id] ?? -1])));
  const c0 = await cycles();
  await sleep(1500);
  const c1 = await cycles();
  for (const id of expected) check(`rig ${id}: its pose cycle advances (${c0[id]} -> ${c1[id]})`, c1[id] > c0[id]);

  // The three bicycles on screen: pixels of each rig's frame colour (red, blue, green: the viewer's first three).
  await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "hidden")));
  const png = await page.screenshot({ type: "png" });
  writeFileSync(outPng, png);
  const counts = await page.evaluate(({ data: d }) => {
    const n = { red: 0, blue: 0, green: 0 };
    for (let i = 0; i < d.length; i += 4) {
      const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
      if (r > 110 && r > 2.2 * gg && r > 2.2 * b) n.red++;               // 0xd62728
      else if (b > 80 && b > 1.2 * gg && b > 2.5 * r) n.blue++;           // 0x1f77b4
      else if (gg > 100 && gg > 2.2 * r && gg > 2.2 * b) n.green++;      // 0x2ca02c
    }
    return n;
  }, await screenshotPixels(page, png));
  console.log(JSON.stringify(counts));
  // The bicycles ride one behind the other, so the nearer ones hide part of the farther ones: some pixels each.
  for (const [colour, n] of Object.entries(counts)) check(`a ${colour} bicycle frame on screen (${n} px)`, n > 5);
} finally {
  await browser.close();
}
check(`no console errors (${consoleErrors.join(" | ")})`, consoleErrors.length === 0);
console.log(`${failures === 0 ? "PASS" : "FAIL"}: rigs (${failures} failed checks)`);
process.exit(failures ? 1 : 0);
