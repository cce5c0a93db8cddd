// doornav viewer: the map on a canvas with pan and zoom, doors at their
// estimated angles, the pose estimate, particles, the plan; live over SSE.

const $ = (id) => document.getElementById(id);
const canvas = $('map');
const ctx = canvas.getContext('2d');

const COLORS = { closed: '#d03a3a', partial: '#e58a16', open: '#2e9d4a' };
const deg = (r) => (r * 180) / Math.PI;

const app = {
  meta: null,        // GET /api/map
  mapImage: null,    // the static map PNG
  likelihood: null,  // the likelihood field PNG (when shown)
  state: null,       // the latest SSE state
  particles: [],
  view: { scale: 40, ox: 0, oy: 0 },  // screen px per metre, screen px of the world origin
  draft: { goal: null, via: [] },
  drag: null,
  lastParticles: 0,
  lastLikelihood: 0,
  events: 0,
};
window.doornav = app;  // for the browser test and the curious

// ---------------------------------------------------------------- HTTP ----
function authHeaders() {
  const t = $('token').value || localStorage.getItem('doornav-token') || '';
  return t ? { Authorization: `Bearer ${t}` } : {};
}
async function getJson(path) {
  const r = await fetch(path, { headers: authHeaders() });
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.json();
}
async function postJson(path, body) {
  const r = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', ...authHeaders() },
    body: JSON.stringify(body),
  });
  let data = null;
  try { data = await r.json(); } catch { data = null; }
  return { ok: r.ok, status: r.status, data };
}
function loadImage(src) {
  return new Promise((resolve, reject) => {
    const img = new Image();
    img.onload = () => resolve(img);
    img.onerror = () => reject(new Error(`cannot load ${src}`));
    img.src = src;
  });
}

// ---------------------------------------------------------- transforms ----
const sx = (x) => app.view.ox + x * app.view.scale;
const sy = (y) => app.view.oy - y * app.view.scale;
const wx = (px) => (px - app.view.ox) / app.view.scale;
const wy = (py) => (app.view.oy - py) / app.view.scale;

function worldRect() {
  const m = app.meta;
  return { x0: m.origin[0], y0: m.origin[1], x1: m.origin[0] + m.width * m.resolution,
           y1: m.origin[1] + m.height * m.resolution };
}
function fit() {
  if (!app.meta) return;
  const r = worldRect();
  const W = canvas.clientWidth, H = canvas.clientHeight;
  app.view.scale = 0.96 * Math.min(W / (r.x1 - r.x0), H / (r.y1 - r.y0));
  app.view.ox = (W - (r.x1 - r.x0) * app.view.scale) / 2 - r.x0 * app.view.scale;
  app.view.oy = (H + (r.y1 - r.y0) * app.view.scale) / 2 + r.y0 * app.view.scale;
}
function resize() {
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.round(canvas.clientWidth * dpr);
  canvas.height = Math.round(canvas.clientHeight * dpr);
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  draw();
}

// ------------------------------------------------------------- drawing ----
let frame = 0;
function draw() {
  if (frame) return;
  frame = requestAnimationFrame(() => { frame = 0; render(); });
}

function line(x0, y0, x1, y1) {
  ctx.beginPath(); ctx.moveTo(sx(x0), sy(y0)); ctx.lineTo(sx(x1), sy(y1)); ctx.stroke();
}
function arrow(x, y, th, len, color, width = 2) {
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width;
  const ex = x + len * Math.cos(th), ey = y + len * Math.sin(th);
  line(x, y, ex, ey);
  const a = 0.45, h = Math.min(0.25, len * 0.4);
  ctx.beginPath();
  ctx.moveTo(sx(ex), sy(ey));
  ctx.lineTo(sx(ex - h * Math.cos(th - a)), sy(ey - h * Math.sin(th - a)));
  ctx.lineTo(sx(ex - h * Math.cos(th + a)), sy(ey - h * Math.sin(th + a)));
  ctx.closePath(); ctx.fill();
}

