// The live-view page in headless Chromium (puppeteer-core, Debian's chromium): screenshots with
// the page's fixed front camera, and where the wire's colours are in them compared with the
// known shapes projected by this script (not by the page); the page's console errors; its rate
// of animation frames that drew new data. The test (view_test.cpp) publishes the shapes over
// DDS and switches from shape 1 to shape 2 when the file OUT/phase1.done appears.
// usage: node page_test.js CHROMIUM URL SHAPES_JSON OUT_DIR
// SHAPES_JSON: {camera:{cx,cy,cz,ppm,width,height}, estimate1, truth1, estimate2, truth2: [[x,y,z],…],
//               colors:{estimate:[r,g,b], truth:[r,g,b]} (0..255), radius_px}
const puppeteer = require('puppeteer-core');
const { PNG } = require('pngjs');
const fs = require('fs');
const path = require('path');

const [chromium, url, shapesFile, outDir] = process.argv.slice(2);
const S = JSON.parse(fs.readFileSync(shapesFile, 'utf8'));
const cam = S.camera;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Front view: along +y of the base wire frame, z up, centred on (cx, cz), ppm pixels per metre.
const project = ([x, , z]) => [cam.width / 2 + (x - cam.cx) * cam.ppm, cam.height / 2 - (z - cam.cz) * cam.ppm];
function distToPolyline(px, py, poly) {
  let best = Infinity;
  for (let i = 1; i < poly.length; i++) {
    const [ax, ay] = poly[i - 1], [bx, by] = poly[i];
    const dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    const t = l2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / l2)) : 0;
    best = Math.min(best, Math.hypot(px - ax - t * dx, py - ay - t * dy));
  }
  return best;
}
// Pixels within `tol` of colour c: how many lie near the projected shape, how many elsewhere, and
// which fraction of points sampled every 2 px along the projection has such a pixel within 3 px.
function compare(png, shape, c, tol = 40) {
  const poly = shape.map(project);
  const near = S.radius_px + 3;
  const mask = new Uint8Array(png.width * png.height);
  let inside = 0, outside = 0;
  for (let y = 0; y < png.height; y++) {
    for (let x = 0; x < png.width; x++) {
      const i = 4 * (y * png.width + x);
      if (Math.abs(png.data[i] - c[0]) > tol || Math.abs(png.data[i + 1] - c[1]) > tol ||
          Math.abs(png.data[i + 2] - c[2]) > tol) continue;
      mask[y * png.width + x] = 1;
      if (distToPolyline(x + 0.5, y + 0.5, poly) <= near) inside++; else outside++;
    }
  }
  let samples = 0, covered = 0;
  for (let i = 1; i < poly.length; i++) {
    const [ax, ay] = poly[i - 1], [bx, by] = poly[i];
    const n = Math.max(1, Math.ceil(Math.hypot(bx - ax, by - ay) / 2));
    for (let k = 0; k < n; k++) {
      const sx = ax + (bx - ax) * k / n, sy = ay + (by - ay) * k / n;
      samples++;
      let hit = false;
      for (let dy = -3; dy <= 3 && !hit; dy++) {
        for (let dx = -3; dx <= 3 && !hit; dx++) {
          const x = Math.round(sx + dx), y = Math.round(sy + dy);
          if (x >= 0 && y >= 0 && x < png.width && y < png.height && mask[y * png.width + x]) hit = true;
        }
      }
      if (hit) covered++;
    }
  }
  return { pixels: inside + outside, inside, outside, insideFraction: inside / Math.max(1, inside + outside),
    coverage: covered / Math.max(1, samples) };
}

// Frame rate: animation frames that drew new data, per second, over 3 s.
async function frameRate(page) {
  const sample = () => page.evaluate(() => ({ n: window.ftwireStats.framesWithNewData, all: window.ftwireStats.frames,
    m: window.ftwireStats.messages, t: performance.now() }));
  const f0 = await sample();
  await sleep(3000);
  const f1 = await sample();
  const dt = (f1.t - f0.t) / 1000;
  return { newData: (f1.n - f0.n) / dt, animation: (f1.all - f0.all) / dt, messages: (f1.m - f0.m) / dt };
}

(async () => {
  const result = { consoleErrors: [] };
  const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-background-timer-throttling', '--disable-renderer-backgrounding'] });
  try {
    const page = await browser.newPage();
    page.on('console', (m) => { if (m.type() === 'error') result.consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => result.consoleErrors.push(`pageerror: ${e.message}`));
    page.on('requestfailed', (r) => result.consoleErrors.push(`request failed: ${r.url()}`));
    await page.setViewport({ width: cam.width, height: cam.height, deviceScaleFactor: 1 });
    const fixedUrl = `${url}?chart=0&camera=front&cx=${cam.cx}&cy=${cam.cy}&cz=${cam.cz}&ppm=${cam.ppm}`;
    await page.goto(fixedUrl, { waitUntil: 'load' });
    await page.waitForFunction(() => window.ftwireStats && window.ftwireStats.byTopic['/wire/shape'] > 3 &&
      window.ftwireStats.byTopic['/wire/truth'] > 3, { timeout: 20000 });
    await sleep(500);
    result.fps = await frameRate(page);

    const shot1 = PNG.sync.read(Buffer.from(await page.screenshot({ path: path.join(outDir, 'front1.png') })));
    result.phase1 = { estimate: compare(shot1, S.estimate1, S.colors.estimate), truth: compare(shot1, S.truth1, S.colors.truth),
      estimateAgainstShape2: compare(shot1, S.estimate2, S.colors.estimate) };
    fs.writeFileSync(path.join(outDir, 'phase1.done'), 'switch to shape 2\n');
    // The page shows the new shape within 10 s (a slow software renderer on a loaded machine
    // needs more than one frame): screenshots until both lines match shape 2, the last one judged.
    const t2 = Date.now();
    for (;;) {
      await sleep(300);
      const shot2 = PNG.sync.read(Buffer.from(await page.screenshot({ path: path.join(outDir, 'front2.png') })));
      result.phase2 = { estimate: compare(shot2, S.estimate2, S.colors.estimate), truth: compare(shot2, S.truth2, S.colors.truth),
        estimateAgainstShape1: compare(shot2, S.estimate1, S.colors.estimate) };
      result.phase2.seconds = (Date.now() - t2) / 1000;
      const ok = (c) => c.insideFraction > 0.98 && c.coverage > 0.95;
      if ((ok(result.phase2.estimate) && ok(result.phase2.truth)) ||
          Date.now() - t2 > 10000) break;
    }

    // The page as a user sees it (perspective camera, chart): the README's screenshot.
    await page.setViewport({ width: 1100, height: 700, deviceScaleFactor: 1 });
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.ftwireStats && window.ftwireStats.byTopic['/wire/ft'] > 30, { timeout: 20000 });
    await sleep(2500);
    await page.screenshot({ path: path.join(outDir, 'view.png') });
    result.fpsUser = await frameRate(page);
  } catch (e) {
    result.error = String(e && e.message || e);
  } finally {
    await browser.close();
  }
  process.stdout.write(JSON.stringify(result) + '\n');
  process.exit(0);
})();
