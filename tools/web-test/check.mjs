// The app in a real browser: Debian's Chromium (never a downloaded one) driven by
// playwright-core, the page served on 127.0.0.1 by `tools/web.sh serve`.
//
//   node tools/web-test/check.mjs BASE_URL OUT_DIR
//
// For every scene, on WebGL2 (`?backend=gl`) and on WebGPU (SwiftShader's adapter, no backend
// parameter): open it, wait for the ready signal (`document.title == "cgar — NAME"`), take a
// screenshot, and fail on any console error, page error or a blank view (the grey-level
// spread of the central region, as the native screenshots are judged). Then three
// interactions: drag in the vectors view (the panel's numbers change), move the cloth's
// first slider (the picture changes), open a model through the page's file input (the
// lighting scene shows it). The live AR scene without a camera and with a refused one (the
// view says so), and with CGAR_FAKE_CAMERA=DIR Chromium's fake camera playing DIR/video.y4m:
// the page's `cgar-track` lines saved for tools/aruco/fake_camera.py check, and the "Print a
// marker" button's download. Prints one JSON line per check and a summary; exits 1 on failure.
import { chromium } from "playwright-core";
import { PNG } from "pngjs";
import fs from "node:fs";
import path from "node:path";

const [base, outDir] = process.argv.slice(2);
if (!base || !outDir) {
  console.error("usage: node check.mjs BASE_URL OUT_DIR");
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const VIEWPORT = { width: 1280, height: 720 };
const READY_MS = 120000;

const BROWSER_ARGS = [
    "--no-sandbox", // root in CI
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--enable-unsafe-webgpu",
    "--use-webgpu-adapter=swiftshader",
    // without a Vulkan compositor a headless screenshot of a WebGPU canvas comes back white
    "--use-vulkan=swiftshader",
    "--enable-features=Vulkan",
    // no network beyond 127.0.0.1
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    "--no-first-run",
];
/** Debian's Chromium, headless, with `extra` switches (a fake camera). */
const launch = (extra = []) => chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: [...BROWSER_ARGS, ...extra],
});
// No camera device exists here: this browser has none (the live AR scene says so).
const browser = await launch();

/** The grey-level spread of the central region (x in [w/5, 3w/4), y in [h/8, 7h/8)). */
function spread(png) {
  const { width: w, height: h, data } = png;
  let sum = 0, sum2 = 0, n = 0;
  for (let y = Math.floor(h / 8); y < Math.floor((h * 7) / 8); y++) {
    for (let x = Math.floor(w / 5); x < Math.floor((w * 3) / 4); x++) {
      const i = 4 * (y * w + x);
      const l = data[i] + data[i + 1] + data[i + 2];
      sum += l; sum2 += l * l; n++;
    }
  }
  const mean = sum / n;
  return Math.sqrt(Math.max(0, sum2 / n - mean * mean));
}

/** Pixels that differ between two screenshots inside a rectangle. */
function changed(a, b, x0, y0, x1, y1) {
  let count = 0;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const i = 4 * (y * a.width + x);
      if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) +
          Math.abs(a.data[i + 2] - b.data[i + 2]) > 24) count++;
    }
  }
  return count;
}

// Every scene the app registers: the page writes the registry's names into <body
// data-cgar-scenes> (CGAR_SCENES="a b" narrows the run by hand).
async function registeredScenes() {
  const page = await browser.newPage({ viewport: VIEWPORT });
  await page.goto(base + "/?backend=gl");
  await page.waitForFunction(() => (document.body.dataset.cgarScenes || "").length > 0, null, { timeout: READY_MS });
  const names = await page.evaluate(() => document.body.dataset.cgarScenes);
  await page.close();
  return names.split(" ");
}
const SCENES = process.env.CGAR_SCENES ? process.env.CGAR_SCENES.split(" ") : await registeredScenes();
console.log(JSON.stringify({ scenes: SCENES }));

const failures = [];
const report = (o) => {
  console.log(JSON.stringify(o));
  if (!o.ok) failures.push(o);
};

/** Opens `scene` on `backend` ("gl" or "webgpu"), with `extra` appended to the query (such as
 * "&preset=lecture"); resolves to { page, errors, ms }. */
