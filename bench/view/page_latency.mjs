// Pose-to-screen latency in headless chromium: the page records, for every pose, CLOCK_REALTIME of the first frame
// that shows it minus the pose's stamp_ns. Prints JSON {p50_ms, p99_ms, samples, fps}.
// Usage: node page_latency.mjs URL SECONDS
import puppeteer from "puppeteer-core";

const [url, seconds] = [process.argv[2], Number(process.argv[3] ?? 20)];
const browser = await puppeteer.launch({
  executablePath: process.env.BIKESIM_CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--no-proxy-server", "--disable-background-networking", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1280,720"],
});
const page = await browser.newPage();
await page.setViewport({ width: 1280, height: 720 });
await page.goto(url, { waitUntil: "load", timeout: 180000 });
await new Promise((r) => setTimeout(r, 5000)); // warm-up: connection, clock offset
await page.evaluate(() => { window.__bikesim.stats.latency_ms.length = 0; window.__bikesim.stats.frames = 0; });
const t0 = Date.now();
await new Promise((r) => setTimeout(r, seconds * 1000));
const r = await page.evaluate(() => ({ lat: window.__bikesim.stats.latency_ms.slice(), frames: window.__bikesim.stats.frames,
  delay: window.__bikesim.stats.interp_delay_ms }));
const elapsed_s = (Date.now() - t0) / 1000;
await browser.close();
const sorted = r.lat.sort((a, b) => a - b);
const q = (p) => sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
console.log(JSON.stringify({ p50_ms: q(0.5), p99_ms: q(0.99), samples: sorted.length, fps: r.frames / elapsed_s,
  interp_delay_ms: r.delay }));
