// lcplan web, the results view: an experiment directory's curves (normalised cost or share solved
// against normalised time or iterations, median and interquartile band per planner and blossom
// size), with planner toggles, robot, map and blossom filters, and the values under the cursor.
'use strict';

const results = {
  experiments: [],
  data: null,        // the selected experiment's curves (GET /api/experiment)
  hidden: new Set(), // planners switched off
  blossoms: new Set(), // blossom sizes switched off ("" for planners without one)
  hoverIndex: -1,
  opened: false,
};
window.results = results;

const rq = (id) => document.getElementById(id);
const resultsCanvas = rq('results-canvas');
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2',
  '#17becf', '#7f7f7f', '#bcbd22'];
const PLOT = { L: 56, R: 16, T: 14, B: 40 };

// "dirt_ma_b8" -> {planner: "dirt_ma", blossom: "8"}; "sst" -> {planner: "sst", blossom: ""}.
function splitGroup(group) {
  const m = /^(.*)_b(\d+)$/.exec(group);
  return m ? { planner: m[1], blossom: m[2] } : { planner: group, blossom: '' };
}

function visibleGroups() {
  if (!results.data) return [];
  return results.data.groups.filter((g) => {
    const { planner, blossom } = splitGroup(g);
    return !results.hidden.has(planner) && !results.blossoms.has(blossom);
  });
}

function colorOf(group) { return PALETTE[results.data.groups.indexOf(group) % PALETTE.length]; }

results.open = async function open() {
  if (results.opened) return;
  results.opened = true;
  try {
    const list = await getJson('/api/experiments');
    results.experiments = list.experiments;
    if (!list.configured) {
      rq('results-note').textContent = 'No experiments: start lcplan web with --experiments DIR (an `lcplan experiment run --out` directory).';
      return;
    }
    if (!list.experiments.length) {
      rq('results-note').textContent = 'The --experiments directory holds no runs.jsonl.';
      return;
    }
    fillSelect(rq('experiment'), list.experiments.map((e) => e.name));
    selectExperiment();
  } catch (e) {
    results.opened = false;
    showError(e.message);
  }
};

function selectExperiment() {
  const e = results.experiments.find((x) => x.name === rq('experiment').value);
  if (!e) return;
  fillSelect(rq('robot'), e.robots, 'second_order');
  const maps = rq('results-map');
  maps.replaceChildren(new Option('every map', ''), ...e.maps.map((m) => new Option(m, m)));
  toggles('planner-toggles', [...new Set(e.groups.map((g) => splitGroup(g).planner))], results.hidden);
  toggles('blossom-toggles', [...new Set(e.groups.map((g) => splitGroup(g).blossom))], results.blossoms);
  loadCurves();
}

// Checkboxes, one per value, all on; a box switched off puts its value in `off`.
function toggles(id, values, off) {
  const box = rq(id);
  box.replaceChildren(box.querySelector('legend'));
  off.clear();
  for (const v of values) {
    const label = document.createElement('label');
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.checked = true;
    input.value = v;
    input.addEventListener('change', () => { if (input.checked) off.delete(v); else off.add(v); drawResults(); });
    label.append(input, ` ${v === '' ? 'none' : v}`);
    box.append(label);
  }
}

async function loadCurves() {
  const q = new URLSearchParams({ name: rq('experiment').value, robot: rq('robot').value, map: rq('results-map').value });
  try {
    results.data = await getJson(`/api/experiment?${q}`);
    rq('results-note').textContent = `${results.data.runs} runs of ${results.data.robot}` +
      (results.data.map ? ` on ${results.data.map}` : ' on every map') +
      '; cost / the best any planner found for the problem; time and iterations / the most any planner needed for its first solution.';
    showError('');
  } catch (e) {
    results.data = null;
    showError(e.message);
  }
  fillSummary();
  drawResults();
}

function fillSummary() {
  const body = rq('summary').querySelector('tbody');
  const rows = results.data ? results.data.summary : [];
  const fmt = (v, d) => (v == null ? '–' : v.toFixed(d));
  body.replaceChildren(...rows.map((s) => {
    const tr = document.createElement('tr');
    for (const text of [s.group, s.runs, s.solved, fmt(s.median_norm_cost, 3), fmt(s.median_first_solution_s, 3)]) {
      const td = document.createElement('td');
      td.textContent = String(text);
      tr.append(td);
    }
    return tr;
  }));
}

function currentSeries() {
  const c = results.data.curves;
  const axis = document.querySelector('input[name=axis]:checked').value;
  return { grid: axis === 'time' ? c.time_grid : c.iteration_grid,
    curves: axis === 'time' ? c.vs_time : c.vs_iterations, axis };
}

function metric() { return document.querySelector('input[name=metric]:checked').value; }

// The plot's scales: log x over the grid, linear y over what is shown.
function scales(grid, curves, groups) {
  const W = resultsCanvas.width;
  const H = resultsCanvas.height;
  const lx0 = Math.log10(grid[0]);
  const lx1 = Math.log10(grid[grid.length - 1]);
  let ymax = 1;
  if (metric() === 'cost') {
    for (const g of groups) for (const v of curves[g].q3) if (v != null) ymax = Math.max(ymax, v);
    ymax = Math.min(ymax * 1.05, 10);
  }
  return {
    X: (x) => PLOT.L + (W - PLOT.L - PLOT.R) * (Math.log10(x) - lx0) / (lx1 - lx0 || 1),
    Y: (y) => H - PLOT.B - (H - PLOT.B - PLOT.T) * (metric() === 'cost' ? (y - 1) / (ymax - 1 || 1) : y),
    ymin: metric() === 'cost' ? 1 : 0, ymax,
  };
}

