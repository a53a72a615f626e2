// Screenshots and timing of garrt-view pages in headless Chromium (puppeteer-core, SwiftShader).
//   node scripts/docs/viewer_shot.mjs --node-modules DIR PAGE.html [--png OUT.png] [--time T]
//        [--hide LAYER,...] [--zoom] [--orbit DEG] [--repeat N] [--chromium PATH] [--size 1200x800]
// --time scrubs the run timeline to T in [0, 1] before the shot; --hide unticks layers; --zoom
// presses "Zoom to object"; --orbit DEG turns the camera about the vertical;
// --repeat opens the page N times and prints each time to first frame and their median.
import { createRequire } from 'node:module';
import { resolve } from 'node:path';
import { statSync } from 'node:fs';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
function option(name, fallback) {
  const at = args.indexOf(name);
  return at >= 0 ? args.splice(at, 2)[1] : fallback;
}
const modules = option('--node-modules', 'node_modules');
const chromium = option('--chromium', '/usr/bin/chromium');
const png = option('--png', '');
const time = option('--time', '');
const hide = option('--hide', '');
const orbit = Number(option('--orbit', '0'));
const zoom = args.includes('--zoom') ? (args.splice(args.indexOf('--zoom'), 1), true) : false;
const repeat = Number(option('--repeat', '0'));
const [width, height] = option('--size', '1200x800').split('x').map(Number);
const file = args[0];
if (!file) {
  console.error('usage: viewer_shot.mjs --node-modules DIR PAGE.html [--png OUT] [--time T] [--hide L,..] [--repeat N]');
  process.exit(2);
}
const puppeteer = createRequire(`${resolve(modules)}/`)('puppeteer-core');

async function open(browser) {
  const page = await browser.newPage();
  await page.setViewport({ width, height });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(pathToFileURL(file).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.garrtView && window.garrtView.ready, { timeout: 60000 });
  if (errors.length) throw new Error(`${file}: ${errors.join(' | ')}`);
  return page;
}

const settle = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

async function screenshot(browser) {
  const page = await open(browser);
  for (const name of hide.split(',').filter(Boolean)) await page.click(`#layer-${name}`);
  if (zoom) await page.click('#focus-object');
  if (orbit) await page.evaluate((d) => window.garrtView.orbit(d), orbit);
  if (time !== '') {
    await page.$eval('#timeline', (el, v) => { el.value = String(Math.round(v * 1000)); el.dispatchEvent(new Event('input')); }, Number(time));
  }
  await settle(page);
  await page.screenshot({ path: png });
  console.log(`${png}: ${file}`);
}

async function timing(browser) {
  const times = [];
  for (let i = 0; i < repeat; ++i) {
    const page = await open(browser);
    times.push(await page.evaluate(() => window.garrtView.firstFrameMs));
    await page.close();
  }
  const sorted = [...times].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)];
  const mb = statSync(file).size / 1e6;
  console.log(`${file}: ${mb.toFixed(2)} MB; time to first frame (ms) ${times.map((t) => t.toFixed(0)).join(' ')}; median ${median.toFixed(0)} ms`);
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox'],
});
try {
  if (png) await screenshot(browser);
  if (repeat > 0) await timing(browser);
} finally {
  await browser.close();
}
