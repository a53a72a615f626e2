// Opens garrt-view pages in headless Chromium (puppeteer-core, the system's chromium, WebGL by
// SwiftShader) and checks what a person would see: the page loads without console errors, the
// WebGL picture is not blank, every layer toggle changes it (and toggling back restores it),
// scrubbing the timeline moves the robot, the run selector and grade threshold act.
//   node browser_test.mjs --node-modules DIR --chromium /usr/bin/chromium PAGE.html...
// DIR is the node_modules that the build's `npm ci` made (web/viewer/CMakeLists.txt).
// Exit 0 pass, 1 fail, 77 skipped (no chromium).
import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
function option(name, fallback) {
  const at = args.indexOf(name);
  return at >= 0 ? args.splice(at, 2)[1] : fallback;
}
const chromium = option('--chromium', '/usr/bin/chromium');
const modules = option('--node-modules', 'node_modules');
const pages = args;
if (!existsSync(chromium)) {
  console.log(`SKIPPED: no Chromium at ${chromium} (apt-get install chromium, or scripts/install-deps)`);
  process.exit(77);
}

const puppeteer = createRequire(`${resolve(modules)}/`)('puppeteer-core');
const VIEW = { width: 1000, height: 700 };
const PANEL_RIGHT = 320;  // px: the control panel covers x < 320; pixel statistics use the rest
let failures = 0;

function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// Pixel statistics of PNG screenshots, decoded by the browser in a blank page.
async function pixelStats(helper, a, b = null) {
  return helper.evaluate(async (pa, pb, x0) => {
    const decode = async (b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const c = new OffscreenCanvas(bmp.width, bmp.height);
      const g = c.getContext('2d');
      g.drawImage(bmp, 0, 0);
      return g.getImageData(0, 0, bmp.width, bmp.height);
    };
    const A = await decode(pa);
    const B = pb ? await decode(pb) : null;
    const bg = [A.data[4 * (A.width - 2)], A.data[4 * (A.width - 2) + 1], A.data[4 * (A.width - 2) + 2]];
    let n = 0, notBg = 0, changed = 0;
    const colours = new Set();
    for (let y = 0; y < A.height; ++y) {
      for (let x = x0; x < A.width; ++x) {
        const i = 4 * (y * A.width + x);
        const d = A.data;
        n += 1;
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) notBg += 1;
        colours.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | (d[i + 2] >> 4));
        if (B && Math.abs(d[i] - B.data[i]) + Math.abs(d[i + 1] - B.data[i + 1]) + Math.abs(d[i + 2] - B.data[i + 2]) > 24) changed += 1;
      }
    }
    return { notBackground: notBg / n, colours: colours.size, changed: changed / n };
  }, a, b, PANEL_RIGHT);
}

const settle = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

async function shot(page) {
  await settle(page);
  return page.screenshot({ encoding: 'base64' });
}

async function checkToggles(page, helper, base, layers) {
  for (const name of layers) {
    await page.click(`#layer-${name}`);
    const off = await shot(page);
    const d = await pixelStats(helper, base, off);
    check(d.changed > 0.0005, `layer '${name}' off changes the picture (${(100 * d.changed).toFixed(2)} % of pixels)`);
    await page.click(`#layer-${name}`);
    const back = await pixelStats(helper, base, await shot(page));
    check(back.changed < 0.0005, `layer '${name}' back on restores it (${(100 * back.changed).toFixed(3)} % differ)`);
  }
}

// Each of `layers` alone (the others of the list off) against none of them.
async function checkIsolated(page, helper, layers) {
  for (const name of layers) await page.click(`#layer-${name}`);
  const none = await shot(page);
  for (const name of layers) {
    await page.click(`#layer-${name}`);
    const d = await pixelStats(helper, none, await shot(page));
    check(d.changed > 0.0005, `layer '${name}' alone changes the picture (${(100 * d.changed).toFixed(2)} % of pixels)`);
    await page.click(`#layer-${name}`);
    const back = await pixelStats(helper, none, await shot(page));
    check(back.changed < 0.0005, `layer '${name}' off again restores it (${(100 * back.changed).toFixed(3)} % differ)`);
  }
  for (const name of layers) await page.click(`#layer-${name}`);
}