function drawAxes(ctx, s, grid, axis) {
  const W = resultsCanvas.width;
  const H = resultsCanvas.height;
  ctx.strokeStyle = '#444';
  ctx.strokeRect(PLOT.L, PLOT.T, W - PLOT.L - PLOT.R, H - PLOT.B - PLOT.T);
  ctx.fillStyle = '#222';
  ctx.font = '12px sans-serif';
  for (let e = Math.ceil(Math.log10(grid[0])); e <= Math.log10(grid[grid.length - 1]); ++e) {
    ctx.fillText(`1e${e}`, s.X(10 ** e) - 10, H - PLOT.B + 14);
  }
  ctx.fillText(`normalised ${axis} (log)`, W / 2 - 60, H - 8);
  ctx.fillText(s.ymax.toFixed(2), 4, PLOT.T + 10);
  ctx.fillText(s.ymin.toFixed(2), 4, H - PLOT.B);
  ctx.save();
  ctx.translate(14, H / 2 + 30);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(metric() === 'cost' ? 'cost / best' : 'share solved', 0, 0);
  ctx.restore();
}

function drawGroup(ctx, s, grid, curve, color) {
  const clampY = (v) => s.Y(Math.min(v, s.ymax));
  if (metric() === 'cost') {
    ctx.fillStyle = color;
    ctx.globalAlpha = 0.15;
    for (let i = 1; i < grid.length; ++i) {
      if (curve.q1[i] == null || curve.q3[i] == null) continue;
      ctx.fillRect(s.X(grid[i - 1]), clampY(curve.q3[i]), s.X(grid[i]) - s.X(grid[i - 1]),
        clampY(curve.q1[i]) - clampY(curve.q3[i]));
    }
    ctx.globalAlpha = 1;
  }
  const values = metric() === 'cost' ? curve.median : curve.solved_share;
  ctx.strokeStyle = color;
  ctx.lineWidth = 2;
  ctx.beginPath();
  let pen = false;
  values.forEach((v, i) => {
    if (v == null) { pen = false; return; }
    if (pen) ctx.lineTo(s.X(grid[i]), clampY(v)); else ctx.moveTo(s.X(grid[i]), clampY(v));
    pen = true;
  });
  ctx.stroke();
}

function drawResults() {
  const ctx = resultsCanvas.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, resultsCanvas.width, resultsCanvas.height);
  resultsCanvas.dataset.groups = '0';
  if (!results.data) return;
  const { grid, curves, axis } = currentSeries();
  const groups = visibleGroups().filter((g) => curves[g]);
  if (grid.length < 2) {
    ctx.fillStyle = '#222';
    ctx.fillText('No run of this selection found a solution: there is no curve to draw.', 20, 30);
    return;
  }
  const s = scales(grid, curves, groups);
  drawAxes(ctx, s, grid, axis);
  groups.forEach((g) => drawGroup(ctx, s, grid, curves[g], colorOf(g)));
  groups.forEach((g, i) => {
    ctx.fillStyle = colorOf(g);
    ctx.fillRect(resultsCanvas.width - PLOT.R - 150, PLOT.T + 8 + 16 * i, 14, 3);
    ctx.fillText(g, resultsCanvas.width - PLOT.R - 130, PLOT.T + 13 + 16 * i);
  });
  if (results.hoverIndex >= 0) {
    const x = s.X(grid[results.hoverIndex]);
    ctx.strokeStyle = '#888';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(x, PLOT.T);
    ctx.lineTo(x, resultsCanvas.height - PLOT.B);
    ctx.stroke();
  }
  resultsCanvas.dataset.groups = String(groups.length);
}

function hover(e) {
  if (!results.data || currentSeries().grid.length < 2) return;
  const rect = resultsCanvas.getBoundingClientRect();
  const px = (e.clientX - rect.left) * resultsCanvas.width / rect.width;
  const { grid, curves, axis } = currentSeries();
  const groups = visibleGroups().filter((g) => curves[g]);
  const s = scales(grid, curves, groups);
  let best = 0;
  grid.forEach((x, i) => { if (Math.abs(s.X(x) - px) < Math.abs(s.X(grid[best]) - px)) best = i; });
  results.hoverIndex = best;
  const fmt = (v) => (v == null ? 'not yet' : v.toFixed(3));
  const lines = [`normalised ${axis} ${grid[best].toPrecision(3)}`];
  for (const g of groups) {
    const c = curves[g];
    lines.push(`${g.padEnd(14)} cost ${fmt(c.median[best])} [${fmt(c.q1[best])}, ${fmt(c.q3[best])}]  solved ${(100 * c.solved_share[best]).toFixed(0)} %`);
  }
  rq('results-hover').textContent = lines.join('\n');
  drawResults();
}

rq('experiment').addEventListener('change', selectExperiment);
rq('robot').addEventListener('change', loadCurves);
rq('results-map').addEventListener('change', loadCurves);
for (const r of document.querySelectorAll('input[name=axis], input[name=metric]')) r.addEventListener('change', drawResults);
resultsCanvas.addEventListener('mousemove', hover);
