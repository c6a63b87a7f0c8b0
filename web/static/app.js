// SET Inspector dashboard: MJPEG video, SSE telemetry plots (uPlot, or a canvas fallback),
// controls that POST to the REST API. No build step; the page state is exposed on
// window.inspector (and data-* attributes on <body>) for end-to-end tests.
'use strict';

const QUANTITIES = [
  { key: 'h', title: 'body height h', unit: 'm' },
  { key: 'vx', title: 'forward velocity vx (trunk frame)', unit: 'm/s' },
  { key: 'vy', title: 'lateral velocity vy (trunk frame)', unit: 'm/s' },
  { key: 'vz', title: 'vertical velocity vz (trunk frame)', unit: 'm/s' },
];
const COLORS = ['#d53f8c', '#3182ce', '#38a169', '#dd6b20', '#805ad5', '#00a3c4', '#718096'];
// Camera azimuths (deg) as engine/render/renderer.cpp sets them: turn a drag on the video into a world direction.
const CAMERA_AZIMUTH = { track: 135, side: 90, front: 180, top: 90, fixed: 120 };

const $ = (id) => document.getElementById(id);
const inspector = (window.inspector = {
  messages: 0, samples: 0, frames: 0, frameSeq: 0, videoOpen: false, state: null, last: null, episode: null, errors: [], plotKind: null,
  posts: { applied: 0, late: 0, failed: 0 },  // this page's requests: applied at a tick, answered before applying, refused or lost
});

// ---------------------------------------------------------------- REST
async function post(path, body) {
  try {
    const r = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body || {}) });
    const j = await r.json().catch(() => ({}));
    if (!r.ok) { inspector.posts.failed += 1; flash(`${path}: ${j.error || r.status}`); }
    else if (j.applied === false) inspector.posts.late += 1;
    else inspector.posts.applied += 1;
    return { ok: r.ok, status: r.status, body: j };
  } catch (e) {
    inspector.posts.failed += 1;
    flash(`${path}: ${e}`);
    return { ok: false, status: 0, body: {} };
  }
}

let flashTimer = null;
function flash(text) {
  inspector.errors.push(text);
  const n = $('notes');
  n.textContent = text;
  n.hidden = false;
  clearTimeout(flashTimer);
  flashTimer = setTimeout(showNotes, 4000);
}

let staticNotes = [];
function showNotes() {
  const n = $('notes');
  n.textContent = staticNotes.join(' · ');
  n.hidden = staticNotes.length === 0;
}

// ---------------------------------------------------------------- telemetry buffers
let estimators = [];  // names, in the server's order
let buf = null;       // { t: [], truth: [[],[],[],[]], est: {name: [[],[],[],[]]} }
let rmse = null;      // { name: { sse: [4], n } } over the episode
let dirty = false;
let previousBuf = null;  // the episode before this one: a fork's original run
let ghost = null;        // the original run's truth after the fork: { episode, until, byTick: Map(tick -> [h, vx, vy, vz]) }

function resetBuffers() {
  buf = { t: [], truth: QUANTITIES.map(() => []), est: {} };
  rmse = {};
  for (const name of estimators) {
    buf.est[name] = QUANTITIES.map(() => []);
    rmse[name] = { sse: [0, 0, 0, 0], n: 0 };
  }
  dirty = true;
}

function windowSeconds() { return Number($('window').value); }

function addSamples(samples) {
  for (const s of samples) {
    if (inspector.episode !== null && s.episode !== inspector.episode) {  // cleared on reset
      previousBuf = buf;
      resetBuffers();
    }
    inspector.episode = s.episode;
    buf.t.push(s.t);
    for (let q = 0; q < 4; q++) buf.truth[q].push(s.truth[q]);
    for (const name of estimators) {
      const e = s.est[name];
      if (!e || !buf.est[name]) continue;
      for (let q = 0; q < 4; q++) {
        buf.est[name][q].push(e[q]);
        const d = e[q] - s.truth[q];
        rmse[name].sse[q] += d * d;
      }
      rmse[name].n += 1;
    }
    inspector.last = s;
  }
  // Keep the server's history (60 s, what the review can go back to) and a little more.
  const keepFrom = buf.t.length ? buf.t[buf.t.length - 1] - 61 : 0;
  let drop = 0;
  while (drop < buf.t.length && buf.t[drop] < keepFrom) drop++;
  if (drop > 0) {
    buf.t.splice(0, drop);
    for (const a of buf.truth) a.splice(0, drop);
    for (const name in buf.est) for (const a of buf.est[name]) a.splice(0, drop);
  }
  dirty = true;
}