async function open(scene, backend, extra = "") {
  const page = await browser.newPage({ viewport: VIEWPORT });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const query = (backend === "gl" ? `?scene=${scene}&backend=gl` : `?scene=${scene}`) + extra;
  await page.goto(base + "/" + query);
  await page.waitForFunction((t) => document.title === t, `cgar — ${scene}`, { timeout: READY_MS });
  const ms = await page.evaluate(() => performance.now());
  return { page, errors, ms };
}

/** Median interval between animation frames over about two seconds (ms). */
async function frameMedian(page) {
  return page.evaluate(() => new Promise((resolve) => {
    const dts = [];
    let last = performance.now();
    const t0 = last;
    function tick(now) {
      dts.push(now - last);
      last = now;
      if (now - t0 < 2000 && dts.length < 240) requestAnimationFrame(tick);
      else { dts.sort((a, b) => a - b); resolve(dts[Math.floor(dts.length / 2)]); }
    }
    requestAnimationFrame(tick);
  }));
}

const shot = async (page, file) => PNG.sync.read(await page.screenshot({ path: file }));

for (const backend of ["gl", "webgpu"]) {
  for (const scene of SCENES) {
    const check = { check: "scene", scene, backend };
    try {
      const { page, errors, ms } = await open(scene, backend);
      await page.waitForTimeout(500);
      const png = await shot(page, path.join(outDir, `${scene}-${backend}.png`));
      const s = spread(png);
      const frame_ms = await frameMedian(page);
      const adapter = await page.evaluate(() => document.body.dataset.cgarAdapter || "");
      Object.assign(check, { first_frame_ms: Math.round(ms), spread: +s.toFixed(1), frame_ms: +frame_ms.toFixed(1), adapter, errors });
      // the adapter is the one asked for: a WebGPU pass that fell back to WebGL2 would only
      // run the WebGL2 checks twice (wgpu's Backend names: BrowserWebGpu, Gl)
      const wanted = backend === "gl" ? "Gl:" : "BrowserWebGpu:";
      check.adapter_ok = adapter.startsWith(wanted);
      check.ok = errors.length === 0 && s > 8 && check.adapter_ok;
      await page.close();
    } catch (e) {
      Object.assign(check, { ok: false, error: String(e) });
    }
    report(check);
  }
}

// Interactions (WebGL2, the fallback every browser has).
try {
  const { page, errors } = await open("vectors", "gl");
  await page.waitForTimeout(300);
  const before = await shot(page, path.join(outDir, "drag-before.png"));
  const cx = Math.round(VIEWPORT.width * 0.45), cy = Math.round(VIEWPORT.height * 0.5);
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 60, cy - 40, { steps: 8 });
  await page.mouse.up();
  await page.waitForTimeout(300);
  const after = await shot(page, path.join(outDir, "drag-after.png"));
  const panel = changed(before, after, Math.round(VIEWPORT.width * 0.75), 0, VIEWPORT.width, VIEWPORT.height);
  report({ check: "drag a vector", panel_pixels_changed: panel, errors, ok: panel > 50 && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "drag a vector", ok: false, error: String(e) }); }

try {
  const { page, errors } = await open("cloth", "gl");
  await page.waitForTimeout(300);
  // the first slider of the panel: found as the panel's first wide horizontal rail
  const before = await shot(page, path.join(outDir, "slider-before.png"));
  const rail = findRail(before);
  if (!rail) throw new Error("no slider rail found in the panel");
  await page.mouse.click(rail.x0 + 4, rail.y);
  await page.waitForTimeout(800);
  const after = await shot(page, path.join(outDir, "slider-after.png"));
  const view = changed(before, after, Math.round(VIEWPORT.width * 0.2), Math.round(VIEWPORT.height * 0.125),
    Math.round(VIEWPORT.width * 0.75), Math.round(VIEWPORT.height * 0.875));
  // the cloth moves on its own, so the slider's own number (right of its rail) must change too
  const number = changed(before, after, rail.x1, rail.y - 9, Math.min(VIEWPORT.width, rail.x1 + 80), rail.y + 9);
  report({ check: "move a cloth slider", rail, number_pixels_changed: number, view_pixels_changed: view, errors,
    ok: number > 20 && view > 200 && errors.length === 0 });
  // the settings persist (local storage, saved within a second) and the URL names the scene:
  // a reload finds the cloth scene with the slider where it was moved
  await page.waitForTimeout(1500);
  const url = page.url();
  await page.reload();
  await page.waitForFunction((t) => document.title === t, "cgar — cloth", { timeout: READY_MS });
  await page.waitForTimeout(300);
  const reloaded = await shot(page, path.join(outDir, "slider-reloaded.png"));
  // the slider's number (the rail itself is drawn hovered in `after`: the pointer is on it)
  const region = (a, b) => changed(a, b, rail.x1, rail.y - 9, Math.min(VIEWPORT.width, rail.x1 + 80), rail.y + 9);
  const kept = region(after, reloaded), reset = region(before, reloaded);
  report({ check: "reload keeps the scene and the slider", url, number_pixels_vs_moved: kept,
    number_pixels_vs_default: reset, errors, ok: url.includes("scene=cloth") && kept < 10 && reset > 20 && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "move a cloth slider", ok: false, error: String(e) }); }

