// The page of `lcplan web` in a real browser: Debian's chromium, headless, driven by
// playwright-core (pinned in package-lock.json). Started by browser_test.sh, which runs the
// planner service and lcplan web on loopback.
//
// Usage: node browser_test.mjs URL SCREENSHOT_DIR SERVER_PID
// Exit 0 when every check passed; 1 with "FAIL: ..." on stderr otherwise. Every wait is bounded.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';

const [url, shots, serverPid] = process.argv.slice(2);
if (!url || !shots || !serverPid) {
  console.error('usage: node browser_test.mjs URL SCREENSHOT_DIR SERVER_PID');
  process.exit(2);
}
// Berlin_1_512's problems 0 and 1 (bench/experiments/problems.yaml).
const PROBLEMS = [
  { start: [14.645, 38.348, -0.263], goal: [15.677, 16.474] },
  { start: [32.725, 45.036, 1.666], goal: [2.211, 44.375] },
];
const PLAN_TIMEOUT_MS = 90000;

function fail(message) {
  throw new Error(message);
}
function check(condition, message) {
  if (!condition) fail(message);
}

function executable() {
  for (const p of [process.env.CHROMIUM, '/usr/lib/chromium/chromium', '/usr/bin/chromium']) {
    if (p && fs.existsSync(p)) return p;
  }
  fail('no chromium: install it (deploy/install-deps.sh installs Debian\'s chromium)');
}

async function shot(page, name) {
  const file = path.join(shots, name);
  await page.screenshot({ path: file, fullPage: true });
  console.log(`screenshot ${file}`);
}

// Presses at the start, drags along its heading (2 m), releases; then clicks the goal.
async function clickStartAndGoal(page, problem) {
  const [sx, sy, th] = problem.start;
  const from = await page.evaluate(([x, y]) => window.plan.worldToClient(x, y), [sx, sy]);
  const to = await page.evaluate(([x, y]) => window.plan.worldToClient(x, y),
    [sx + 2 * Math.cos(th), sy + 2 * Math.sin(th)]);
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  await page.mouse.move(to[0], to[1], { steps: 5 });
  await page.mouse.up();
  const goal = await page.evaluate(([x, y]) => window.plan.worldToClient(x, y), problem.goal);
  await page.mouse.click(goal[0], goal[1]);
}

// Waits until the plan that follows `plansBefore` finished; returns what the page shows.
async function waitForPlan(page, plansBefore) {
  await page.waitForFunction((n) => window.plan.plans > n, plansBefore, { timeout: PLAN_TIMEOUT_MS });
  return page.evaluate(() => ({
    status: document.getElementById('status').dataset.state,
    outcome: document.getElementById('outcome').dataset.outcome,
    cost: document.getElementById('cost').textContent,
    improvements: Number(document.getElementById('improvements').textContent),
    points: Number(document.getElementById('curve-canvas').dataset.points),
    segments: Number(document.getElementById('map-canvas').dataset.finalSegments),
    error: document.getElementById('error').hidden ? '' : document.getElementById('error').textContent,
    start: window.plan.start,
    // How long before the final answer the first improvement was drawn, ms.
    firstAheadMs: window.plan.improvements.length
      ? window.plan.finalAtMs - window.plan.improvements[0].at_ms : 0,
  }));
}

// Pixels of the map canvas that are not grey: the start, goal, obstacles and paths (the map's
// cells are white, dark and mid grey).
async function colouredPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('map-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 40) n += 1;
    }
    return n;
  });
}

function checkExact(result, what) {
  check(result.status === 'done', `${what}: status ${result.status} (error: ${result.error})`);
  check(result.outcome === 'exact_solution', `${what}: outcome ${result.outcome}, want exact_solution`);
  check(/^\d+\.\d\d s$/.test(result.cost), `${what}: cost shown as "${result.cost}"`);
  // The curve is the final's cost trace: every improvement, also those the stream coalesced.
  check(result.improvements >= 1 && result.points >= result.improvements,
    `${what}: ${result.points} curve points for ${result.improvements} improvements`);
  check(result.segments > 10, `${what}: ${result.segments} final path segments drawn`);
  check(!result.error, `${what}: error shown: ${result.error}`);
}

