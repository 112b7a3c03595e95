// lcplan web, the plan view: the map with pan and zoom, start (drag: heading), goal and request
// obstacles placed by clicking, PlanStream's improvements drawn as they arrive with the cost
// curve growing beside the map, and the final trajectory coloured by speed.
'use strict';

const plan = {
  maps: [], models: [],
  map: null,          // the selected MapInfo
  cells: null,        // an offscreen canvas of the map's cells, or null (no map file)
  view: { scale: 1, tx: 0, ty: 0 },   // world metres -> canvas pixels
  start: null,        // {x, y, theta}
  goal: null,         // {x, y}
  next: 'start',      // what the next click sets
  obstacles: [],      // [{x, y, r}]
  improvements: [],   // [{time_s, cost_s, path: [[x, y], ...], at_ms: when it arrived}]
  finalAtMs: 0,       // when the final answer arrived (performance.now())
  refused: false,     // the service refused the plan in flight (an error event)
  final: null,        // the final answer's JSON (as `lcplan stream --json`)
  abort: null,        // the AbortController of the plan in flight
  lists: 'none',      // the selectors' lists: none, loading, loaded, failed
  plans: 0,           // finished plans
};
window.plan = plan;

const $ = (id) => document.getElementById(id);
const mapCanvas = $('map-canvas');
const curveCanvas = $('curve-canvas');

// --- the view transform ---

function worldToCanvas(x, y) {
  const m = plan.map;
  return [plan.view.tx + (x - m.origin_x_m) * plan.view.scale,
    plan.view.ty + (m.height_m - (y - m.origin_y_m)) * plan.view.scale];
}

function canvasToWorld(px, py) {
  const m = plan.map;
  return [m.origin_x_m + (px - plan.view.tx) / plan.view.scale,
    m.origin_y_m + m.height_m - (py - plan.view.ty) / plan.view.scale];
}

// The page coordinates of a world point (for tests and tools that click on the map).
plan.worldToClient = (x, y) => {
  const rect = mapCanvas.getBoundingClientRect();
  const [px, py] = worldToCanvas(x, y);
  return [rect.left + px * rect.width / mapCanvas.width, rect.top + py * rect.height / mapCanvas.height];
};

function eventToCanvas(e) {
  const rect = mapCanvas.getBoundingClientRect();
  return [(e.clientX - rect.left) * mapCanvas.width / rect.width,
    (e.clientY - rect.top) * mapCanvas.height / rect.height];
}

function fitMap() {
  if (!plan.map) return;
  const s = Math.min(mapCanvas.width / plan.map.width_m, mapCanvas.height / plan.map.height_m);
  plan.view.scale = s * 0.98;
  plan.view.tx = (mapCanvas.width - plan.map.width_m * plan.view.scale) / 2;
  plan.view.ty = (mapCanvas.height - plan.map.height_m * plan.view.scale) / 2;
  draw();
}

function zoomAt(px, py, factor) {
  const [x, y] = canvasToWorld(px, py);
  plan.view.scale = Math.min(200, Math.max(0.5, plan.view.scale * factor));
  const [nx, ny] = worldToCanvas(x, y);
  plan.view.tx += px - nx;
  plan.view.ty += py - ny;
  draw();
}

// --- drawing ---

function drawCells(ctx) {
  const m = plan.map;
  const [x0, y0] = worldToCanvas(m.origin_x_m, m.origin_y_m + m.height_m);
  const w = m.width_m * plan.view.scale;
  const h = m.height_m * plan.view.scale;
  if (plan.cells) {
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(plan.cells, x0, y0, w, h);
  } else {
    ctx.fillStyle = '#bbb';
    ctx.fillRect(x0, y0, w, h);
  }
}

function polyline(ctx, points, color, width) {
  if (points.length < 2) return;
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.beginPath();
  points.forEach(([x, y], i) => {
    const [px, py] = worldToCanvas(x, y);
    if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
  });
  ctx.stroke();
}

function drawDisc(ctx, x, y, r, fill, stroke) {
  const [px, py] = worldToCanvas(x, y);
  ctx.beginPath();
  ctx.arc(px, py, Math.max(2, r * plan.view.scale), 0, 2 * Math.PI);
  if (fill) { ctx.fillStyle = fill; ctx.fill(); }
  if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2; ctx.stroke(); }
}