try {
  const { page, errors } = await open("lighting", "gl");
  await page.waitForTimeout(300);
  const model = process.env.CGAR_WEB_MODEL;
  const before = await shot(page, path.join(outDir, "model-before.png"));
  await page.setInputFiles("#cgar-file", model);
  await page.waitForFunction(() => (document.body.dataset.cgarModel || "").length > 0, null, { timeout: 60000 });
  const message = await page.evaluate(() => document.body.dataset.cgarModel);
  await page.waitForTimeout(800);
  const after = await shot(page, path.join(outDir, "model-after.png"));
  const view = changed(before, after, Math.round(VIEWPORT.width * 0.2), Math.round(VIEWPORT.height * 0.125),
    Math.round(VIEWPORT.width * 0.75), Math.round(VIEWPORT.height * 0.875));
  report({ check: "open a model file", message, view_pixels_changed: view, errors,
    ok: message.startsWith("opened") && view > 200 && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "open a model file", ok: false, error: String(e) }); }

// Several files at once, as the picker allows: spot's OBJ with its MTL but not the PNG the
// MTL names is an error naming the PNG (so the MTL was read); with the PNG spot opens.
try {
  const { page, errors } = await open("lighting", "gl");
  await page.waitForTimeout(300);
  const spot = (f) => path.join("assets/models/spot", f);
  const before = await shot(page, path.join(outDir, "files-before.png"));
  await page.setInputFiles("#cgar-file", [spot("spot_textured.obj"), spot("spot.mtl")]);
  await page.waitForFunction(() => (document.body.dataset.cgarModel || "").length > 0, null, { timeout: 60000 });
  const partial = await page.evaluate(() => document.body.dataset.cgarModel);
  await page.setInputFiles("#cgar-file", [spot("spot_textured.obj"), spot("spot.mtl"), spot("spot_texture.png")]);
  await page.waitForFunction(() => (document.body.dataset.cgarModel || "").startsWith("opened"), null, { timeout: 60000 });
  const message = await page.evaluate(() => document.body.dataset.cgarModel);
  await page.waitForTimeout(800);
  const after = await shot(page, path.join(outDir, "files-after.png"));
  const view = changed(before, after, Math.round(VIEWPORT.width * 0.2), Math.round(VIEWPORT.height * 0.125),
    Math.round(VIEWPORT.width * 0.75), Math.round(VIEWPORT.height * 0.875));
  report({ check: "open a model with its MTL and texture", partial, message, view_pixels_changed: view, errors,
    ok: partial.includes("could not open spot_textured.obj") && partial.includes("spot_texture.png")
      && message === "opened spot_textured.obj" && view > 200 && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "open a model with its MTL and texture", ok: false, error: String(e) }); }

// A settings file through the page's file picker (File → Load settings…): the app opens the
// scene it names (the cloth), so the URL follows.
try {
  const { page, errors } = await open("vectors", "gl");
  await page.setInputFiles("#cgar-file", "crates/cgar-app/tests/fixtures/settings-v1.json");
  await page.waitForFunction(() => location.search.includes("scene=cloth"), null, { timeout: 60000 });
  report({ check: "load a settings file", url: page.url(), errors, ok: errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "load a settings file", ok: false, error: String(e) }); }