function drawDoor(d, showTruth) {
  const [hx, hy] = d.hinge;
  const L = d.length;
  const [lo, hi] = d.opening_range;
  const toScreenAngle = (a) => -(d.closed_heading + a);  // canvas y points down
  // Opening range: a faint sector.
  ctx.fillStyle = 'rgba(60, 90, 160, 0.07)';
  ctx.strokeStyle = 'rgba(60, 90, 160, 0.35)';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(sx(hx), sy(hy));
  ctx.arc(sx(hx), sy(hy), L * app.view.scale, toScreenAngle(hi), toScreenAngle(lo));
  ctx.closePath(); ctx.fill(); ctx.stroke();
  const color = COLORS[d.state] || '#555';
  // Uncertainty: the sector of +-1 std around the estimate.
  const s = Math.min(d.angle_std, Math.PI);
  if (s > 0.01) {
    ctx.fillStyle = color + '33';
    ctx.beginPath();
    ctx.moveTo(sx(hx), sy(hy));
    ctx.arc(sx(hx), sy(hy), L * app.view.scale, toScreenAngle(d.angle + s), toScreenAngle(d.angle - s));
    ctx.closePath(); ctx.fill();
  }
  if (showTruth && d.true_angle !== undefined) {
    ctx.setLineDash([4, 4]); ctx.strokeStyle = '#333'; ctx.lineWidth = 1.2;
    const t = d.closed_heading + d.true_angle;
    line(hx, hy, hx + L * Math.cos(t), hy + L * Math.sin(t));
    ctx.setLineDash([]);
  }
  const a = d.closed_heading + d.angle;
  ctx.strokeStyle = color; ctx.lineCap = 'round';
  ctx.lineWidth = Math.max(3, 0.05 * app.view.scale);
  line(hx, hy, hx + L * Math.cos(a), hy + L * Math.sin(a));
  ctx.lineCap = 'butt';
  ctx.fillStyle = '#111';
  ctx.beginPath(); ctx.arc(sx(hx), sy(hy), 3, 0, 2 * Math.PI); ctx.fill();
  if (app.view.scale > 25) {
    ctx.fillStyle = '#334'; ctx.font = '11px system-ui';
    const mid = d.closed_heading + (lo + hi) / 2;
    ctx.fillText(d.id, sx(hx + 0.6 * L * Math.cos(mid)) + 4, sy(hy + 0.6 * L * Math.sin(mid)));
  }
}

