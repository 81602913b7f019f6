// The Curves and Bresenham tabs: every number drawn here comes from the library (prism.curve,
// prism.line: de Casteljau, Bernstein, Cox-de Boor, de Boor and the rasterizer's Bresenham
// walker); this file draws them and moves the control points.
'use strict';

const LEVEL_COLORS = ['#888', '#2a7', '#27c', '#c72', '#a3c', '#c33', '#3aa', '#777'];

window.prismCurves = (prism) => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('curve-canvas'), basisCanvas = $('basis-canvas');
  let points = [[80, 320], [180, 80], [420, 60], [560, 330]];
  let dragging = -1;
  const n2 = (x) => String(+x.toFixed(4));

  function draw() {
    const kind = $('curve-kind').value;
    const u = +$('curve-u').value;
    let r;
    try {
      r = JSON.parse(prism.curve(JSON.stringify({ kind, points, degree: +$('curve-degree').value, u, samples: 300 })));
    } catch (e) {
      $('curve-text').textContent = String(e.message || e);
      return;
    }
    const ctx = canvas.getContext('2d');
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    // The curve.
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    r.curve.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
    // The construction of C(u): each level of de Casteljau's pyramid (or de Boor's) as a polygon.
    r.levels.forEach((level, k) => {
      ctx.strokeStyle = ctx.fillStyle = LEVEL_COLORS[k % LEVEL_COLORS.length];
      ctx.lineWidth = k === 0 ? 1 : 1.5;
      ctx.setLineDash(k === 0 ? [5, 4] : []);
      ctx.beginPath();
      level.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
      ctx.stroke();
      ctx.setLineDash([]);
      for (const [x, y] of level) { ctx.beginPath(); ctx.arc(x, y, k === 0 ? 3 : 3.5, 0, 7); ctx.fill(); }
    });
    // The control points (draggable) and C(u).
    ctx.fillStyle = '#222';
    points.forEach(([x, y], i) => {
      ctx.beginPath(); ctx.arc(x, y, 6, 0, 7); ctx.fill();
      ctx.fillText(`P${i}`, x + 8, y - 8);
    });
    ctx.fillStyle = '#d00';
    ctx.beginPath(); ctx.arc(r.point[0], r.point[1], 6, 0, 7); ctx.fill();

    // The basis functions over the domain, with the line at u.
    const b = basisCanvas.getContext('2d'), W = basisCanvas.width, H = basisCanvas.height, pad = 20;
    b.clearRect(0, 0, W, H);
    b.strokeStyle = '#ccc';
    b.strokeRect(pad, pad, W - 2 * pad, H - 2 * pad);
    const [a, z] = r.domain;
    const X = (t) => pad + ((t - a) / (z - a)) * (W - 2 * pad), Y = (v) => H - pad - v * (H - 2 * pad);
    for (let i = 0; i < points.length; ++i) {
      b.strokeStyle = LEVEL_COLORS[(i + 1) % LEVEL_COLORS.length];
      b.lineWidth = 1.5;
      b.beginPath();
      r.us.forEach((t, s) => (s ? b.lineTo(X(t), Y(r.basis[s][i])) : b.moveTo(X(t), Y(r.basis[s][i]))));
      b.stroke();
    }
    const uAt = kind === 'bezier' ? u : r.u;
    b.strokeStyle = '#d00';
    b.beginPath(); b.moveTo(X(uAt), pad); b.lineTo(X(uAt), H - pad); b.stroke();
    b.fillStyle = '#444';
    b.fillText(kind === 'bezier' ? `Bernstein B_i^${r.degree}(u)` : `Cox-de Boor N_i,${r.degree}(u)`, pad + 4, pad + 12);

    $('curve-u-value').textContent = n2(uAt);
    const lines = [];
    if (kind === 'bezier') {
      lines.push(`Bezier of degree ${r.degree}, C(${n2(u)}) by de Casteljau: P_i^r = (1 - u) P_i^(r-1) + u P_(i+1)^(r-1)`);
      r.levels.forEach((level, k) => lines.push(`  level ${k}: ${level.map(([x, y]) => `(${n2(x)}, ${n2(y)})`).join('  ')}`));
      lines.push(`  Bernstein weights B_i^${r.degree}(u): ${r.weights.map(n2).join(', ')}`);
    } else {
      lines.push(`B-spline of degree ${r.degree}, clamped uniform knots [${r.knots.map(n2).join(', ')}]`);
      lines.push(`  u = ${n2(r.u)} lies in span k = ${r.span}; de Boor: d_j^r = (1 - a) d_(j-1)^(r-1) + a d_j^(r-1)`);
      r.levels.forEach((level, k) => lines.push(`  level ${k}: ${level.map(([x, y]) => `(${n2(x)}, ${n2(y)})`).join('  ')}` +
        (k > 0 ? `   a = ${r.alphas[k].map(n2).join(', ')}` : '')));
      lines.push(`  basis N_i,${r.degree}(u): ${r.weights.map(n2).join(', ')}`);
    }
    lines.push(`  C(u) = (${n2(r.point[0])}, ${n2(r.point[1])})`);
    $('curve-text').textContent = lines.join('\n');
  }

  const at = (e) => {
    const rect = canvas.getBoundingClientRect();
    return [((e.clientX - rect.left) * canvas.width) / rect.width, ((e.clientY - rect.top) * canvas.height) / rect.height];
  };
  canvas.addEventListener('pointerdown', (e) => {
    const [x, y] = at(e);
    dragging = points.findIndex(([px, py]) => Math.hypot(px - x, py - y) < 10);
    if (dragging >= 0) canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (dragging < 0) return;
    points[dragging] = at(e).map((v) => Math.round(v));
    draw();
  });
  canvas.addEventListener('pointerup', () => { dragging = -1; });
  for (const id of ['curve-kind', 'curve-degree', 'curve-u']) $(id).addEventListener('input', draw);
  $('curve-add').addEventListener('click', () => {
    const [x, y] = points[points.length - 1];
    points.push([Math.min(620, x + 40), Math.max(20, y - 60)]);
    draw();
  });
  $('curve-remove').addEventListener('click', () => { if (points.length > 2) { points.pop(); draw(); } });
  window.prismCurvePoints = (p) => { if (p) { points = p; draw(); } return points; };
  draw();
};