// ?preset=ID loads a preset: Übung 2.1's matrices change the panel's numbers against the
// scene's default (the lecture's Lotta system), and an unknown preset is refused on the page.
try {
  const plain = await open("matrices", "gl");
  await plain.page.waitForTimeout(300);
  const before = await shot(plain.page, path.join(outDir, "preset-before.png"));
  await plain.page.close();
  const { page, errors } = await open("matrices", "gl", "&preset=2.1");
  await page.waitForTimeout(300);
  const after = await shot(page, path.join(outDir, "preset-after.png"));
  const panel = changed(before, after, Math.round(VIEWPORT.width * 0.75), 0, VIEWPORT.width, VIEWPORT.height);
  report({ check: "open a scene with ?preset=2.1", panel_pixels_changed: panel, errors,
    ok: panel > 200 && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "open a scene with ?preset=2.1", ok: false, error: String(e) }); }

// The page says what it loads (bytes of the wasm), then the first frame replaces the line;
// the URL takes the scene shown (history.replaceState) with the other parameters kept.
try {
  const page = await browser.newPage({ viewport: VIEWPORT });
  const lines = [];
  page.on("console", (m) => { if (m.type() === "error") lines.push(m.text()); });
  await page.goto(base + "/?backend=gl&lang=x");
  await page.waitForFunction(() => document.title.startsWith("cgar — "), null, { timeout: READY_MS });
  const seen = await page.evaluate(() => ({
    bytes: Number(document.body.dataset.cgarWasmBytes || 0),
    first_frame_ms: Number(document.body.dataset.cgarFirstFrameMs || 0),
    loading_gone: document.getElementById("cgar-loading") === null,
    graphics: document.body.dataset.cgarGraphics,
  }));
  await page.waitForTimeout(500);
  const url = page.url();
  report({ check: "loading line, first frame, URL", ...seen, url, errors: lines,
    ok: seen.bytes > 1e6 && seen.first_frame_ms > 0 && seen.loading_gone && url.includes("scene=vectors") &&
      url.includes("backend=gl") && url.includes("lang=x") && lines.length === 0 });
  await page.close();
} catch (e) { report({ check: "loading line, first frame, URL", ok: false, error: String(e) }); }

// A browser with neither WebGPU nor WebGL2 (Chromium's --disable-3d-apis): a sentence saying
// so, and no wasm fetched.
try {
  // without the switches that give the other checks SwiftShader's WebGPU adapter
  const bare = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true,
    args: ["--no-sandbox", "--disable-3d-apis", "--disable-background-networking", "--no-first-run"] });
  const page = await bare.newPage({ viewport: VIEWPORT });
  await page.goto(base + "/?scene=vectors");
  await page.waitForFunction(() => (document.getElementById("cgar-error")?.textContent || "").length > 0,
    null, { timeout: READY_MS });
  const message = await page.evaluate(() => document.getElementById("cgar-error").textContent);
  const bytes = await page.evaluate(() => document.body.dataset.cgarWasmBytes || "");
  report({ check: "no WebGPU, no WebGL2", message, ok: message.includes("neither WebGPU nor WebGL2") && bytes === "" });
  await bare.close();
} catch (e) { report({ check: "no WebGPU, no WebGL2", ok: false, error: String(e) }); }

/** Opens `query`, which the page must refuse: `ok(message)` judges the error it shows. */
async function refused(check, query, ok) {
  try {
    const page = await browser.newPage({ viewport: VIEWPORT });
    await page.goto(base + "/" + query);
    await page.waitForFunction(() => (document.getElementById("cgar-error")?.textContent || "").length > 0,
      null, { timeout: READY_MS });
    const message = await page.evaluate(() => document.getElementById("cgar-error").textContent);
    report({ check, message, ok: ok(message) });
    await page.close();
  } catch (e) { report({ check, ok: false, error: String(e) }); }
}

await refused("an unknown preset is refused", "?scene=matrices&preset=no-such&backend=gl",
  (m) => m.includes("has no preset"));