async function planView(page, requests) {
  await page.waitForSelector('#health[data-status=SERVING]', { timeout: 30000 });
  await page.waitForFunction(() => document.getElementById('map-canvas').dataset.map === 'Berlin_1_512',
    null, { timeout: 30000 });
  await page.selectOption('#map', 'Berlin_1_512');
  await page.selectOption('#model', 'second_order');
  await page.selectOption('#planner', 'dirt_ma');
  await page.selectOption('#budget', '5000');
  const blank = await colouredPixels(page);

  await clickStartAndGoal(page, PROBLEMS[0]);
  const first = await waitForPlan(page, 0);
  checkExact(first, 'first plan');
  check(Math.abs(first.start.theta - PROBLEMS[0].start[2]) < 0.05,
    `the start's heading is ${first.start.theta}, dragged ${PROBLEMS[0].start[2]}`);
  // Live: the first improvement was drawn while the planner still had most of its 5 s.
  check(first.firstAheadMs > 1500, `the first improvement came only ${first.firstAheadMs} ms before the final`);
  const drawn = await colouredPixels(page);
  check(drawn > blank + 200, `the plan drew ${drawn - blank} coloured pixels`);
  console.log(`first plan: ${first.outcome}, cost ${first.cost}, ${first.improvements} improvements, the first ${Math.round(first.firstAheadMs)} ms before the final`);
  await shot(page, 'plan_1.png');

  await clickStartAndGoal(page, PROBLEMS[1]);
  const second = await waitForPlan(page, 1);
  checkExact(second, 'second plan');
  check(requests.length === 2 && requests[1].goal.x_m !== requests[0].goal.x_m,
    `the second click's plan asked for another goal (${requests.length} requests)`);
  console.log(`second plan: ${second.outcome}, cost ${second.cost}, ${second.improvements} improvements`);
  await shot(page, 'plan_2.png');

  // An obstacle placed by clicking goes into the request.
  await page.check('input[name=mode][value=obstacles]');
  const o = await page.evaluate(() => window.plan.worldToClient(20, 44.5));
  await page.mouse.click(o[0], o[1]);
  await page.click('#plan');
  const third = await waitForPlan(page, 2);
  const sent = requests[requests.length - 1].obstacles;
  check(sent.length === 1 && Math.abs(sent[0].disc.x_m - 20) < 0.2 && sent[0].disc.radius_m === 1,
    `the obstacle was sent as ${JSON.stringify(sent)}`);
  check(third.status === 'done' && third.outcome, `the plan with an obstacle: ${JSON.stringify(third)}`);
  console.log(`plan with an obstacle: ${third.outcome}, cost ${third.cost}`);
  await shot(page, 'plan_obstacle.png');

  // A request the server refuses: its status and message on the page.
  await page.fill('#params', 'no_such_parameter=1');
  await page.click('#plan');
  const refused = await waitForPlan(page, 3);
  check(refused.status === 'refused' && /^INVALID_ARGUMENT: .*no_such_parameter/.test(refused.error),
    `the refused request shows "${refused.error}"`);
  console.log(`refused: ${refused.error}`);
  await shot(page, 'plan_refused.png');
  await page.fill('#params', '');
}

async function resultsView(page) {
  await page.click('#tab-results');
  await page.waitForFunction(() => Number(document.getElementById('results-canvas').dataset.groups) >= 2,
    null, { timeout: 30000 });
  await page.selectOption('#robot', 'second_order');
  await page.waitForFunction(() => window.results.data && window.results.data.robot === 'second_order',
    null, { timeout: 30000 });
  const groups = Number(await page.getAttribute('#results-canvas', 'data-groups'));
  const canvas = page.locator('#results-canvas');
  const box = await canvas.boundingBox();
  await canvas.hover({ position: { x: box.width * 0.8, y: box.height / 2 } });
  const hover = await page.textContent('#results-hover');
  check(/dirt_ma_b8 .*cost/.test(hover) && /dirt_rand_b8 .*cost/.test(hover), `hover shows "${hover}"`);
  await shot(page, 'results.png');
  await page.uncheck('#planner-toggles input[value=dirt_rand]');
  const fewer = Number(await page.getAttribute('#results-canvas', 'data-groups'));
  check(fewer === groups - 1, `switching dirt_rand off left ${fewer} of ${groups} groups`);
  const summary = await page.locator('#summary tbody tr').count();
  check(summary === groups, `the summary has ${summary} rows for ${groups} groups`);
  console.log(`results: ${groups} groups, hover: ${hover.split('\n')[0]}`);
}

async function unreachable(page) {
  process.kill(Number(serverPid), 'SIGKILL');
  await page.waitForSelector('#health[data-status=UNREACHABLE]', { timeout: 30000 });
  const text = await page.textContent('#health');
  check(/unreachable/.test(text), `the health line says "${text}"`);
  console.log(`server gone: ${text}`);
  await shot(page, 'unreachable.png');
}

async function main() {
  fs.mkdirSync(shots, { recursive: true });
  const browser = await chromium.launch({ executablePath: executable(), headless: true,
    args: ['--no-sandbox', '--disable-gpu'] });
  const errors = [];
  try {
    const page = await browser.newPage({ viewport: { width: 1500, height: 900 } });
    page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    const requests = [];
    page.on('request', (r) => { if (r.url().endsWith('/api/plan')) requests.push(JSON.parse(r.postData())); });
    await page.goto(url, { timeout: 30000 });
    await planView(page, requests);
    await resultsView(page);
    await page.click('#tab-plan');
    await unreachable(page);
    const unexpected = errors.filter((e) => !/Failed to load resource/.test(e));
    check(unexpected.length === 0, `errors in the page: ${unexpected.join('; ')}`);
  } finally {
    await browser.close();
  }
}

main().then(() => console.log('PASS'), (e) => {
  console.error(`FAIL: ${e.message}`);
  process.exit(1);
});
