// The web page in a real browser: headless Chromium driven through playwright-core.
//   node browser_test.mjs --dist DIR --prism PRISM --modules NODE_MODULES
//        --work DIR [--chromium /usr/bin/chromium] [--screenshots DIR]
// Serves DIR over HTTP (as `python3 -m http.server` would), loads the page and checks:
//   1. the demo on the canvas is the native `prism render` of the same camera (PSNR >= 40 by
//      `prism diff`);
//   2. a mouse drag orbits the camera: the eye turns about the up axis by the angle the page
//      promises (0.5 degree a pixel), the image changes, and it is the native render from there;
//   3. switching the shading to flat re-renders: again the native image of that setting;
//   4. a click on a pixel shows the explain panel: the same text as `prism explain pixel`, the
//      same JSON as its --json, whose winner (colour, depth, triangle) is what the native
//      render's image, --depth-out and --id-out hold at that pixel.
// With --screenshots, also saves pictures of the page's tabs for the docs.
import { spawnSync } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { extname, join, resolve } from 'node:path';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['dist', 'prism', 'modules', 'work'])
  if (!args[k]) { console.error(`browser_test.mjs: --${k} is required`); process.exit(2); }
const chromium = args.chromium || '/usr/bin/chromium';
const work = resolve(args.work);
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

let playwright;
try {
  playwright = createRequire(join(resolve(args.modules), '..', 'x.js'))('playwright-core');
} catch (e) {
  console.error(`browser_test.mjs: playwright-core is not installed in ${args.modules} (${e.message}) ` +
                '(scripts/install-deps.sh installs it from npm)');
  process.exit(1);
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}
function prism(...a) {
  const r = spawnSync(args.prism, a, { encoding: 'utf8' });
  if (r.status !== 0 && a[0] !== 'diff') throw new Error(`prism ${a.join(' ')}: ${r.stderr}`);
  return r;
}
/// PSNR of two images through `prism diff` (its own decoder and formula).
function psnr(a, b) {
  const r = prism('diff', a, b, '--min-psnr', '0');
  const m = /psnr[=: ]+(inf|[0-9.]+)/i.exec(r.stdout + r.stderr);
  if (!m) throw new Error(`prism diff printed no PSNR: ${r.stdout} ${r.stderr}`);
  return m[1] === 'inf' ? Infinity : +m[1];
}
function readPfm(path) {
  const b = readFileSync(path);
  let pos = 0;
  const token = () => { while (b[pos] <= 32) ++pos; const s = pos; while (b[pos] > 32) ++pos; return b.toString('latin1', s, pos); };
  const kind = token(), w = +token(), h = +token(); token();
  pos += 1;
  const c = kind === 'PF' ? 3 : 1;
  const data = new Float32Array(b.buffer.slice(b.byteOffset + pos, b.byteOffset + pos + w * h * c * 4));
  // PFM rows run bottom to top.
  return { w, h, at: (x, y) => data[((h - 1 - y) * w + x) * c] };
}