async function scrubTo(page, value) {
  await page.$eval('#timeline', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input')); }, value);
  return shot(page);
}

async function checkRuns(page, helper) {
  if (!(await page.$('#timeline'))) return;
  const start = await scrubTo(page, 0);
  const middle = await scrubTo(page, 500);
  const end = await scrubTo(page, 1000);
  const d0 = await pixelStats(helper, start, end);
  const d1 = await pixelStats(helper, start, middle);
  check(d0.changed > 0.002, `timeline 0 → 1: the robot moves (${(100 * d0.changed).toFixed(2)} % of pixels)`);
  check(d1.changed > 0.001, `timeline 0 → 0.5: the robot moves (${(100 * d1.changed).toFixed(2)} % of pixels)`);
  const options = await page.$$eval('#run-select option', (os) => os.map((o) => o.value));
  const current = await page.$eval('#run-select', (s) => s.value);
  const other = options.find((v) => v !== current);
  if (other !== undefined) {
    const before = await page.$eval('#run-info', (e) => e.textContent);
    await page.select('#run-select', other);
    const label = await page.$eval(`#run-select option[value="${other}"]`, (o) => o.textContent);
    const info = await page.$eval('#run-info', (e) => e.textContent);
    check(info === label && info !== before, `run selector: '${before}' → '${info}'`);
    await page.select('#run-select', current);
  }
  await scrubTo(page, 1000);
}

async function checkThreshold(page, helper, base) {
  if (!(await page.$('#grade-threshold'))) return;
  await page.$eval('#grade-threshold', (el) => { el.value = '90'; el.dispatchEvent(new Event('input')); });
  const d = await pixelStats(helper, base, await shot(page));
  check(d.changed > 0.0005, `grade threshold 0.9 hides grasps (${(100 * d.changed).toFixed(2)} % of pixels)`);
  await page.$eval('#grade-threshold', (el) => { el.value = '0'; el.dispatchEvent(new Event('input')); });
}

async function testPage(browser, helper, file) {
  console.log(`# ${file}`);
  const page = await browser.newPage();
  await page.setViewport(VIEW);
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  const requests = [];
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) requests.push(r.url()); });
  const t0 = Date.now();
  await page.goto(pathToFileURL(file).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.garrtView && window.garrtView.ready, { timeout: 30000 });
  const firstFrame = await page.evaluate(() => window.garrtView.firstFrameMs);
  console.log(`time to first frame ${firstFrame.toFixed(0)} ms (page clock), ${Date.now() - t0} ms (test clock)`);
  const base = await shot(page);
  const s = await pixelStats(helper, base);
  check(s.notBackground > 0.02 && s.colours > 20,
    `picture not blank: ${(100 * s.notBackground).toFixed(1)} % non-background pixels, ${s.colours} colours`);
  // The scene's layers in the whole view; then, zoomed in on the object, each other layer alone
  // (the robot stays, at the start of the run).
  const layers = await page.evaluate(() => window.garrtView.layers);
  const whole = ['robot', 'scene'];
  await checkToggles(page, helper, base, layers.filter((l) => whole.includes(l)));
  await checkRuns(page, helper);
  if (await page.$('#timeline')) await scrubTo(page, 0);  // the gripper away from the goal
  await page.click('#focus-object');
  const near = await shot(page);
  check((await pixelStats(helper, base, near)).changed > 0.05, 'Zoom to object changes the view');
  await checkIsolated(page, helper, layers.filter((l) => l !== 'robot'));
  await checkThreshold(page, helper, near);
  if (await page.$('#timeline')) await scrubTo(page, 1000);
  await page.click('#reset-view');
  const reset = await pixelStats(helper, base, await shot(page));
  check(reset.changed < 0.0005, `Reset view returns to the first view (${(100 * reset.changed).toFixed(3)} % differ)`);
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0, `nothing fetched from the network${requests.length ? ': ' + requests.join(' ') : ''}`);
  await page.close();
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox'],
});
try {
  const helper = await browser.newPage();
  for (const file of pages) await testPage(browser, helper, file);
} finally {
  await browser.close();
}
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
