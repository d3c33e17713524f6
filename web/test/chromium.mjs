// Debian's chromium (headless, SwiftShader WebGL) through puppeteer-core, for the viewer's browser tests
// (browser.mjs, rigs.mjs): never a downloaded browser, only /usr/bin/chromium or $BIKESIM_CHROMIUM, and no network
// of its own (no proxy, no background requests).
import puppeteer from "puppeteer-core";

export const launchChromium = () => puppeteer.launch({
  executablePath: process.env.BIKESIM_CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--no-proxy-server", "--disable-background-networking", "--use-gl=angle",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1280,720"],
});

// A 1280x720 page at url whose console errors and uncaught exceptions go into consoleErrors.
export async function openPage(browser, url, consoleErrors) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 720 });
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  // A loaded 2-core machine can take a minute to start the renderer: generous timeouts, no timing asserted.
  page.setDefaultTimeout(180000);
  await page.goto(url, { waitUntil: "load", timeout: 180000 });
  return page;
}

// The RGBA pixels of a screenshot PNG, decoded in the page: a handle to { data, width } for page.evaluate, so that
// the counting runs in the page and not the whole image crosses to Node.
export const screenshotPixels = (page, png) => page.evaluateHandle(async (b64) => {
  const img = new Image();
  img.src = `data:image/png;base64,${b64}`;
  await img.decode();
  const c = document.createElement("canvas");
  c.width = img.width; c.height = img.height;
  const g = c.getContext("2d");
  g.drawImage(img, 0, 0);
  return { data: g.getImageData(0, 0, c.width, c.height).data, width: c.width };
}, Buffer.from(png).toString("base64"));
