// The page's controls over the prism library (prism.js / prism.wasm, built from web/src/).
// Everything drawn in the Render tab comes from the library's renderers; this file only turns
// mouse moves and form fields into the numbers the library takes (the camera, the lights...),
// and the library's buffers into canvas pixels.
'use strict';

const $ = (id) => document.getElementById(id);
const GALLERY = ['demo', 'lights', 'mirrors', 'curves', 'teapot', 'wuson', 'hierarchy', 'teapot_patches', 'fog', 'shadows', 'transparency', 'bumps'];

let prism = null;       // the module
let page = null;        // prism.Page: the loaded scene and the last frame
let scene = null;       // the loaded scene's description (camera, lights, materials...)
let lights = [], materials = [];  // their values as the controls changed them
let buffer = 'color';
let frame = null;       // the last render's info
let pending = false;

// ---- small helpers ---------------------------------------------------------------------------
function vec(text, n, what) {
  const v = String(text).split(/[\s,]+/).filter((s) => s !== '').map(Number);
  if (v.length !== n || v.some((x) => !Number.isFinite(x))) throw new Error(`${what}: expected ${n} numbers, got '${text}'`);
  return v;
}
const num = (x) => String(Math.abs(x) < 5e-7 ? 0 : +x.toPrecision(6));
const fmt = (v) => v.map(num).join(', ');
const sub = (a, b) => a.map((x, i) => x - b[i]);
const add = (a, b) => a.map((x, i) => x + b[i]);
const mul = (a, s) => a.map((x) => x * s);
const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => mul(a, 1 / Math.hypot(...a));
/// Rodrigues: v rotated by `deg` degrees about the unit axis k.
function rotateAbout(v, k, deg) {
  const t = (deg * Math.PI) / 180, c = Math.cos(t), s = Math.sin(t);
  return add(add(mul(v, c), mul(cross(k, v), s)), mul(k, dot(k, v) * (1 - c)));
}
function setStatus(text, error) {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
}

// ---- the state the library renders -------------------------------------------------------------
function collectState() {
  const camera = {
    eye: vec($('eye').value, 3, 'eye'), target: vec($('target').value, 3, 'target'), up: vec($('up').value, 3, 'up'),
    fovy: +$('fovy').value, near: +$('near').value, far: +$('far').value, ortho: +$('ortho').value,
  };
  const state = {
    camera,
    lights, materials,
    model: { translate: vec($('translate').value, 3, 'translate'), rotate: vec($('rotate').value, 3, 'rotate'),
             scale: vec($('scale').value, 3, 'scale') },
    settings: { width: +$('width').value, height: +$('height').value, shade: $('shade').value,
                samples: +$('samples').value, shadows: $('shadows').checked },
    renderer: $('renderer').value,
    texture: {},
  };
  if ($('wrap').value) state.texture.wrap = $('wrap').value;
  if ($('filter').value) state.texture.filter = $('filter').value;
  return state;
}

function render() {
  pending = false;
  let state;
  try {
    state = collectState();
    const t0 = performance.now();
    frame = JSON.parse(page.render(JSON.stringify(state)));
    show();
    window.prismFrames = (window.prismFrames || 0) + 1;  // for tests: a new frame is on the canvas
    const total = performance.now() - t0;
    setStatus(`${frame.width} x ${frame.height}, ${state.renderer}, ${state.settings.shade}: ` +
              `frame ${frame.ms.toFixed(1)} ms (render), ${total.toFixed(1)} ms with the display`);
    if (frame.M) {
      const m = frame.M, rows = [];
      for (let r = 0; r < 4; ++r) rows.push([0, 1, 2, 3].map((c) => num(m[c * 4 + r]).padStart(10)).join(' '));
      $('matrix').textContent = rows.join('\n');
    }
  } catch (e) {
    setStatus(String(e.message || e), true);
  }
}
/// Renders once per animation frame however many controls changed.
function rerender() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(render);
}

/// The selected buffer of the last frame onto the canvas.
function show() {
  const canvas = $('view');
  canvas.width = frame.width;
  canvas.height = frame.height;
  const ctx = canvas.getContext('2d');
  const img = ctx.createImageData(frame.width, frame.height);
  img.data.set(page.pixels(buffer));
  for (let i = 3; i < img.data.length; i += 4) img.data[i] = 255;
  ctx.putImageData(img, 0, 0);
}