// The legend of plot q (0 h, 1 vx, 2 vy, 3 vz): {series: text}, for tests and the review.
inspector.legend = (q) => (plots[q] ? plots[q].legend() : {});

// After a fork (GET /api/state "fork"), the original run's truth from the fork's tick on is drawn
// beside the fork's (the series "original run"): the same moment, driven two ways.
const tickKey = (t) => Math.round(t * 1000);
function followFork(s) {
  const f = s.fork || {};
  if (ghost && ghost.episode !== s.episode) ghost = null;  // a later reset: the comparison is over
  if (!f.finished || !previousBuf || (ghost && ghost.episode === s.episode) || inspector.episode !== s.episode) return;
  const byTick = new Map();
  previousBuf.t.forEach((t, i) => { if (t >= f.until - 1e-6) byTick.set(tickKey(t), previousBuf.truth.map((a) => a[i])); });
  ghost = { episode: s.episode, until: f.until, byTick };
  inspector.ghostPoints = byTick.size;
  dirty = true;
}
const ghostValues = (ts, q) => ts.map((t) => { const v = ghost && ghost.byTick.get(tickKey(t)); return v ? v[q] : null; });

// The true quantity q (0 h, 1 vx, 2 vy, 3 vz) since sim time t0 in this episode, for tests (a push
// shows as a vy spike, a walk as a forward velocity).
inspector.truthSince = (q, t0) => buf.truth[q].filter((v, i) => buf.t[i] >= t0);

function rmseText(name, q) {
  const r = rmse[name];
  return r && r.n ? Math.sqrt(r.sse[q] / r.n).toFixed(3) : '–';
}

// ---------------------------------------------------------------- plots
let plots = [];  // one per quantity: { draw(), resize(), destroy(), legend() }
let reviewT = null;  // the review cursor's sim time (null: live); the plots centre on it

// The review (web/static/timeline.js) moves the plots' cursor; null returns them to live.
function setReviewCursor(t) {
  reviewT = t;
  dirty = true;
}

// [first, end) of the buffered samples the plots show: the last window, or in review the window
// centred on the cursor.
function visibleSlice() {
  const t = buf.t;
  if (!t.length) return [0, 0];
  const w = windowSeconds();
  const from = reviewT === null ? t[t.length - 1] - w : reviewT - w / 2;
  const to = reviewT === null ? Infinity : reviewT + w / 2;
  let i = 0;
  while (i < t.length && t[i] < from) i++;
  let j = i;
  while (j < t.length && t[j] <= to) j++;
  return [i, j];
}

// Index into ts of the sample nearest the review cursor, or null (live, or no sample near it).
function cursorIndex(ts) {
  if (reviewT === null || !ts.length) return null;
  let best = 0;
  ts.forEach((t, k) => { if (Math.abs(t - reviewT) < Math.abs(ts[best] - reviewT)) best = k; });
  return Math.abs(ts[best] - reviewT) < 0.011 ? best : null;
}

const fmt4 = (v) => (v == null || !Number.isFinite(v) ? '–' : v.toFixed(4));

// The cursor's vertical line on a plot's canvas context, x in canvas pixels.
function drawCursorLine(g, x, top, height) {
  g.save();
  g.strokeStyle = '#e53e3e';
  g.lineWidth = 2;
  g.beginPath();
  g.moveTo(x, top);
  g.lineTo(x, top + height);
  g.stroke();
  g.restore();
}