function drawEllipse(x, y, cov, color) {
  // 2-sigma ellipse of the xy covariance.
  const a = cov[0][0], b = cov[0][1], c = cov[1][1];
  const tr = a + c, det = a * c - b * b;
  const l1 = tr / 2 + Math.sqrt(Math.max(0, tr * tr / 4 - det));
  const l2 = tr / 2 - Math.sqrt(Math.max(0, tr * tr / 4 - det));
  const th = Math.atan2(l1 - a, b || 1e-12);
  const r1 = Math.max(2 * Math.sqrt(Math.max(l1, 0)) * app.view.scale, 3);
  const r2 = Math.max(2 * Math.sqrt(Math.max(l2, 0)) * app.view.scale, 3);
  ctx.strokeStyle = color; ctx.lineWidth = 1.5; ctx.fillStyle = color + '22';
  ctx.beginPath(); ctx.ellipse(sx(x), sy(y), r1, r2, -th, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
}

function render() {
  const W = canvas.clientWidth, H = canvas.clientHeight;
  ctx.fillStyle = '#dfe3ea'; ctx.fillRect(0, 0, W, H);
  if (!app.meta || !app.mapImage) return;
  const r = worldRect();
  ctx.imageSmoothingEnabled = app.view.scale < 20;
  ctx.drawImage(app.mapImage, sx(r.x0), sy(r.y1), (r.x1 - r.x0) * app.view.scale, (r.y1 - r.y0) * app.view.scale);
  if ($('show-likelihood').checked && app.likelihood) {
    ctx.globalAlpha = 0.75;
    ctx.drawImage(app.likelihood, sx(r.x0), sy(r.y1), (r.x1 - r.x0) * app.view.scale, (r.y1 - r.y0) * app.view.scale);
    ctx.globalAlpha = 1;
  }
  const st = app.state;
  const showTruth = $('show-truth').checked;
  if (st) {
    if ($('show-particles').checked) {
      ctx.fillStyle = 'rgba(90, 60, 200, 0.45)';
      for (const p of app.particles) ctx.fillRect(sx(p[0]) - 1, sy(p[1]) - 1, 2, 2);
    }
    const wp = st.path.waypoints;
    if (wp.length > 1) {
      ctx.strokeStyle = '#2563eb'; ctx.lineWidth = 3; ctx.lineJoin = 'round';
      ctx.beginPath(); ctx.moveTo(sx(wp[0][0]), sy(wp[0][1]));
      for (const p of wp.slice(1)) ctx.lineTo(sx(p[0]), sy(p[1]));
      ctx.stroke();
    }
    st.path.via.forEach((v, i) => {
      ctx.fillStyle = '#2563eb'; ctx.beginPath(); ctx.arc(sx(v[0]), sy(v[1]), 6, 0, 2 * Math.PI); ctx.fill();
      ctx.fillStyle = '#fff'; ctx.font = 'bold 10px system-ui'; ctx.fillText(String(i + 1), sx(v[0]) - 3, sy(v[1]) + 4);
    });
    if (st.path.goal) {
      const g = st.path.goal;
      arrow(g[0], g[1], g[2], 0.6, '#1e3a8a', 3);
      ctx.strokeStyle = '#1e3a8a'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(sx(g[0]), sy(g[1]), 8, 0, 2 * Math.PI); ctx.stroke();
    }
    for (const d of st.doors) drawDoor(d, showTruth);
    const pose = st.pose;
    if (showTruth && pose.true_pose) {
      const t = pose.true_pose;
      ctx.strokeStyle = '#555'; ctx.setLineDash([3, 3]); ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(sx(t[0]), sy(t[1]), 0.3 * app.view.scale, 0, 2 * Math.PI); ctx.stroke();
      ctx.setLineDash([]);
    }
    const [x, y, th] = pose.pose;
    drawEllipse(x, y, pose.covariance, pose.converged ? '#0f766e' : '#b45309');
    ctx.strokeStyle = '#0f766e'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(sx(x), sy(y), 0.3 * app.view.scale, 0, 2 * Math.PI); ctx.stroke();
    arrow(x, y, th, 0.5, '#0f766e', 2.5);
  }
  // The goal being chosen.
  const dr = app.draft;
  dr.via.forEach((v) => {
    ctx.strokeStyle = '#9333ea'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(sx(v[0]), sy(v[1]), 6, 0, 2 * Math.PI); ctx.stroke();
  });
  if (dr.goal) arrow(dr.goal[0], dr.goal[1], dr.goal[2], 0.6, '#9333ea', 3);
  drawScaleBar();
}

function drawScaleBar() {
  const targetPx = 120;
  const m = targetPx / app.view.scale;
  const pow = Math.pow(10, Math.floor(Math.log10(m)));
  const nice = [1, 2, 5, 10].map((k) => k * pow).filter((v) => v <= m).pop() || pow;
  $('scalebar-bar').style.width = `${nice * app.view.scale}px`;
  $('scalebar-label').textContent = nice >= 1 ? `${nice} m` : `${Math.round(nice * 100)} cm`;
}

// --------------------------------------------------------------- panel ----
function renderPanel() {
  const st = app.state;
  if (!st) return;
  const tbody = $('doors').querySelector('tbody');
  $('door-count').textContent = `(${st.doors.length})`;
  for (const d of st.doors) {
    let row = tbody.querySelector(`tr[data-door="${d.id}"]`);
    if (!row) {
      row = document.createElement('tr');
      row.dataset.door = d.id;
      row.innerHTML = `<td class="id"></td><td class="est mono"></td><td class="st"></td><td class="true mono"></td>`;
      const sliderRow = document.createElement('tr');
      sliderRow.dataset.slider = d.id;
      const [lo, hi] = d.opening_range;
      sliderRow.innerHTML = `<td colspan="4" class="slider"><input type="range" min="${lo}" max="${hi}" step="0.01"
        value="${d.true_angle ?? d.angle}" aria-label="true angle of ${d.id}"></td>`;
      const input = sliderRow.querySelector('input');
      input.addEventListener('change', async () => {
        const res = await postJson(`/api/doors/${encodeURIComponent(d.id)}`, { angle: Number(input.value) });
        showAnswer(res.ok ? `${d.id}: moving to ${deg(Number(input.value)).toFixed(0)}°`
                          : `${d.id}: ${res.data?.error?.message || 'HTTP ' + res.status}`, res.ok);
      });
      tbody.appendChild(row);
      tbody.appendChild(sliderRow);
    }
    row.querySelector('.id').textContent = d.id;
    row.querySelector('.est').textContent = `${deg(d.angle).toFixed(1)}° ± ${deg(d.angle_std).toFixed(1)}°`;
    row.querySelector('.st').innerHTML = `<span class="badge ${d.state}">${d.state}</span>`;
    row.querySelector('.true').textContent = d.true_angle !== undefined ? `${deg(d.true_angle).toFixed(1)}°` : '—';
  }
  const p = st.pose;
  $('pose').textContent = `x ${p.pose[0].toFixed(2)} m  y ${p.pose[1].toFixed(2)} m  θ ${deg(p.pose[2]).toFixed(1)}°\n` +
    `${p.converged ? 'converged' : 'not converged'} · ${st.particles} particles · update ${st.update_ms.toFixed(1)} ms`;
  $('clock').textContent = `t = ${st.t.toFixed(1)} s`;
  $('status').textContent = `${st.path.status}${st.path.message ? ': ' + st.path.message : ''}` +
    (st.path.replans ? ` · ${st.path.replans} replans` : '');
}

function showAnswer(text, ok) {
  const el = $('answer');
  el.textContent = text;
  el.className = `answer ${ok ? 'ok' : 'err'}`;
}
function updateGoalLine() {
  const dr = app.draft;
  $('send').disabled = !dr.goal;
  $('goal-line').textContent = dr.goal
    ? `goal (${dr.goal[0].toFixed(2)}, ${dr.goal[1].toFixed(2)}, ${deg(dr.goal[2]).toFixed(0)}°)` +
      (dr.via.length ? ` via ${dr.via.length} subgoal${dr.via.length > 1 ? 's' : ''}` : '')
    : dr.via.length ? `${dr.via.length} subgoal(s); click for the goal` : 'No goal chosen: click the map.';
}

// --------------------------------------------------------------- input ----
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('pointerdown', (e) => {
  canvas.setPointerCapture(e.pointerId);
  const rect = canvas.getBoundingClientRect();
  const px = e.clientX - rect.left, py = e.clientY - rect.top;
  const pan = e.button !== 0 || e.ctrlKey || e.metaKey;
  app.drag = { pan, px, py, x: wx(px), y: wy(py), th: 0, moved: false, shift: e.shiftKey,
               ox: app.view.ox, oy: app.view.oy };
});
canvas.addEventListener('pointermove', (e) => {
  const rect = canvas.getBoundingClientRect();
  const px = e.clientX - rect.left, py = e.clientY - rect.top;
  $('cursor').textContent = `x ${wx(px).toFixed(2)} m, y ${wy(py).toFixed(2)} m`;
  const d = app.drag;
  if (!d) return;
  if (Math.hypot(px - d.px, py - d.py) > 4) d.moved = true;
  if (d.pan) {
    app.view.ox = d.ox + (px - d.px);
    app.view.oy = d.oy + (py - d.py);
  } else if (d.moved) {
    d.th = Math.atan2(wy(py) - d.y, wx(px) - d.x);
    if (!d.shift) app.draft.goal = [d.x, d.y, d.th];
  }
  draw();
});
canvas.addEventListener('pointerup', () => {
  const d = app.drag;
  app.drag = null;
  if (!d || d.pan) return;
  const pose = [d.x, d.y, d.moved ? d.th : 0];
  if (d.shift) app.draft.via.push(pose); else app.draft.goal = pose;
  updateGoalLine();
  draw();
});
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  const rect = canvas.getBoundingClientRect();
  const px = e.clientX - rect.left, py = e.clientY - rect.top;
  const x = wx(px), y = wy(py);
  app.view.scale = Math.min(400, Math.max(2, app.view.scale * Math.exp(-e.deltaY * 0.0015)));
  app.view.ox = px - x * app.view.scale;
  app.view.oy = py + y * app.view.scale;
  draw();
}, { passive: false });
canvas.addEventListener('dblclick', () => { fit(); draw(); });