// ---- filling the controls from a loaded scene ----------------------------------------------------
function fillControls() {
  const c = scene.camera;
  $('eye').value = fmt(c.eye);
  $('target').value = fmt(c.target);
  $('up').value = fmt(c.up);
  $('fovy').value = num(c.fovy);
  $('near').value = num(c.near);
  $('far').value = num(c.far);
  $('ortho').value = num(c.ortho);
  $('shade').value = scene.settings.shade;
  $('samples').value = String(scene.settings.samples);
  $('shadows').checked = scene.settings.shadows;
  $('renderer').value = scene.renderer;
  // The page's size keeps the scene's aspect ratio at 640 pixels wide.
  $('width').value = 640;
  $('height').value = Math.max(16, Math.round((640 * scene.settings.height) / scene.settings.width));
  lights = scene.lights.map((l) => ({ position: l.position, diffuse: l.diffuse, specular: l.diffuse, attenuation: l.attenuation }));
  materials = scene.materials.map((m) => ({ ...m }));
  $('light').innerHTML = lights.map((l, i) => `<option value="${i}">${i}</option>`).join('') || '<option>none</option>';
  $('material').innerHTML = materials.map((m, i) => `<option value="${i}">${i}</option>`).join('');
  showLight();
  showMaterial();
}
function showLight() {
  const l = lights[+$('light').value];
  for (const id of ['light-position', 'light-color', 'light-atten']) $(id).disabled = !l;
  if (!l) return;
  $('light-position').value = fmt(l.position);
  $('light-color').value = fmt(l.diffuse);
  $('light-atten').value = fmt(l.attenuation);
}
function showMaterial() {
  const m = materials[+$('material').value];
  $('mat-ambient').value = fmt(m.ambient);
  $('mat-diffuse').value = fmt(m.diffuse);
  $('mat-specular').value = fmt(m.specular);
  $('mat-emission').value = fmt(m.emission);
  $('mat-shininess').value = num(m.shininess);
}

function load(path) {
  try {
    scene = JSON.parse(page.load(path));
  } catch (e) {
    setStatus(String(e.message || e), true);
    return;
  }
  fillControls();
  render();
}

// ---- the mouse: orbit, pan, zoom, and a click to explain a pixel ------------------------------------
function camera() {
  return { eye: vec($('eye').value, 3, 'eye'), target: vec($('target').value, 3, 'target'), up: vec($('up').value, 3, 'up') };
}
/// Orbit: the eye turns about the target, `yaw` degrees about the up axis, `pitch` about the
/// camera's right axis (stopping short of the up axis).
function orbit(yaw, pitch) {
  const { eye, target, up } = camera();
  const k = norm(up);
  let off = rotateAbout(sub(eye, target), k, yaw);
  const right = norm(cross(k, off));
  const turned = rotateAbout(off, right, pitch);
  if (Math.abs(dot(norm(turned), k)) < 0.995) off = turned;
  $('eye').value = fmt(add(target, off));
}
/// Pan: eye and target move together in the image plane, by pixels of the image.
function pan(dx, dy) {
  const { eye, target, up } = camera();
  const w = norm(sub(eye, target)), u = norm(cross(up, w)), v = cross(w, u);
  const ortho = +$('ortho').value;
  const halfHeight = ortho > 0 ? ortho : Math.hypot(...sub(eye, target)) * Math.tan((+$('fovy').value * Math.PI) / 360);
  const perPixel = (2 * halfHeight) / +$('height').value;
  const move = add(mul(u, -dx * perPixel), mul(v, dy * perPixel));
  $('eye').value = fmt(add(eye, move));
  $('target').value = fmt(add(target, move));
}
function zoom(factor) {
  const { eye, target } = camera();
  $('eye').value = fmt(add(target, mul(sub(eye, target), factor)));
  if (+$('ortho').value > 0) $('ortho').value = num(+$('ortho').value * factor);
}

/// The library's `prism explain pixel` for the clicked pixel of the frame on the canvas: the
/// same text as the CLI prints.
function explainPixel(x, y) {
  $('explain-at').textContent = `(${x}, ${y})`;
  try {
    const e = JSON.parse(page.explain(x, y));
    $('explain').textContent = e.text;
    window.prismExplained = JSON.parse(e.json);  // for tests: the --json form
  } catch (err) {
    $('explain').textContent = String(err.message || err);
  }
}