// ---- a static server for the page ---------------------------------------------------------------
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm' };
const server = createServer((req, res) => {
  const path = join(resolve(args.dist), decodeURIComponent(new URL(req.url, 'http://x').pathname).replace(/\/$/, '/index.html'));
  try {
    const body = readFileSync(path);
    res.writeHead(200, { 'content-type': TYPES[extname(path)] || 'application/octet-stream' });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const url = `http://127.0.0.1:${server.address().port}/`;

// A fresh profile in the work folder.
const browser = await playwright.chromium.launchPersistentContext(join(work, 'profile'), {
  executablePath: chromium,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
  viewport: { width: 1280, height: 1100 },
  deviceScaleFactor: 1,
});
try {
  const page = browser.pages()[0] || await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  await page.goto(url);
  await page.waitForFunction(() => window.prismReady && window.prismFrames >= 1, null, { timeout: 60000 });
  check(errors.length === 0, `the page loads without errors ${errors.join('; ')}`);
  check(requests.every((r) => r.startsWith(url)), 'the page fetches nothing but its own files');

  const frames = () => page.evaluate(() => window.prismFrames);
  const afterFrame = async (action) => {
    const n = await frames();
    await action();
    await page.waitForFunction((k) => window.prismFrames > k, n, { timeout: 60000 });
  };
  const field = (id) => page.$eval(`#${id}`, (e) => e.value);
  const canvas = page.locator('#view');
  /// The canvas on screen against the native render of what the page's fields say.
  async function compareWithNative(name, extra = []) {
    const shot = join(work, `${name}-page.png`), native = join(work, `${name}-native.png`);
    // The canvas's pixels as the screen shows them (Chromium draws the canvas on whole pixels).
    const b = await canvas.boundingBox();
    await page.screenshot({ path: shot, clip: { x: Math.round(b.x), y: Math.round(b.y), width: +(await field('width')),
                                                height: +(await field('height')) } });
    const flags = ['render', '--width', await field('width'), '--height', await field('height'), '--eye', await field('eye'),
                   '--target', await field('target'), '--up', await field('up'), '--shade', await field('shade'),
                   '--samples', await field('samples'), '-q', '-o', native, ...extra];
    prism(...flags.map((f) => f.replace(/ /g, '')));
    const p = psnr(native, shot);
    check(p >= 40, `${name}: the canvas is the native render (PSNR ${p.toFixed(2)} dB >= 40)`);
    return shot;
  }

  // 1. The demo as loaded.
  const first = await compareWithNative('demo');

  // 2. Orbit: a 100-pixel drag to the right turns the eye -50 degrees about the up axis.
  const eye0 = (await field('eye')).split(',').map(Number), target = (await field('target')).split(',').map(Number);
  const up = (await field('up')).split(',').map(Number);
  const box = await canvas.boundingBox();
  await afterFrame(async () => {
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 10; ++i) await page.mouse.move(box.x + box.width / 2 + 10 * i, box.y + box.height / 2);
    await page.mouse.up();
  });
  await page.waitForTimeout(100);  // the last move's frame
  const eye1 = (await field('eye')).split(',').map(Number);
  {
    const len = Math.hypot(...up), k = up.map((x) => x / len), v = eye0.map((x, i) => x - target[i]);
    const t = (-50 * Math.PI) / 180, c = Math.cos(t), s = Math.sin(t), kv = k.reduce((a, x, i) => a + x * v[i], 0);
    const kx = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
    const want = v.map((x, i) => target[i] + x * c + kx[i] * s + k[i] * kv * (1 - c));
    const err = Math.max(...want.map((x, i) => Math.abs(x - eye1[i])));
    check(err < 1e-3 * Math.hypot(...v), `orbit: the eye turned 50 degrees about up (${eye0} -> ${eye1}, off by ${err.toExponential(2)})`);
  }
  const orbited = await compareWithNative('orbit');
  const moved = psnr(first, orbited);
  check(moved < 25, `orbit: the image changed (PSNR ${moved.toFixed(2)} dB against the first)`);

  // 3. Flat shading.
  await afterFrame(() => page.selectOption('#shade', 'flat'));
  await compareWithNative('flat');

  // 4. Click a pixel: the panel holds the CLI's `prism explain pixel` text for it, its JSON
  //    the CLI's --json, and the winner is what the native render's files hold there.
  const flags = ['--width', await field('width'), '--height', await field('height'), '--eye', await field('eye'),
                 '--target', await field('target'), '--up', await field('up'), '--shade', 'flat'].map((f) => f.replace(/ /g, ''));
  const ids = join(work, 'ids.pfm'), depth = join(work, 'depth.pfm');
  prism('render', ...flags, '-q', '-o', join(work, 'probe.ppm'), '--id-out', ids, '--depth-out', depth);
  const idImg = readPfm(ids), depthImg = readPfm(depth);
  const ppm = readFileSync(join(work, 'probe.ppm'));
  const ppmHeader = ppm.indexOf('\n255\n') + 5;
  const [px, py] = [Math.round(box.width * 0.3), Math.round(box.height * 0.6)];
  await page.mouse.click(box.x + px + 0.5, box.y + py + 0.5);
  await page.waitForFunction(() => window.prismExplained, null, { timeout: 60000 });
  const at = (await page.$eval('#explain-at', (e) => e.textContent)).match(/-?\d+/g).map(Number);
  const [x, y] = at;
  check(x === px && y === py, `click: the panel explains the clicked pixel (${x}, ${y})`);
  const text = await page.$eval('#explain', (e) => e.textContent);
  const cliText = prism('explain', 'pixel', '--at', `${x},${y}`, ...flags).stdout;
  check(text === cliText, `click: the panel's text is \`prism explain pixel\`'s (${text.split('\n').length} lines)`);
  if (text !== cliText) { writeFileSync(join(work, 'panel.txt'), text); writeFileSync(join(work, 'cli.txt'), cliText); }
  const cli = JSON.parse(prism('explain', 'pixel', '--at', `${x},${y}`, ...flags, '--json').stdout);
  const pageJson = await page.evaluate(() => window.prismExplained);
  check(JSON.stringify(pageJson) === JSON.stringify(cli), 'click: the page\'s explanation equals `prism explain pixel --json`');
  const w = pageJson.winner;
  const wantColor = [0, 1, 2].map((c) => ppm[ppmHeader + (y * idImg.w + x) * 3 + c]);
  check(w && JSON.stringify(w.color) === JSON.stringify(wantColor), `click: the winner's colour ${w && w.color} = the native image's ${wantColor}`);
  check(w && w.triangle === idImg.at(x, y), `click: the winner's triangle ${w && w.triangle} = --id-out's ${idImg.at(x, y)}`);
  check(w && Math.abs(w.depth - depthImg.at(x, y)) <= 1e-6 * Math.max(1, Math.abs(w.depth)),
        `click: the winner's depth ${w && w.depth} = --depth-out's ${depthImg.at(x, y)}`);

  // 5. The buffer buttons: each shows a picture of its own, and no error.
  const colorShot = await canvas.screenshot();
  for (const b of ['depth', 'normal', 'uv', 'id', 'overdraw']) {
    await page.click(`#buffers button[data-buffer="${b}"]`);
    const shot = join(work, `buffer-${b}.png`);
    await canvas.screenshot({ path: shot });
    writeFileSync(join(work, 'buffer-color.png'), colorShot);
    const status = await page.$eval('#status', (e) => e.className);
    const p = psnr(join(work, 'buffer-color.png'), shot);
    check(status !== 'error' && p < 30, `buffer ${b}: shown (PSNR ${p.toFixed(2)} dB against the colour)`);
  }
  await page.click('#buffers button[data-buffer="color"]');

  // Pictures of the page for the docs.
  if (args.screenshots) {
    mkdirSync(args.screenshots, { recursive: true });
    await page.screenshot({ path: join(args.screenshots, 'web-render.png') });
    await page.click('#tabs button[data-tab="curves"]');
    await page.screenshot({ path: join(args.screenshots, 'web-curves.png') });
    await page.click('#tabs button[data-tab="bresenham"]');
    await page.evaluate(() => window.prismLine([2, 3], [25, 12]));
    await page.screenshot({ path: join(args.screenshots, 'web-bresenham.png') });
  }
} finally {
  await browser.close();
  server.close();
}
if (failures) {
  console.error(`browser_test.mjs: ${failures} check(s) failed (files in ${work})`);
  process.exit(1);
}
console.log('browser_test.mjs: all checks passed');