function drawStartGoal(ctx) {
  const robot = currentModel() ? currentModel().footprint_radius_m : 0.3;
  if (plan.start) {
    const s = plan.start;
    drawDisc(ctx, s.x, s.y, robot, 'rgba(0,160,0,0.5)', 'rgb(0,120,0)');
    polyline(ctx, [[s.x, s.y], [s.x + 2 * Math.cos(s.theta), s.y + 2 * Math.sin(s.theta)]],
      'rgb(0,120,0)', 3);
  }
  if (plan.goal) {
    drawDisc(ctx, plan.goal.x, plan.goal.y, tolerance(), 'rgba(220,0,0,0.35)', 'rgb(200,0,0)');
  }
}

// The speed at each sample of a final trajectory: second order from its wheel speeds, first order
// from the control being applied then.
function sampleSpeeds(traj, samples) {
  if (samples.length && samples[0].length >= 6) return samples.map((s) => Math.abs((s[4] + s[5]) / 2));
  const ends = [];
  let t = 0;
  for (const d of traj.durations_s) { t += d; ends.push(t); }
  return samples.map((s) => {
    let i = ends.findIndex((e) => s[0] < e - 1e-9);
    if (i < 0) i = ends.length - 1;
    const c = traj.controls[i] || [0, 0];
    return Math.abs((c[0] + c[1]) / 2);
  });
}

function drawFinal(ctx) {
  const traj = plan.final && plan.final.trajectory;
  if (!traj || !traj.samples || traj.samples.length < 2) return 0;
  const vmax = currentModel() ? currentModel().wheel_speed_max_mps : 0.7;
  const speeds = sampleSpeeds(traj, traj.samples);
  ctx.lineCap = 'round';
  for (let i = 1; i < traj.samples.length; ++i) {
    const a = traj.samples[i - 1];
    const b = traj.samples[i];
    polyline(ctx, [[a[1], a[2]], [b[1], b[2]]], viridis(speeds[i - 1] / vmax), 4);
  }
  return traj.samples.length - 1;
}

function draw() {
  const ctx = mapCanvas.getContext('2d');
  ctx.fillStyle = '#ddd';
  ctx.fillRect(0, 0, mapCanvas.width, mapCanvas.height);
  if (!plan.map) return;
  drawCells(ctx);
  for (const o of plan.obstacles) drawDisc(ctx, o.x, o.y, o.r, 'rgba(230,120,0,0.6)', 'rgb(160,70,0)');
  const n = plan.improvements.length;
  plan.improvements.forEach((imp, i) => {
    const latest = i === n - 1 && !plan.final;
    polyline(ctx, imp.path, latest ? 'rgb(40,90,220)' : 'rgba(120,140,200,0.5)', latest ? 3 : 1.5);
  });
  const segments = drawFinal(ctx);
  drawStartGoal(ctx);
  mapCanvas.dataset.finalSegments = String(segments);
  mapCanvas.dataset.improvementsDrawn = String(n);
}

function drawCurve() {
  const ctx = curveCanvas.getContext('2d');
  const W = curveCanvas.width;
  const H = curveCanvas.height;
  const L = 44, B = 30, T = 10, R = 10;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  const pts = curvePoints();
  const tmax = Math.max(budgetMs() / 1000, ...pts.map((p) => p[0]));
  const cmax = pts.length ? Math.max(...pts.map((p) => p[1])) * 1.05 : 1;
  const cmin = pts.length ? Math.min(...pts.map((p) => p[1])) * 0.95 : 0;
  const X = (t) => L + (W - L - R) * t / tmax;
  const Y = (c) => H - B - (H - B - T) * (c - cmin) / (cmax - cmin || 1);
  ctx.strokeStyle = '#444';
  ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - L - R, H - B - T);
  ctx.fillStyle = '#222';
  ctx.font = '11px sans-serif';
  ctx.fillText('0', L - 4, H - B + 12);
  ctx.fillText(`${tmax.toFixed(1)} s`, W - R - 34, H - B + 12);
  ctx.fillText('planning time', L + 60, H - 6);
  ctx.fillText(`${cmax.toFixed(1)} s`, 2, T + 10);
  ctx.fillText(`${cmin.toFixed(1)} s`, 2, H - B);
  ctx.fillText('cost', 2, H / 2);
  if (pts.length) {
    ctx.strokeStyle = 'rgb(40,90,220)';
    ctx.lineWidth = 2;
    ctx.beginPath();
    pts.forEach(([t, c], i) => {
      if (i === 0) ctx.moveTo(X(t), Y(c)); else { ctx.lineTo(X(t), Y(pts[i - 1][1])); ctx.lineTo(X(t), Y(c)); }
    });
    const end = plan.final ? plan.final.elapsed_s : pts[pts.length - 1][0];
    ctx.lineTo(X(Math.max(end, pts[pts.length - 1][0])), Y(pts[pts.length - 1][1]));
    ctx.stroke();
    ctx.fillStyle = 'rgb(200,40,40)';
    for (const [t, c] of pts) { ctx.beginPath(); ctx.arc(X(t), Y(c), 3, 0, 2 * Math.PI); ctx.fill(); }
  }
  curveCanvas.dataset.points = String(pts.length);
}