$('send').addEventListener('click', async () => {
  const dr = app.draft;
  if (!dr.goal) return;
  showAnswer('planning…', true);
  const res = await postJson('/api/goal', { goal: dr.goal, via: dr.via });
  if (res.ok) {
    const p = res.data.plan;
    showAnswer(`planned: ${p.path_length_m.toFixed(1)} m in ${p.plan_ms.toFixed(0)} ms — driving`, true);
    app.draft = { goal: null, via: [] };
    updateGoalLine();
  } else {
    showAnswer(res.data?.error ? `${res.data.error.code}: ${res.data.error.message}` : `HTTP ${res.status}`, false);
  }
  draw();
});
$('clear').addEventListener('click', () => { app.draft = { goal: null, via: [] }; updateGoalLine(); draw(); });
for (const id of ['show-particles', 'show-truth']) $(id).addEventListener('change', draw);
$('show-likelihood').addEventListener('change', () => { refreshLikelihood(true); draw(); });
$('token').addEventListener('change', () => localStorage.setItem('doornav-token', $('token').value));
window.addEventListener('resize', resize);

// ----------------------------------------------------------------- live ----
async function refreshParticles() {
  if (!$('show-particles').checked || performance.now() - app.lastParticles < 500) return;
  app.lastParticles = performance.now();
  try { app.particles = (await getJson('/api/particles?max=1500')).particles; } catch { /* next event */ }
}
async function refreshLikelihood(force) {
  if (!$('show-likelihood').checked) return;
  if (!force && performance.now() - app.lastLikelihood < 2000) return;
  app.lastLikelihood = performance.now();
  try { app.likelihood = await loadImage(`/api/map.png?likelihood=1&t=${Date.now()}`); draw(); } catch { /* later */ }
}

function connect() {
  const conn = $('conn');
  const es = new EventSource('/api/events');
  es.onopen = () => { conn.textContent = 'live'; conn.className = 'conn live'; };
  es.onerror = () => {
    // EventSource reconnects by itself; show it.
    conn.textContent = es.readyState === EventSource.CLOSED ? 'lost' : 'reconnecting…';
    conn.className = es.readyState === EventSource.CLOSED ? 'conn lost' : 'conn connecting';
    if (es.readyState === EventSource.CLOSED) setTimeout(connect, 2000);
  };
  es.addEventListener('state', (e) => {
    app.state = JSON.parse(e.data);
    app.events += 1;
    renderPanel();
    refreshParticles();
    refreshLikelihood(false);
    draw();
  });
}

async function main() {
  resize();
  app.meta = await getJson('/api/map');
  $('scenario').textContent = app.meta.name;
  app.mapImage = await loadImage('/api/map.png');
  fit();
  draw();
  app.state = await getJson('/api/state');
  renderPanel();
  draw();
  connect();
  document.body.dataset.ready = '1';
}
main().catch((e) => showAnswer(String(e), false));