function makeUplot(el, q) {
  const value = (self, v) => fmt4(v);
  const series = [{ label: 't [s]', value: (self, v) => (v == null ? '–' : v.toFixed(2)) }, { label: 'true', stroke: '#1a202c', width: 1.5, value }];
  estimators.forEach((name, i) => series.push({ label: name, stroke: COLORS[i % COLORS.length], width: 1, dash: [6, 4], value }));
  series.push({ label: 'original run', stroke: '#a0aec0', width: 2.5, value });
  let cursorIdx = null, legendHeld = false;
  const u = new uPlot({
    width: el.clientWidth || 600, height: 170, series,
    scales: { x: { time: false } },
    axes: [{ label: 'sim time [s]' }, { label: QUANTITIES[q].unit, size: 55 }],
    legend: { live: true },
    cursor: { drag: { x: true, y: false } },
    hooks: {
      draw: [(self) => {
        if (cursorIdx === null) return;
        drawCursorLine(self.ctx, self.valToPos(self.data[0][cursorIdx], 'x', true), self.bbox.top, self.bbox.height);
      }],
    },
  }, [[], [], ...estimators.map(() => []), []], el);
  return {
    draw() {
      const [i, j] = visibleSlice();
      const ts = buf.t.slice(i, j);
      const data = [ts, buf.truth[q].slice(i, j), ...estimators.map((n) => buf.est[n][q].slice(i, j)), ghostValues(ts, q)];
      cursorIdx = cursorIndex(data[0]);
      u.setData(data);
      if (cursorIdx !== null) u.setLegend({ idx: cursorIdx });
      else if (legendHeld) u.setLegend({ idx: null });  // back to live: no stale values
      legendHeld = cursorIdx !== null;
      const labels = u.root.querySelectorAll('.u-legend .u-series .u-label');
      estimators.forEach((n, k) => { if (labels[k + 2]) labels[k + 2].textContent = `${n} (RMSE ${rmseText(n, q)})`; });
    },
    // The legend's values: {series: text} ("t", "true", then each estimator by name).
    legend() {
      const out = {};
      const rows = u.root.querySelectorAll('.u-legend .u-series');
      ['t', 'true', ...estimators, 'original run'].forEach((n, k) => { const v = rows[k] && rows[k].querySelector('.u-value'); if (v) out[n] = v.textContent; });
      return out;
    },
    resize() { u.setSize({ width: el.clientWidth, height: 170 }); },
    destroy() { u.destroy(); },
  };
}