// The curve's points, [time_s, cost_s]: the final answer's cost trace once it is there, else the
// improvements so far.
function curvePoints() {
  if (plan.final && plan.final.cost_trace.length) return plan.final.cost_trace.map((c) => [c[0], c[2]]);
  return plan.improvements.map((i) => [i.time_s, i.cost_s]);
}

// --- the selectors ---

function currentModel() { return plan.models.find((m) => m.name === $('model').value); }
function budgetMs() { return Number($('budget').value); }
function tolerance() { return Number($('tolerance').value) || 0.5; }

async function loadLists() {
  plan.lists = 'loading';
  try {
    const [maps, models, planners] = await Promise.all(
      [getJson('/api/maps'), getJson('/api/models'), getJson('/api/planners')]);
    plan.maps = maps.maps;
    plan.models = models.models;
    fillSelect($('map'), plan.maps.map((m) => m.name), 'Berlin_1_512');
    fillSelect($('model'), plan.models.map((m) => m.name), 'second_order');
    fillSelect($('planner'), planners.planners.map((p) => p.name), 'dirt_ma');
    plan.lists = 'loaded';
    document.body.dataset.lists = 'loaded';
    await selectMap();
  } catch (e) {
    plan.lists = 'failed';
    showError(e.message);
  }
}

async function selectMap() {
  plan.map = plan.maps.find((m) => m.name === $('map').value) || null;
  plan.cells = null;
  plan.start = plan.goal = plan.final = null;
  plan.improvements = [];
  plan.obstacles = [];
  plan.next = 'start';
  mapCanvas.dataset.map = '';
  fitMap();
  hint();
  if (!plan.map) return;
  const name = plan.map.name;
  try {
    const response = await fetch(`/api/map-cells?name=${encodeURIComponent(name)}`, { cache: 'force-cache' });
    if (!response.ok) throw new Error(errorText(await response.json(), `map cells: HTTP ${response.status}`));
    const bytes = new Uint8Array(await response.arrayBuffer());
    if (plan.map.name !== name) return;
    plan.cells = cellsCanvas(bytes, plan.map.width_cells, plan.map.height_cells);
    mapCanvas.dataset.map = name;
    draw();
  } catch (e) {
    showError(`${name}: ${e.message} (the map is drawn grey; planning still works)`);
  }
}