window.prismBresenham = (prism) => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('grid-canvas');
  const CELL = 20, COLS = canvas.width / CELL, ROWS = canvas.height / CELL;
  let first = null, last = null;

  function draw(result) {
    const ctx = canvas.getContext('2d');
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    // y grows upwards, as the rasterizer's window coordinates: row 0 at the bottom.
    const cell = (x, y, color) => { ctx.fillStyle = color; ctx.fillRect(x * CELL, (ROWS - 1 - y) * CELL, CELL, CELL); };
    if (result) for (const s of result.steps) cell(s.x, s.y, s.minorStep ? '#f93' : '#fc6');
    if (first) cell(first[0], first[1], '#c33');
    if (last) cell(last[0], last[1], '#c33');
    ctx.strokeStyle = '#ddd';
    for (let i = 0; i <= COLS; ++i) { ctx.beginPath(); ctx.moveTo(i * CELL, 0); ctx.lineTo(i * CELL, canvas.height); ctx.stroke(); }
    for (let j = 0; j <= ROWS; ++j) { ctx.beginPath(); ctx.moveTo(0, j * CELL); ctx.lineTo(canvas.width, j * CELL); ctx.stroke(); }
    if (first && last) {
      // The ideal line between the two cell centres.
      ctx.strokeStyle = '#27c';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo((first[0] + 0.5) * CELL, (ROWS - 0.5 - first[1]) * CELL);
      ctx.lineTo((last[0] + 0.5) * CELL, (ROWS - 0.5 - last[1]) * CELL);
      ctx.stroke();
      ctx.lineWidth = 1;
    }
  }
  function choose(x, y) {
    if (!first || last) { first = [x, y]; last = null; draw(); $('line-text').textContent = `from (${x}, ${y}); click the last cell`; return; }
    last = [x, y];
    const r = JSON.parse(prism.line(first[0], first[1], last[0], last[1]));
    draw(r);
    const rows = [`Bresenham from (${first.join(', ')}) to (${last.join(', ')}): ${r.xMajor ? 'x' : 'y'} is the major axis, ` +
      `n = ${r.n} steps, dMinor = ${r.dMinor}`,
      `  each step: e += 2 dMinor = ${2 * r.dMinor}; when e passes n the minor coordinate steps and e -= 2 n = ${2 * r.n}`,
      '', '  step     x     y        e'];
    for (const s of r.steps)
      rows.push(`  ${String(s.step).padStart(4)} ${String(s.x).padStart(5)} ${String(s.y).padStart(5)} ${String(s.e).padStart(8)}` +
                (s.minorStep ? '   minor step' : ''));
    rows.push(`  ${r.steps.length} pixels`);
    $('line-text').textContent = rows.join('\n');
  }
  canvas.addEventListener('click', (e) => {
    const rect = canvas.getBoundingClientRect();
    const x = Math.floor(((e.clientX - rect.left) * canvas.width) / rect.width / CELL);
    const y = ROWS - 1 - Math.floor(((e.clientY - rect.top) * canvas.height) / rect.height / CELL);
    choose(x, y);
  });
  window.prismLine = (a, b) => { first = null; last = null; choose(a[0], a[1]); choose(b[0], b[1]); };
  draw();
};