// A small canvas plot for when uPlot is not installed: same series, toggles as checkboxes.
function makeCanvasPlot(el, q) {
  const legend = document.createElement('div');
  legend.className = 'fallback-legend';
  const names = ['true', ...estimators, 'original run'];
  const shown = names.map(() => true);
  const values = {};  // the legend's values at the review cursor
  const labels = names.map((n, k) => {
    const l = document.createElement('label');
    const cb = document.createElement('input');
    cb.type = 'checkbox';
    cb.checked = true;
    cb.onchange = () => { shown[k] = cb.checked; dirty = true; };
    const span = document.createElement('span');
    span.style.color = k === 0 ? '#1a202c' : k === names.length - 1 ? '#a0aec0' : COLORS[(k - 1) % COLORS.length];
    l.append(cb, span);
    legend.append(l);
    return span;
  });
  const canvas = document.createElement('canvas');
  canvas.className = 'fallback';
  el.append(canvas, legend);
  return {
    draw() {
      const dpr = window.devicePixelRatio || 1;
      const w = canvas.clientWidth, h = canvas.clientHeight;
      canvas.width = w * dpr;
      canvas.height = h * dpr;
      const g = canvas.getContext('2d');
      g.scale(dpr, dpr);
      g.clearRect(0, 0, w, h);
      const [i0, i1] = visibleSlice();
      const t = buf.t.slice(i0, i1);
      const lines = [buf.truth[q].slice(i0, i1), ...estimators.map((n) => buf.est[n][q].slice(i0, i1)), ghostValues(t, q)];
      const c = cursorIndex(t);
      names.forEach((n, k) => {
        values[n] = c === null ? '–' : fmt4(lines[k][c]);
        const base = k === 0 ? 'true' : `${n} (RMSE ${rmseText(n, q)})`;
        labels[k].textContent = c === null ? base : `${base}: ${values[n]}`;
      });
      if (t.length < 2) return;
      let lo = Infinity, hi = -Infinity;
      lines.forEach((a, k) => { if (shown[k]) for (const v of a) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
      if (!(hi > lo)) { lo -= 0.5; hi += 0.5; }
      const pad = 0.05 * (hi - lo);
      lo -= pad; hi += pad;
      const x = (v) => 45 + ((v - t[0]) / (t[t.length - 1] - t[0] || 1)) * (w - 50);
      const y = (v) => 5 + (1 - (v - lo) / (hi - lo)) * (h - 20);
      g.fillStyle = '#6b7480';
      g.font = '11px sans-serif';
      g.fillText(hi.toFixed(2), 2, 12);
      g.fillText(lo.toFixed(2), 2, h - 16);
      g.fillText(`${t[0].toFixed(1)} s`, 45, h - 2);
      g.fillText(`${t[t.length - 1].toFixed(1)} s`, w - 45, h - 2);
      lines.forEach((a, k) => {
        if (!shown[k]) return;
        g.strokeStyle = k === 0 ? '#1a202c' : k === names.length - 1 ? '#a0aec0' : COLORS[(k - 1) % COLORS.length];
        g.setLineDash(k === 0 ? [] : [6, 4]);
        g.lineWidth = k === 0 ? 1.5 : 1;
        g.beginPath();
        a.forEach((v, j) => { if (v !== null) (j && a[j - 1] !== null ? g.lineTo(x(t[j]), y(v)) : g.moveTo(x(t[j]), y(v))); });
        g.stroke();
      });
      if (c !== null) drawCursorLine(g, x(t[c]), 5, h - 20);
    },
    legend() { return { ...values }; },
    resize() { dirty = true; },
    destroy() { el.innerHTML = ''; },
  };
}

function buildPlots() {
  for (const p of plots) p.destroy();
  const root = $('plots');
  root.innerHTML = '';
  const haveUplot = typeof window.uPlot === 'function';
  inspector.plotKind = haveUplot ? 'uplot' : 'canvas';
  $('plot-kind').textContent = haveUplot ? '' : 'uPlot is not installed (npm ci): simple canvas plots';
  plots = QUANTITIES.map((quantity, q) => {
    const box = document.createElement('div');
    box.className = 'plot';
    box.dataset.quantity = quantity.key;
    const h = document.createElement('h3');
    h.textContent = `${quantity.title} [${quantity.unit}] — truth solid, estimators dashed`;
    const el = document.createElement('div');
    box.append(h, el);
    root.append(box);
    return haveUplot ? makeUplot(el, q) : makeCanvasPlot(el, q);
  });
  dirty = true;
}

function frame() {
  if (dirty && !$('freeze').checked && buf) {
    for (const p of plots) p.draw();
    dirty = false;
  }
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------- streams
function connectEvents() {
  const es = new EventSource('/events');
  es.onopen = () => { $('banner-lost').hidden = true; };
  es.onmessage = (ev) => {
    const msg = JSON.parse(ev.data);
    inspector.messages += 1;
    inspector.samples += msg.samples.length;
    if (buf) addSamples(msg.samples);
    document.body.dataset.samples = inspector.samples;
    if (inspector.last) document.body.dataset.fsmState = inspector.last.state;
  };
  es.onerror = () => { $('banner-lost').hidden = false; };
}

function connectVideo() {
  const img = $('video');
  // An MJPEG <img> fires load once; new frames are counted from the server's frame sequence.
  img.onload = () => { inspector.videoOpen = true; $('banner-full').hidden = true; };
  img.onerror = async () => {
    try {
      const r = await fetch('/api/state');
      const s = await r.json();
      const full = s.video && s.video.viewers >= s.video.max_viewers;
      $('banner-full').hidden = !full;
      if (!full && s.video && !s.video.available) flash(`no video: ${s.video.failure || 'renderer unavailable'}`);
    } catch (e) {
      $('banner-lost').hidden = false;
    }
    setTimeout(() => { img.src = `/video.mjpg?retry=${Date.now()}`; }, 3000);
  };
  img.src = '/video.mjpg';
}

// ---------------------------------------------------------------- state polling
let lastEstimatorKey = '';
// The latest request the policy refused or clamped in this episode, with its reason, for 10 s.
function showNotice(notice, now) {
  const el = $('notice');
  const recent = notice && notice.time >= 0 && now - notice.time < 10;
  el.hidden = !recent;
  if (recent) el.textContent = `t ${notice.time.toFixed(2)} s: ${notice.text}`;
}

function applyState(s) {
  inspector.state = s;
  document.body.dataset.ready = '1';
  const key = s.estimators.join(',');
  if (key !== lastEstimatorKey) {
    lastEstimatorKey = key;
    estimators = s.estimators;
    fillSelect($('estimator'), s.estimators.concat(s.missing_estimators), s.driver, s.missing_estimators);
    resetBuffers();
    buildPlots();
  }
  if (document.activeElement !== $('estimator')) $('estimator').value = s.driver;
  if ($('policy').options.length !== s.policies.length) fillSelect($('policy'), s.policies, s.policy, []);
  if (document.activeElement !== $('policy')) $('policy').value = s.policy;
  if (!$('camera').options.length) fillSelect($('camera'), s.cameras, s.video.camera || 'track', []);
  if (window.showReviewState) window.showReviewState(s);
  followFork(s);
  buildSkillButtons(s.skill_table || []);
  updateSkillHeights(s.skill_table || []);
  for (const e of s.skill_table || []) {
    const b = skillButton(e.name), ok = e.available;
    const range = e.height_range ? `, apex ${e.height_range[0].toFixed(2)}–${e.height_range[1].toFixed(2)} m` : '';
    b.disabled = !ok;
    b.title = ok ? `${b.dataset.skill} (key ${b.dataset.key}${range})` :
      s.policy === 'model' ? `${b.dataset.skill}: not available yet — the policy has no such skill in this version` :
      `${b.dataset.skill}: not available — the learned policy ${s.policy} walks only`;
  }
  showNotice(s.notice, s.time);
  showRecording(s.recording || {});
  showSaveLast(s.save_last || {});
  $('pause').textContent = s.paused ? 'resume (space)' : 'pause and review (space)';
  if (document.activeElement !== $('speed')) $('speed').value = String(s.speed);
  staticNotes = s.notes || [];
  if (!flashTimer) showNotes();
  const last = inspector.last;
  const lat = last ? Object.entries(last.lat_us).map(([n, v]) => `${n} ${v.toFixed(0)} µs`).join(', ') : '–';
  const v = s.video || {};
  if (inspector.videoOpen && v.frame_seq && v.frame_seq !== inspector.frameSeq) {
    inspector.frameSeq = v.frame_seq;
    inspector.frames += 1;
    document.body.dataset.frames = inspector.frames;
  }
  $('status').textContent =
    `t ${s.time.toFixed(2)} s │ ${s.state}${s.paused ? ' (paused)' : ''} │ ${s.policy === 'model' ? '' : `policy ${s.policy} │ `}driver ${s.driver}` +
    (s.estimator_faults && s.estimator_faults.length ? ` │ failed: ${s.estimator_faults.join(', ')}` : '') + ` │ RTF ${s.real_time_factor.toFixed(2)} × ${s.speed}` +
    ` │ video ${v.fps != null ? v.fps.toFixed(0) : '–'} fps, frame age ${v.frame_age_ms != null ? v.frame_age_ms.toFixed(0) : '–'} ms` +
    ` │ estimator latency ${lat} │ reset triggers ${s.reset_triggers}${last && last.reset ? ' (now!)' : ''} │ seed ${s.seed}` +
    ` │ this page's requests: ${inspector.posts.applied} applied, ${inspector.posts.late} late, ${inspector.posts.failed} failed` +
    (s.requests ? ` (server: ${s.requests.applied} applied, ${s.requests.late} late, ${s.requests.refused} refused, ${s.requests.failed} failed)` : '');
  document.body.dataset.fsmState = last ? last.state : s.state;
}

// The record button follows the server's recorder: start, stop, and a link to the finished MP4.
function showRecording(r) {
  const b = $('record');
  inspector.recording = r;
  document.body.dataset.recording = r.recording ? '1' : '0';
  b.disabled = !r.available;
  b.textContent = r.recording ? `■ stop recording (${(r.duration || 0).toFixed(1)} s)` : '● record';
  b.title = !r.available ? 'no renderer in this server: nothing to record'
    : r.recording ? 'stop and offer the MP4 for download (R)' : 'record the live video to an MP4 (R); press again to stop';
  $('record-status').textContent = r.error ? `recording: ${r.error}` : r.full ? 'recording full: stop it to save' : '';
  const link = $('recording-link');
  if (r.last) {
    link.href = r.last.url;
    link.download = `set-inspector-recording-${r.last.number}.mp4`;
    link.textContent = `download the recording (${r.last.duration.toFixed(1)} s, ${(r.last.bytes / 1e6).toFixed(1)} MB)`;
    link.hidden = false;
    document.body.dataset.recordingUrl = r.last.url;
  }
}

async function toggleRecording() {
  const r = inspector.recording || {};
  const res = await post('/api/record', { action: r.recording ? 'stop' : 'start' });
  if (res.ok) showRecording(res.body.recording ? { ...r, available: true, recording: true, duration: 0 } : { available: true, recording: false, last: res.body });
}

// "Save the last 20 s": the server re-renders its buffer of recent states into an MP4 (off the sim
// thread); the button follows its progress and a link offers the finished clip.
function showSaveLast(c) {
  const b = $('save-last');
  inspector.saveLast = c;
  document.body.dataset.saving = c.busy ? '1' : '0';
  b.disabled = !c.available || !!c.busy;
  b.textContent = c.busy ? `saving… ${c.frames_done || 0}/${c.frames_total || 0} frames` : `save the last ${c.default_seconds || 20} s (MP4)`;
  b.title = !c.available ? 'no renderer in this server: nothing to render'
    : `re-render the last ${c.default_seconds || 20} s of sim time into an MP4 (${(c.buffered || 0).toFixed(1)} s buffered); the sim runs on meanwhile`;
  $('save-last-status').textContent = c.error ? `save the last seconds: ${c.error}` : '';
  const link = $('last-link');
  if (c.last) {
    link.href = c.last.url;
    link.download = `set-inspector-last-${c.last.number}.mp4`;
    link.textContent = `download the last ${c.last.duration.toFixed(1)} s (${(c.last.bytes / 1e6).toFixed(1)} MB)`;
    link.hidden = false;
    document.body.dataset.lastUrl = c.last.url;
  }
}

async function saveLast() {
  const c = inspector.saveLast || {};
  const res = await post('/api/save_last', { seconds: c.default_seconds || 20 });
  if (res.ok) showSaveLast({ ...c, busy: true, frames_done: 0, frames_total: res.body.frames });
}

// ---------------------------------------------------------------- the report tab
function showView(id) {
  for (const t of document.querySelectorAll('nav.tabs .tab')) {
    const on = t.dataset.view === id;
    t.setAttribute('aria-selected', on ? 'true' : 'false');
    $(t.dataset.view).hidden = !on;
  }
  document.body.dataset.view = id;
  if (id === 'report-view' && !inspector.report) loadReport();
  if (id === 'plots-view') { for (const p of plots) p.resize(); dirty = true; }
}

// GET /api/report: report.md (drawn by markdown.js) with its figures; figures the text does not
// show are added at the end. A missing report says why (the server's error).
async function loadReport() {
  const view = $('report');
  inspector.report = { loading: true };
  document.body.dataset.report = 'loading';
  try {
    const r = await fetch('/api/report');
    const j = await r.json().catch(() => ({}));
    if (!r.ok) {
      view.innerHTML = '';
      const p = document.createElement('p');
      p.className = 'error';
      p.textContent = `No report: ${j.error || r.status}`;
      view.append(p);
      $('report-meta').textContent = '';
      inspector.report = { error: j.error || String(r.status), status: r.status };
      document.body.dataset.report = 'missing';
      return;
    }
    const figures = new Map(j.figures.map((f) => [f.name, f.url]));
    const shown = new Set();
    let html = window.markdownToHtml(j.markdown, (src) => {
      if (!figures.has(src)) return null;
      shown.add(src);
      return figures.get(src);
    });
    const rest = j.figures.filter((f) => !shown.has(f.name));
    if (rest.length) html += '<h2>More figures</h2>' + rest.map((f) => `<img src="${f.url}" alt="${f.name}">`).join('');
    view.innerHTML = html;  // markdown.js escaped every piece of the file's text
    $('report-meta').textContent = `${j.folder} · ${j.modified} · ${j.figures.length} figure(s)`;
    inspector.report = { name: j.name, figures: j.figures.length, modified: j.modified };
    document.body.dataset.report = 'shown';
  } catch (e) {
    inspector.report = { error: String(e) };
    document.body.dataset.report = 'missing';
    view.textContent = `No report: ${e}`;
  }
}

function fillSelect(sel, values, current, disabled) {
  sel.innerHTML = '';
  for (const v of values) {
    const o = document.createElement('option');
    o.value = o.textContent = v;
    if (disabled.includes(v)) { o.disabled = true; o.textContent = `${v} (not loaded)`; }
    sel.append(o);
  }
  sel.value = current;
}

async function pollState() {
  try {
    const answersBefore = commandAnswers;
    const r = await fetch('/api/state');
    if (r.ok) {
      const s = await r.json();
      followCommand(s.command, answersBefore);
      applyState(s);
      $('banner-lost').hidden = true;
    }
  } catch (e) {
    $('banner-lost').hidden = false;
  }
  setTimeout(pollState, 500);
}

// ---------------------------------------------------------------- controls
// The velocity sliders show the command the server applies (GET /api/state "command": set here, over
// the API or by a scenario). A slider under the pointer, or while this page's command is on its way
// (scheduled, posted, or answered during the state's fetch), keeps the user's value.
let commandTimer = null, commandsUnanswered = 0, commandAnswers = 0, sliderHeld = null;
function sendCommand() {
  if (commandTimer) clearTimeout(commandTimer);
  else commandsUnanswered += 1;
  commandTimer = setTimeout(() => {
    commandTimer = null;
    post('/api/command', { vx: +$('vx').value, vy: +$('vy').value, yaw_rate: +$('yaw').value })
      .finally(() => { commandsUnanswered -= 1; commandAnswers += 1; });
  }, 40);
}
const commandSliders = { vx: 'vx', vy: 'vy', yaw: 'yaw_rate' };
for (const id of Object.keys(commandSliders)) $(id).addEventListener('pointerdown', () => { sliderHeld = id; });
window.addEventListener('pointerup', () => { sliderHeld = null; });
window.addEventListener('pointercancel', () => { sliderHeld = null; });
// answersBefore: commandAnswers when the state's fetch began.
function followCommand(command, answersBefore) {
  if (!command || sliderHeld || commandsUnanswered > 0 || answersBefore !== commandAnswers) return;
  for (const [id, key] of Object.entries(commandSliders)) {
    const value = command[key];
    if (typeof value !== 'number' || value === +$(id).value) continue;
    $(id).value = value;
    $(`${id}-out`).textContent = value.toFixed(2);
  }
}

function bindSlider(id, onChange, digits = 2) {
  const el = $(id), out = $(`${id}-out`);
  const show = () => { out.textContent = Number(el.value).toFixed(digits); };
  el.addEventListener('input', () => { show(); if (onChange) onChange(); });
  show();
  return (value) => { el.value = value; show(); if (onChange) onChange(); };
}

const setVx = bindSlider('vx', sendCommand);
const setVy = bindSlider('vy', sendCommand);
const setYaw = bindSlider('yaw', sendCommand);
// Each skill keeps its own apex target (m), within the range the server's skill table gives it; the
// height slider shows and sets the selected skill's (the one chosen beside it, or last asked for).
const skillHeights = {}, skillRanges = {};
const setSkillHeight = bindSlider('jump-height', () => {
  const name = $('height-skill').value;
  if (skillRanges[name]) skillHeights[name] = +$('jump-height').value;
});
function showSkillHeight() {
  const name = $('height-skill').value, range = skillRanges[name], el = $('jump-height');
  el.disabled = !range;
  if (!range) return;
  el.min = String(range[0]);
  el.max = String(range[1]);
  setSkillHeight(skillHeights[name]);
}
function selectHeightSkill(name) {
  if ($('height-skill').value === name) return;
  $('height-skill').value = name;
  showSkillHeight();
}
// The table's ranges; a skill's height starts at its default and is kept inside its range.
function updateSkillHeights(table) {
  let changed = false;
  for (const e of table) {
    const range = e.height_range, old = skillRanges[e.name];
    if (!range) { changed ||= Boolean(old); delete skillRanges[e.name]; continue; }
    if (!old || old[0] !== range[0] || old[1] !== range[1]) changed = true;
    skillRanges[e.name] = range;
    const h = skillHeights[e.name];
    if (typeof h !== 'number' || h < range[0] || h > range[1])
      skillHeights[e.name] = e.default_height;
  }
  if (changed) showSkillHeight();
}
$('height-skill').addEventListener('change', showSkillHeight);
bindSlider('push-dv', null, 1);

function nudge(id, setter, delta) {
  const el = $(id);
  setter(Math.min(+el.max, Math.max(+el.min, +el.value + delta)).toFixed(2));
}
function stopCommand() { setVx(0); setVy(0); setYaw(0); }
function skill(type) {
  const b = skillButton(type);
  if (!b || b.disabled) return flash(`${type}: not available yet`);
  selectHeightSkill(type);
  const height = skillHeights[type];
  post('/api/jump', typeof height === 'number' ? { type, height } : { type });
}
// The skill buttons and keys, one per entry of the server's skill table (GET /api/state
// skill_table), in its order; rebuilt only when the table's names change.
const skillKeys = {};  // key -> skill name
function skillButton(name) { return $('skill-buttons').querySelector(`button[data-skill="${name}"]`); }
function buildSkillButtons(table) {
  const box = $('skill-buttons'), names = table.map((e) => e.name).join(',');
  if (box.dataset.names === names) return;
  box.dataset.names = names;
  box.replaceChildren();
  for (const k of Object.keys(skillKeys)) delete skillKeys[k];
  for (const e of table) {
    const b = document.createElement('button');
    b.id = e.name;
    b.className = 'skill';
    b.dataset.skill = e.name;
    b.dataset.key = e.key.toUpperCase();
    b.textContent = e.label;
    b.onclick = () => skill(e.name);
    box.appendChild(b);
    skillKeys[e.key] = e.name;
  }
  $('skill-keys').textContent = table.map((e) => `, ${e.key.toUpperCase()} ${e.name}`).join('');
  const select = $('height-skill'), selected = select.value;
  select.replaceChildren(...table.map((e) => new Option(e.label, e.name)));
  if (table.some((e) => e.name === selected)) select.value = selected;
}
function push(direction, scale = 1, frame = 'heading') {
  return post('/api/push', { dv: +(Math.min(3, +$('push-dv').value * scale)).toFixed(2), direction, duration: 0.1, frame });
}
// Pausing enters the review at the newest tick (web/static/timeline.js); resuming goes live.
function togglePause() {
  if (inspector.state && inspector.state.paused) post('/api/sim', { action: 'resume' }).then(() => window.reviewLeft());
  else window.reviewAt({});
}

$('stop-cmd').onclick = stopCommand;
for (const b of document.querySelectorAll('button.push')) b.onclick = () => push(b.dataset.dir);
$('pause').onclick = togglePause;
$('record').onclick = toggleRecording;
$('save-last').onclick = saveLast;
for (const t of document.querySelectorAll('nav.tabs .tab')) t.onclick = () => showView(t.dataset.view);
$('report-reload').onclick = loadReport;
$('step').onclick = () => post('/api/sim', { action: 'step', value: 1 });
$('speed').onchange = () => post('/api/sim', { action: 'speed', value: +$('speed').value });
$('reset').onclick = async () => {
  const seed = Math.max(0, Math.floor(+$('seed').value || 0));
  const r = await post('/api/reset', { seed });
  if (r.ok) { stopCommand(); resetBuffers(); }
};
$('estimator').onchange = () => post('/api/estimator', { name: $('estimator').value });
$('policy').onchange = async () => {
  const r = await post('/api/policy', { name: $('policy').value });
  if (r.ok) { stopCommand(); resetBuffers(); }
};
$('camera').onchange = () => post('/api/camera', { name: $('camera').value });
$('window').onchange = () => { dirty = true; };
window.addEventListener('resize', () => { for (const p of plots) p.resize(); dirty = true; });

document.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT' || e.ctrlKey || e.metaKey || e.altKey) return;
  const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  const handled = {
    w: () => nudge('vx', setVx, 0.1), ArrowUp: () => nudge('vx', setVx, 0.1),
    s: () => nudge('vx', setVx, -0.1), ArrowDown: () => nudge('vx', setVx, -0.1),
    a: () => nudge('vy', setVy, 0.1), d: () => nudge('vy', setVy, -0.1),
    ArrowLeft: () => nudge('yaw', setYaw, 0.2), ArrowRight: () => nudge('yaw', setYaw, -0.2),
    '0': stopCommand, Escape: stopCommand,
    p: () => push('front'), r: toggleRecording, ' ': togglePause,
    ',': () => window.reviewAt({ step: -1 }), '.': () => window.reviewAt({ step: 1 }),
    Home: () => window.reviewEnd('from'), End: () => window.reviewEnd('to'),
  }[k] || (skillKeys[k] && (() => skill(skillKeys[k])));
  if (handled) { e.preventDefault(); handled(); }
});

// Push by dragging on the video (like MuJoCo simulate's Ctrl-drag): the drag's direction on the
// screen, turned into world axes with the camera's azimuth; its length scales the Δv slider.
(function dragToPush() {
  const img = $('video'), svg = $('drag-arrow'), line = svg.querySelector('line');
  let start = null;
  img.addEventListener('mousedown', (e) => { e.preventDefault(); start = { x: e.offsetX, y: e.offsetY }; });
  img.addEventListener('mousemove', (e) => {
    if (!start) return;
    svg.hidden = false;
    line.setAttribute('x1', start.x); line.setAttribute('y1', start.y);
    line.setAttribute('x2', e.offsetX); line.setAttribute('y2', e.offsetY);
  });
  const finish = (e) => {
    if (!start) return;
    svg.hidden = true;
    const dx = e.offsetX - start.x, dy = e.offsetY - start.y;
    start = null;
    const len = Math.hypot(dx, dy);
    if (len < 10) return;
    const az = ((CAMERA_AZIMUTH[$('camera').value] ?? 135) * Math.PI) / 180;
    const fwd = [Math.cos(az), Math.sin(az)], right = [Math.sin(az), -Math.cos(az)];
    const sx = dx / len, sy = -dy / len;  // screen right, screen up
    const dir = [sx * right[0] + sy * fwd[0], sx * right[1] + sy * fwd[1], 0];
    push(dir, Math.min(1.5, len / 150), 'world');
  };
  img.addEventListener('mouseup', finish);
  img.addEventListener('mouseleave', (e) => { if (start) finish(e); });
})();

// ---------------------------------------------------------------- start
resetBuffers();
buildPlots();
connectEvents();
connectVideo();
pollState();
requestAnimationFrame(frame);
if (location.hash === '#report') showView('report-view');
if (location.hash === '#attention') showView('attention-view');
