// Renders a scene with the WebAssembly build (web/, under Node) and writes the colour as PPM,
// so the test beside it can compare the bytes with the native build's `prism render -o x.ppm`.
//   node --no-experimental-fetch render_node.mjs DIST_DIR OUT.ppm [SCENE_PATH] [STATE_JSON]
// SCENE_PATH is a path in the module's file system ("" or absent: the built-in demo);
// STATE_JSON is what the page sends with each render (web/src/page.cpp).
import { createRequire } from 'node:module';
import { writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

const [dist, out, scene = '', state = '{}'] = process.argv.slice(2);
if (!dist || !out) {
  console.error('usage: render_node.mjs DIST_DIR OUT.ppm [SCENE_PATH] [STATE_JSON]');
  process.exit(2);
}
const require = createRequire(import.meta.url);
const createPrism = require(resolve(join(dist, 'prism.js')));
const prism = await createPrism();
const page = new prism.Page();
page.load(scene);
const info = JSON.parse(page.render(state));
const rgba = page.pixels('color');
const rgb = Buffer.alloc(info.width * info.height * 3);
for (let i = 0, j = 0; i < rgba.length; i += 4, j += 3) {
  rgb[j] = rgba[i];
  rgb[j + 1] = rgba[i + 1];
  rgb[j + 2] = rgba[i + 2];
}
writeFileSync(out, Buffer.concat([Buffer.from(`P6\n${info.width} ${info.height}\n255\n`), rgb]));
console.log(`wasm: ${info.width} x ${info.height} in ${info.ms.toFixed(1)} ms -> ${out}`);
