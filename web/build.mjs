// Bundles the viewer into dist/ (index.html, viewer.css, viewer.js with three.js and uPlot inside).
import { build } from "esbuild";
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] ?? join(here, "dist");
mkdirSync(out, { recursive: true });
await build({
  entryPoints: [join(here, "src/main.ts")],
  bundle: true,
  minify: true,
  sourcemap: true,
  format: "iife",
  target: "es2020",
  outfile: join(out, "viewer.js"),
  logLevel: "warning",
});
// uPlot's stylesheet is imported by main.ts: esbuild writes it next to viewer.js as viewer.css; ours is appended.
import { readFileSync, writeFileSync } from "node:fs";
const bundled = readFileSync(join(out, "viewer.css"), "utf8");
writeFileSync(join(out, "viewer.css"), bundled + "\n" + readFileSync(join(here, "viewer.css"), "utf8"));
copyFileSync(join(here, "index.html"), join(out, "index.html"));