// Exercise mode in the browser: ?exercise=1.7 opens Übung 1.7 with the keyboard in its answer
// field; a typed wrong answer, then a right one (Enter checks), each reach the page as the
// verdict the checker gives (data-cgar-verdict, the line `lecture -- check` prints).
try {
  const { page, errors } = await open("vectors", "gl", "&exercise=1.7");
  await page.bringToFront();
  // the answer field has the keyboard once egui's text input (a hidden <input>) is focused
  const keyboard = () => page.waitForFunction(() => document.activeElement?.tagName === "INPUT",
    null, { timeout: READY_MS });
  const verdict = async (typed) => {
    await keyboard();
    await page.evaluate(() => { delete document.body.dataset.cgarVerdict; });
    // clear what the field holds (the last answer), then type and check with Enter
    await page.keyboard.press("Control+A");
    await page.keyboard.press("Backspace");
    await page.waitForTimeout(200);
    await page.keyboard.type(typed);
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => (document.body.dataset.cgarVerdict || "").length > 0,
      null, { timeout: READY_MS });
    const v = JSON.parse(await page.evaluate(() => document.body.dataset.cgarVerdict));
    // Enter gives the keyboard back to the field on the next frame
    await page.waitForTimeout(300);
    return v;
  };
  // (−1, 2)·(1, 2) = 3 ≠ 0; (4, 2) is twice the perpendicular (2, 1)
  const wrong = await verdict("1 2");
  const right = await verdict("4 2");
  await shot(page, path.join(outDir, "exercise-1.7.png"));
  report({ check: "an exercise typed in the browser", wrong, right, errors,
    ok: wrong?.correct === false && wrong.wrong?.[0] === "perpendicular vector"
      && right?.correct === true && errors.length === 0 });
  await page.close();
} catch (e) { report({ check: "an exercise typed in the browser", ok: false, error: String(e) }); }

await refused("an exercise of another scene is refused", "?scene=vectors&exercise=2.1&backend=gl",
  (m) => m.includes("has no exercise") && m.includes("1.7"));

// The live AR scene without a camera: the view says why and plays the synthetic camera.
// No device (this machine has none), then a refused permission (a fake device, every
// permission prompt denied).
for (const [label, b] of [["no camera", browser],
  ["camera refused", await launch(["--use-fake-device-for-media-stream", "--deny-permission-prompts"])]]) {
  try {
    const page = await b.newPage({ viewport: VIEWPORT });
    const errors = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(base + "/?scene=live-ar&backend=gl");
    await page.waitForFunction(() => {
      const c = document.body.dataset.cgarCamera || "starting";
      return c !== "starting" && document.title === "cgar — live-ar";
    }, null, { timeout: READY_MS });
    const camera = await page.evaluate(() => document.body.dataset.cgarCamera);
    await page.waitForTimeout(500);
    const png = await shot(page, path.join(outDir, `live-ar-${label.replace(" ", "-")}.png`));
    const s = spread(png);
    report({ check: `live-ar: ${label}`, camera, spread: +s.toFixed(1), errors,
      ok: camera.startsWith(label) && camera.includes("synthetic camera") && s > 8 && errors.length === 0 });
    await page.close();
  } catch (e) { report({ check: `live-ar: ${label}`, ok: false, error: String(e) }); }
}