function cellsCanvas(bytes, w, h) {
  if (bytes.length !== w * h) throw new Error(`map cells: ${bytes.length} bytes for ${w}x${h} cells`);
  const c = document.createElement('canvas');
  c.width = w;
  c.height = h;
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(w, h);
  const shade = [255, 60, 170];  // free, blocked, unknown
  for (let i = 0; i < bytes.length; ++i) {
    const v = shade[bytes[i]] ?? 0;
    img.data[4 * i] = img.data[4 * i + 1] = img.data[4 * i + 2] = v;
    img.data[4 * i + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
  return c;
}

function hint() {
  const mode = clickMode();
  $('hint').textContent = mode === 'obstacles' ? 'Click to add an obstacle, click one to remove it, drag one to move it.'
    : mode === 'pan' ? 'Drag to pan.'
      : plan.next === 'start' ? 'Next click: the start (drag to set its heading).'
        : 'Next click: the goal (then it plans).';
}

function clickMode() { return document.querySelector('input[name=mode]:checked').value; }

// --- planning ---

function plannerParams() {
  const params = {};
  for (const item of $('params').value.split(',').map((s) => s.trim()).filter(Boolean)) {
    const eq = item.indexOf('=');
    if (eq <= 0) throw new Error(`planner parameter "${item}": want name=value`);
    params[item.slice(0, eq).trim()] = item.slice(eq + 1).trim();
  }
  return params;
}

function planRequest() {
  const model = currentModel();
  const start = [plan.start.x, plan.start.y, plan.start.theta];
  if (model && model.system === 'second_order') start.push(0, 0);
  const request = {
    map: plan.map.name, model: $('model').value, planner: $('planner').value,
    blossom: Number($('blossom').value), start: { values: start },
    goal: { x_m: plan.goal.x, y_m: plan.goal.y, tolerance_m: tolerance() },
    budget_ms: budgetMs(), sample_period_s: model ? model.step_s : 0.1,
    planner_params: plannerParams(),
    obstacles: plan.obstacles.map((o, i) => ({ id: `click${i + 1}`, disc: { x_m: o.x, y_m: o.y, radius_m: o.r } })),
  };
  if ($('seed').value.trim()) request.seed = $('seed').value.trim();
  return request;
}

function setResult(fields) {
  for (const [id, text] of Object.entries(fields)) $(id).textContent = text;
}

function resetResult() {
  setResult({ outcome: '–', cost: '–', improvements: '0', iterations: '–', 'first-solution': '–', message: '–' });
  $('outcome').dataset.outcome = '';
}

async function runPlan() {
  if (!plan.map || !plan.start || !plan.goal) { showError('Click a start and a goal on the map first.'); return; }
  if (plan.abort) plan.abort.abort();
  showError('');
  let body;
  try { body = JSON.stringify(planRequest()); } catch (e) { showError(e.message); return; }
  const abort = new AbortController();
  plan.abort = abort;
  plan.improvements = [];
  plan.final = null;
  plan.refused = false;
  resetResult();
  setResult({ status: 'planning…' });
  $('status').dataset.state = 'planning';
  draw();
  drawCurve();
  try {
    const response = await fetch('/api/plan', { method: 'POST', body, signal: abort.signal,
      headers: { 'Content-Type': 'application/json' } });
    if (!response.ok) throw new Error(errorText(await response.json(), `plan: HTTP ${response.status}`));
    await readEvents(response, onPlanEvent);
    if (plan.abort === abort) finishPlan(plan.final ? 'done' : plan.refused ? 'refused' : 'failed');
  } catch (e) {
    if (e.name === 'AbortError') { if (plan.abort === abort) finishPlan('stopped'); return; }
    showError(e.message);
    finishPlan('failed');
  }
}

function finishPlan(state) {
  plan.abort = null;
  plan.plans += 1;
  setResult({ status: state });
  $('status').dataset.state = state;
}

function pathOf(traj) {
  if (traj.samples && traj.samples.length) return traj.samples.map((s) => [s[1], s[2]]);
  return traj.states.map((s) => [s[0], s[1]]);
}

function onPlanEvent(name, data) {
  if (name === 'improvement') {
    plan.improvements.push({ time_s: data.time_s, cost_s: data.cost_s, path: pathOf(data.trajectory),
      at_ms: performance.now() });
    setResult({ improvements: String(plan.improvements.length), cost: `${data.cost_s.toFixed(2)} s (so far)` });
  } else if (name === 'final') {
    plan.final = data;
    plan.finalAtMs = performance.now();
    const first = data.first_solution_s == null ? 'none'
      : `${data.first_solution_s.toFixed(3)} s, iteration ${data.first_solution_iteration}`;
    setResult({ outcome: data.outcome, cost: data.trajectory.states.length ? `${data.cost_s.toFixed(2)} s` : '–',
      iterations: String(data.iterations), 'first-solution': first, message: data.message || '–',
      improvements: String(plan.improvements.length) });
    $('outcome').dataset.outcome = data.outcome;
    showSpeedLegend();
  } else if (name === 'error') {
    plan.refused = true;
    showError(errorText(data, 'the plan failed'));
  }
  draw();
  drawCurve();
}

function showSpeedLegend() {
  const model = currentModel();
  const ramp = $('speed-ramp');
  const ctx = ramp.getContext('2d');
  for (let i = 0; i < ramp.width; ++i) { ctx.fillStyle = viridis(i / (ramp.width - 1)); ctx.fillRect(i, 0, 1, ramp.height); }
  $('speed-max').textContent = `${model ? model.wheel_speed_max_mps : 0.7} m/s`;
  $('speed-legend').hidden = false;
}

// --- mouse ---

const drag = { button: -1, from: null, last: null, obstacle: null, moved: false };

function obstacleAt(x, y) {
  for (let i = plan.obstacles.length - 1; i >= 0; --i) {
    const o = plan.obstacles[i];
    if (Math.hypot(o.x - x, o.y - y) <= o.r) return o;
  }
  return null;
}

mapCanvas.addEventListener('contextmenu', (e) => e.preventDefault());
mapCanvas.addEventListener('mousedown', (e) => {
  if (!plan.map) return;
  const p = eventToCanvas(e);
  drag.button = e.button === 0 && clickMode() === 'pan' ? 1 : e.button;
  drag.from = p;
  drag.last = p;
  drag.moved = false;
  drag.obstacle = e.button === 0 && clickMode() === 'obstacles' ? obstacleAt(...canvasToWorld(...p)) : null;
});

mapCanvas.addEventListener('mousemove', (e) => {
  const p = eventToCanvas(e);
  if (plan.map) {
    const [x, y] = canvasToWorld(...p);
    $('cursor-pos').textContent = `(${x.toFixed(2)}, ${y.toFixed(2)}) m`;
  }
  if (drag.button < 0) return;
  if (Math.hypot(p[0] - drag.from[0], p[1] - drag.from[1]) > 4) drag.moved = true;
  if (drag.button === 1 || drag.button === 2) {
    plan.view.tx += p[0] - drag.last[0];
    plan.view.ty += p[1] - drag.last[1];
    draw();
  } else if (drag.obstacle && drag.moved) {
    [drag.obstacle.x, drag.obstacle.y] = canvasToWorld(...p);
    draw();
  } else if (clickMode() === 'points' && plan.next === 'start' && drag.moved) {
    draw();
    const ctx = mapCanvas.getContext('2d');
    ctx.strokeStyle = 'rgb(0,120,0)';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(...drag.from);
    ctx.lineTo(...p);
    ctx.stroke();
  }
  drag.last = p;
});

window.addEventListener('mouseup', (e) => {
  if (drag.button < 0) return;
  const button = drag.button;
  drag.button = -1;
  if (button !== 0 || !plan.map) return;
  const to = eventToCanvas(e);
  if (clickMode() === 'obstacles') obstacleClick(to);
  else if (clickMode() === 'points') pointClick(to);
  hint();
  draw();
});

function obstacleClick(to) {
  if (drag.obstacle) {
    if (!drag.moved) plan.obstacles.splice(plan.obstacles.indexOf(drag.obstacle), 1);
  } else {
    const [x, y] = canvasToWorld(...to);
    plan.obstacles.push({ x, y, r: Number($('obstacle-radius').value) || 1 });
  }
  drag.obstacle = null;
}

function pointClick(to) {
  const [x, y] = canvasToWorld(...drag.from);
  if (plan.next === 'start') {
    const [tx, ty] = canvasToWorld(...to);
    const theta = drag.moved ? Math.atan2(ty - y, tx - x) : (plan.start ? plan.start.theta : 0);
    plan.start = { x, y, theta };
    plan.goal = null;
    plan.next = 'goal';
  } else {
    plan.goal = { x, y };
    plan.next = 'start';
    runPlan();
  }
}

mapCanvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  zoomAt(...eventToCanvas(e), e.deltaY < 0 ? 1.2 : 1 / 1.2);
}, { passive: false });

// --- wiring ---

$('map').addEventListener('change', selectMap);
$('model').addEventListener('change', draw);
$('plan').addEventListener('click', runPlan);
$('stop').addEventListener('click', () => { if (plan.abort) plan.abort.abort(); });
$('clear-obstacles').addEventListener('click', () => { plan.obstacles = []; draw(); });
$('fit').addEventListener('click', fitMap);
for (const r of document.querySelectorAll('input[name=mode]')) r.addEventListener('change', hint);

function resizeMap() {
  const rect = mapCanvas.getBoundingClientRect();
  if (rect.width > 0 && Math.round(rect.width) !== mapCanvas.width) {
    mapCanvas.width = Math.round(rect.width);
    mapCanvas.height = Math.round(rect.height);
    fitMap();
  }
}
window.addEventListener('resize', resizeMap);
// Lists that could not be read (the service was down) are read again once it serves.
lcplan.onServing.push(() => { if (plan.lists === 'failed') loadLists(); });
window.addEventListener('load', () => { resizeMap(); drawCurve(); hint(); loadLists(); });
