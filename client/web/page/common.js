// lcplan web: what the plan and results views share: the API calls, the error line, the tabs,
// the health line, colours. Plain JavaScript, no library, no network but this page's own server.
'use strict';

const lcplan = {
  health: 'unknown',   // the planner service's last health status
  onServing: [],       // called when the service (again) answers SERVING
};

// The error line: text only (a refused request's gRPC status and message, or what failed).
function showError(text) {
  const box = document.getElementById('error');
  box.textContent = text;
  box.hidden = !text;
}

// "INVALID_ARGUMENT: message" from an API error body ({"error": {code_name, message}}).
function errorText(body, fallback) {
  if (body && body.error) return `${body.error.code_name}: ${body.error.message}`;
  return fallback;
}

// GET a JSON API; resolves to the parsed body, rejects with an Error whose message is the text
// the page shows.
async function getJson(path) {
  let response;
  try {
    response = await fetch(path, { cache: 'no-store' });
  } catch (e) {
    throw new Error(`lcplan web is not answering (${path}: ${e.message})`);
  }
  let body = null;
  try {
    body = await response.json();
  } catch (e) {
    throw new Error(`${path}: HTTP ${response.status}, not JSON`);
  }
  if (!response.ok) throw new Error(errorText(body, `${path}: HTTP ${response.status}`));
  return body;
}

// Reads a server-sent event stream from a fetch response; calls onEvent(name, data) per event.
// At most MAX_READS reads (lcplan web relays at most 100000 messages of a plan).
const MAX_READS = 10000000;
async function readEvents(response, onEvent) {
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  let buffer = '';
  for (let reads = 0; reads < MAX_READS; ++reads) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf('\n\n')) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      let name = 'message';
      let data = '';
      for (const line of block.split('\n')) {
        if (line.startsWith('event: ')) name = line.slice(7);
        else if (line.startsWith('data: ')) data += line.slice(6);
      }
      onEvent(name, data ? JSON.parse(data) : null);
    }
  }
}

// Viridis, 0..1 -> "rgb(...)", interpolated between a few of its stops.
const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
function viridis(t) {
  const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  const c = VIRIDIS[i].map((v, k) => Math.round(v + f * (VIRIDIS[i + 1][k] - v)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

// A select's options: `names`; keeps the selected one if it is still there, else `preferred`.
function fillSelect(select, names, preferred) {
  const old = select.value;
  select.replaceChildren(...names.map((n) => new Option(n, n)));
  if (names.includes(old)) select.value = old;
  else if (names.includes(preferred)) select.value = preferred;
}

// The health line, asked every few seconds.
async function pollHealth() {
  const line = document.getElementById('health');
  let status = 'down';
  let text;
  try {
    const h = await getJson('/api/health');
    status = h.status;
    if (h.status === 'SERVING') text = `planner service ${h.server}: SERVING`;
    else if (h.status === 'UNREACHABLE') {
      text = `planner service ${h.server} unreachable (${errorText(h, h.status)})`;
    } else text = `planner service ${h.server}: ${h.error ? errorText(h, h.status) : h.status}`;
  } catch (e) {
    text = e.message;
  }
  line.textContent = text;
  line.className = 'health ' + ({ SERVING: 'serving', NOT_SERVING: 'not-serving',
    UNREACHABLE: 'unreachable' }[status] || 'down');
  line.dataset.status = status;
  const was = lcplan.health;
  lcplan.health = status;
  if (status === 'SERVING' && was !== 'SERVING') lcplan.onServing.forEach((f) => f());
}

function showTab(name) {
  for (const view of ['plan', 'results']) {
    document.getElementById(`view-${view}`).hidden = view !== name;
    document.getElementById(`tab-${view}`).classList.toggle('active', view === name);
  }
  if (name === 'results' && window.results) window.results.open();
}

document.getElementById('tab-plan').addEventListener('click', () => showTab('plan'));
document.getElementById('tab-results').addEventListener('click', () => showTab('results'));
window.addEventListener('load', () => {
  pollHealth();
  setInterval(pollHealth, 3000);
});