// Chromium's fake camera plays CGAR_FAKE_CAMERA/video.y4m (tools/aruco/fake_camera.py make)
// into ?scene=live-ar&log=track: every processed frame's `cgar-track {json}` console line is
// kept in OUT/track-BACKEND.jsonl for fake_camera.py check (the poses against the truth).
const fake = process.env.CGAR_FAKE_CAMERA;
if (fake) {
  const camBrowser = await launch(["--use-fake-device-for-media-stream", "--use-fake-ui-for-media-stream",
    `--use-file-for-fake-video-capture=${path.join(fake, "video.y4m")}`]);
  for (const backend of ["gl", "webgpu"]) {
    const check = { check: "live-ar: fake camera", backend };
    try {
      const page = await camBrowser.newPage({ viewport: VIEWPORT });
      const errors = [], lines = [], at = [];
      page.on("console", (m) => {
        if (m.type() === "error") errors.push(m.text());
        if (m.type() === "log" && m.text().startsWith("cgar-track ")) {
          lines.push(m.text().slice("cgar-track ".length));
          at.push(Date.now());
        }
      });
      page.on("pageerror", (e) => errors.push(String(e)));
      const query = "?scene=live-ar&dictionary=aruco-4x4-50&side=0.05&fx=800&fy=800&cx=319.5&cy=239.5&log=track" +
        (backend === "gl" ? "&backend=gl" : "");
      await page.goto(base + "/" + query);
      await page.waitForFunction(() => document.title === "cgar — live-ar", null, { timeout: READY_MS });
      const t0 = Date.now();
      while (lines.length < 40 && Date.now() - t0 < 60000) await page.waitForTimeout(250);
      const camera = await page.evaluate(() => document.body.dataset.cgarCamera || "");
      const track_ms = await page.evaluate(() => document.body.dataset.cgarTrackMs || "");
      await shot(page, path.join(outDir, `live-ar-camera-${backend}.png`));
      fs.writeFileSync(path.join(outDir, `track-${backend}.jsonl`), lines.join("\n") + "\n");
      const gaps = at.slice(1).map((t, i) => t - at[i]).sort((a, b) => a - b);
      const frame_ms = gaps.length ? gaps[gaps.length >> 1] : null;
      let parsed = true;
      try { lines.forEach((l) => JSON.parse(l)); } catch { parsed = false; }
      Object.assign(check, { camera, lines: lines.length, detect_pose_ms_median: track_ms, camera_frame_ms: frame_ms,
        camera_fps: frame_ms ? +(1000 / frame_ms).toFixed(1) : 0, errors });
      // the print button: the live AR scene's marker as a 300 dpi PNG download
      if (backend === "gl") {
        const [download] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }),
          page.click("#cgar-print-marker")]);
        const file = path.join(outDir, download.suggestedFilename());
        await download.saveAs(file);
        const bytes = fs.readFileSync(file);
        const sheet = PNG.sync.read(bytes);
        const dpi = pngDpi(bytes);
        Object.assign(check, { printed: download.suggestedFilename(), sheet: [sheet.width, sheet.height], dpi });
        // 50 mm at 300 dpi is 591 px of black square, with the margins around it
        check.printed_ok = download.suggestedFilename() === "marker-aruco-4x4-50-7-50mm.png" &&
          sheet.width > 591 && Math.abs(dpi - 300) < 0.1;
      }
      check.ok = errors.length === 0 && parsed && lines.length >= 20 && camera === "playing 640×480" &&
        check.printed_ok !== false;
      await page.close();
    } catch (e) {
      Object.assign(check, { ok: false, error: String(e) });
    }
    report(check);
  }
  await camBrowser.close();
}

await browser.close();
console.log(JSON.stringify({ summary: true, failures: failures.length }));
process.exit(failures.length ? 1 : 0);

/** A PNG's resolution from its pHYs chunk, dots per inch (0 without one). */
function pngDpi(bytes) {
  for (let i = 8; i + 8 <= bytes.length;) {
    const len = bytes.readUInt32BE(i), type = bytes.toString("latin1", i + 4, i + 8);
    if (type === "pHYs" && bytes[i + 16] === 1) return bytes.readUInt32BE(i + 8) * 0.0254;
    i += 12 + len;
  }
  return 0;
}

/** The first egui slider rail in the right-hand panel: a run of ≥ 60 equal, non-background
 * pixels on one row with the panel background 7 rows above and below (thin, not a button), scanning
 * from the top. */
function findRail(png) {
  const { width: w, height: h, data } = png;
  // from left of the panel's usual edge (a panel widened by its content starts further left);
  // the 3D view's long flat runs are rejected below (no panel colour above and below them)
  const x0 = Math.round(w * 0.62);
  for (let y = 40; y < h - 10; y++) {
    let run = 0, start = 0;
    for (let x = x0; x < w - 4; x++) {
      const i = 4 * (y * w + x), j = i - 4;
      const same = Math.abs(data[i] - data[j]) + Math.abs(data[i + 1] - data[j + 1]) + Math.abs(data[i + 2] - data[j + 2]) < 3;
      const bg = Math.abs(data[i] - data[4 * (y * w + w - 2)]) < 3;
      if (same && !bg) { if (run === 0) start = x; run++; } else {
        // a rail is thin: 7 rows above and below it is the panel again (a button, such as the
        // preset buttons above the panel, is taller); a separator is thin too, but spans the
        // panel, where a slider's rail leaves room for its number and label
        if (run >= 60 && run < 0.15 * w) {
          const mid = (start + x) >> 1;
          const panelAt = (yy) => {
            const k = 4 * (yy * w + mid), b = 4 * (yy * w + w - 2);
            return Math.abs(data[k] - data[b]) + Math.abs(data[k + 1] - data[b + 1]) + Math.abs(data[k + 2] - data[b + 2]) < 6;
          };
          if (y >= 7 && panelAt(y - 7) && panelAt(y + 7)) return { x0: start, x1: x, y };
        }
        run = 0;
      }
    }
  }
  return null;
}