function wireMouse() {
  const canvas = $('view');
  let down = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    down = { x: e.clientX, y: e.clientY, lastX: e.clientX, lastY: e.clientY, moved: false,
             pan: e.shiftKey || e.button === 2 };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!down) return;
    const dx = e.clientX - down.lastX, dy = e.clientY - down.lastY;
    if (Math.hypot(e.clientX - down.x, e.clientY - down.y) > 3) down.moved = true;
    if (!down.moved) return;
    down.lastX = e.clientX;
    down.lastY = e.clientY;
    const scale = canvas.width / canvas.clientWidth;
    if (down.pan) pan(dx * scale, dy * scale);
    else orbit(-0.5 * dx, -0.5 * dy);
    rerender();
  });
  canvas.addEventListener('pointerup', (e) => {
    if (down && !down.moved) {
      const r = canvas.getBoundingClientRect();
      const x = Math.floor(((e.clientX - r.left) * canvas.width) / r.width);
      const y = Math.floor(((e.clientY - r.top) * canvas.height) / r.height);
      explainPixel(x, y);
    }
    down = null;
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(Math.exp(e.deltaY * 0.001));
    rerender();
  }, { passive: false });
}

// ---- the controls ----------------------------------------------------------------------------------
function wireControls() {
  for (const id of ['eye', 'target', 'up', 'fovy', 'near', 'far', 'ortho', 'translate', 'rotate', 'scale', 'width',
                    'height', 'renderer', 'shade', 'samples', 'shadows', 'wrap', 'filter'])
    $(id).addEventListener(id === 'renderer' || id === 'shade' || id === 'samples' || id === 'shadows' || id === 'wrap' ||
                           id === 'filter' ? 'change' : 'input', rerender);
  $('light').addEventListener('change', showLight);
  $('material').addEventListener('change', showMaterial);
  const lightField = (id, key, n) => $(id).addEventListener('input', () => {
    const l = lights[+$('light').value];
    try {
      l[key] = vec($(id).value, n, id);
      if (key === 'diffuse') l.specular = l[key];
      rerender();
    } catch (e) { setStatus(e.message, true); }
  });
  lightField('light-position', 'position', 4);
  lightField('light-color', 'diffuse', 3);
  lightField('light-atten', 'attenuation', 3);
  const materialField = (id, key) => $(id).addEventListener('input', () => {
    const m = materials[+$('material').value];
    try {
      m[key] = key === 'shininess' ? +$(id).value : vec($(id).value, 3, id);
      rerender();
    } catch (e) { setStatus(e.message, true); }
  });
  for (const k of ['ambient', 'diffuse', 'specular', 'emission', 'shininess']) materialField(`mat-${k}`, k);

  for (const b of document.querySelectorAll('#buffers button'))
    b.addEventListener('click', () => {
      if (b.disabled) return;
      buffer = b.dataset.buffer;
      for (const o of document.querySelectorAll('#buffers button')) o.classList.toggle('on', o === b);
      if (frame) show();
    });
  for (const b of document.querySelectorAll('#tabs button'))
    b.addEventListener('click', () => {
      for (const o of document.querySelectorAll('#tabs button')) o.classList.toggle('on', o === b);
      for (const t of document.querySelectorAll('.tab')) t.classList.toggle('on', t.id === `tab-${b.dataset.tab}`);
    });

  $('scene').innerHTML = GALLERY.map((n) => `<option value="${n === 'demo' ? '' : `/scenes/${n}.json`}">${n}</option>`).join('');
  $('scene').addEventListener('change', () => load($('scene').value));
  // A dropped (or chosen) mesh file goes into the module's file system and loads as
  // `prism render FILE` would: framed, with the default light.
  const takeFile = async (file) => {
    const bytes = new Uint8Array(await file.arrayBuffer());
    const path = `/user/${file.name.replace(/[^A-Za-z0-9._-]/g, '_')}`;
    prism.FS.mkdirTree('/user');
    prism.FS.writeFile(path, bytes);
    $('scene').insertAdjacentHTML('beforeend', `<option value="${path}">${file.name}</option>`);
    $('scene').value = path;
    load(path);
  };
  $('file').addEventListener('change', () => { if ($('file').files[0]) takeFile($('file').files[0]); });
  const drop = document.body;
  drop.addEventListener('dragover', (e) => { e.preventDefault(); $('drop').classList.add('over'); });
  drop.addEventListener('dragleave', () => $('drop').classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    $('drop').classList.remove('over');
    if (e.dataTransfer.files[0]) takeFile(e.dataTransfer.files[0]);
  });
}

async function main() {
  prism = await createPrism();
  page = new prism.Page();
  wireControls();
  wireMouse();
  if (window.prismCurves) window.prismCurves(prism);
  if (window.prismBresenham) window.prismBresenham(prism);
  load('');
  window.prismReady = true;
}
main();
