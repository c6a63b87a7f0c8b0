// The dashboard's page checks, run by tests/web/browser_e2e.sh (ctest Web.BrowserEndToEnd) against a
// live `set-inspector serve`. By hand:
//   build/bin/set-inspector serve --port 18080 &
//   node tests/web/browser_check.mjs http://127.0.0.1:18080/ out/dashboard.png out/report.png
// (serve --reports DIR for the report tab's checks: browser_e2e.sh makes a small report)
// WITHOUT_SKILLS=sideflip (comma-separated): skills the server's policy must lack; every other skill
// must be offered and work. browser_e2e.sh serves a root without configs/skills/sideflip.json.
// playwright-core (npm ci) drives Debian's Chromium headless with a fresh profile. Every wait is on
// page state (window.inspector, the DOM, /api/state): MJPEG and SSE stay open, so `networkidle`
// never comes. Exits 1 with the reasons on any failure; saves a screenshot either way.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const url = process.argv[2] || 'http://127.0.0.1:8080/';
const shot = process.argv[3] || 'dashboard.png';
const reportShot = process.argv[4] || 'report.png';
const ownProfile = !process.env.USER_DATA_DIR;
const profile = process.env.USER_DATA_DIR || mkdtempSync(join(tmpdir(), 'set-inspector-e2e-'));
const api = (path) => new URL(path, url).href;
const skillNames = ['backflip', 'jump', 'sideflip'];  // the order the skills are tried in
const withoutSkills = (process.env.WITHOUT_SKILLS || '').split(',').filter(Boolean);
const offered = skillNames.filter((n) => !withoutSkills.includes(n));

let failed = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failed += 1;
  return ok;
};
const getState = async () => {
  const r = await fetch(api('/api/state'));
  if (r.status !== 200) throw new Error(`/api/state answered ${r.status}`);
  return r.json();
};
const sleep = (ms) => new Promise((f) => setTimeout(f, ms));
const fmt = (x, d = 2) => (typeof x === 'number' ? x.toFixed(d) : String(x));

const pageErrors = [], consoleErrors = [];
let context = null, page = null;
try {
  // launchPersistentContext: Playwright refuses --user-data-dir in args; this is the same thing.
  context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1500, height: 1100 },
  });
  page = context.pages()[0] || (await context.newPage());
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  const timeout = { timeout: 30000 };

  // ---- the page loads and applies the server's state
  const response = await page.goto(url, { waitUntil: 'domcontentloaded' });
  check(response && response.status() === 200, `page loads (${response && response.status()})`);
  await page.waitForFunction(() => document.body.dataset.ready === '1' && window.inspector.state, null, timeout);
  const state0 = await getState();
  check(true, `state applied: estimators ${state0.estimators.join(', ')}; missing ${state0.missing_estimators.join(', ') || 'none'}; plots ${state0.plots}`);

  // ---- video frames arrive: the <img> decodes a frame, the browser's picture changes, and the
  // server's frame sequence (X-Frame-Seq of each part) advances while this page watches.
  await page.waitForFunction(() => document.getElementById('video').naturalWidth > 0, null, timeout);
  const size = await page.evaluate(() => [document.getElementById('video').naturalWidth, document.getElementById('video').naturalHeight]);
  check(size[0] === state0.video.width && size[1] === state0.video.height, `video decodes at ${size[0]}x${size[1]}`);
  const videoHash = () => page.evaluate(() => {
    const img = document.getElementById('video');
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 7) h = (h * 31 + d[i]) >>> 0;
    return h;
  });
  const seqA = (await getState()).video.frame_seq;
  const hashA = await videoHash();
  const t0Wall = Date.now();
  await page.waitForFunction((n) => window.inspector.frames >= n, 5, timeout);
  let hashB = await videoHash();
  for (let i = 0; i < 20 && hashB === hashA; i++) { await sleep(100); hashB = await videoHash(); }
  const sB = await getState();
  const seqB = sB.video.frame_seq;
  const seconds = (Date.now() - t0Wall) / 1000;
  check(seqB > seqA, `X-Frame-Seq advances (${seqA} -> ${seqB} in ${fmt(seconds, 1)} s; server fps ${fmt(sB.video.fps, 0)}, ${sB.video.viewers} viewer(s))`);
  check(sB.video.viewers >= 1, 'the page counts as a video viewer');
  check(hashB !== hashA, 'the picture in the browser changes');

  // ---- plots move: telemetry samples keep arriving over SSE and the plot canvases redraw
  const plotHash = () => page.evaluate(() => {
    const c = document.querySelector('#plots .plot canvas');
    return c ? c.toDataURL().length + ':' + c.toDataURL().slice(-200) : null;
  });
  const n0 = await page.evaluate(() => window.inspector.samples);
  const p0 = await plotHash();
  await page.waitForFunction((n) => window.inspector.samples >= n + 50, n0, timeout);
  await sleep(300);
  const p1 = await plotHash();
  const plots = await page.evaluate(() => ({
    kind: window.inspector.plotKind, count: document.querySelectorAll('#plots .plot').length,
    messages: window.inspector.messages, samples: window.inspector.samples,
  }));
  check(plots.count === 4, `four plots (h, vx, vy, vz): ${plots.count}`);
  check(plots.kind === state0.plots, `plots drawn with ${plots.kind} (server says ${state0.plots})`);
  check(p0 !== null && p1 !== null && p0 !== p1, 'the plot canvas redraws as samples arrive');
  check(plots.samples > n0, `telemetry sample count grows (${n0} -> ${plots.samples}, ${plots.messages} SSE messages)`);
  const statusText = await page.textContent('#status');
  check(/RTF/.test(statusText) && /fps/.test(statusText), `status line: ${statusText.slice(0, 90)}…`);
  check(await page.evaluate(() => document.getElementById('banner-lost').hidden), 'no lost-connection banner');

  // ---- keys: W raises the forward command, 0 zeroes it (applied by the server)
  await page.keyboard.press('w');
  const vxUp = await waitFor(async () => { const s = await getState(); return s.command.vx > 0.05 && s.command.vx; }, 5000);
  check(vxUp !== null, `key W sets vx (server command vx ${fmt(vxUp)})`);
  await page.keyboard.press('0');
  const vxZero = await waitFor(async () => { const s = await getState(); return Math.abs(s.command.vx) < 1e-9; }, 5000);
  check(vxZero !== null, 'key 0 stops (server command vx 0)');

  // ---- the velocity sliders follow the command the server applies, whoever set it
  const postCommand = (body) => fetch(api('/api/command'), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  await postCommand({ vx: 0.5 });
  const slid = await waitFor(() => page.evaluate(() => document.getElementById('vx').value === '0.5' && document.getElementById('vx-out').textContent), 5000);
  check(slid === '0.50', `vx set over the API moves the page's slider (${slid})`);
  await postCommand({ vx: 0 });
  const back = await waitFor(() => page.evaluate(() => document.getElementById('vx').value === '0' && document.getElementById('vx-out').textContent), 5000);
  check(back === '0.00', `and back to 0 (${back})`);

  // ---- a push button makes a lateral velocity spike in the telemetry (true vy in the plot buffers)
  await page.waitForFunction(() => window.inspector.last && ['stand', 'locomotion'].includes(window.inspector.last.state), null, timeout);
  const tBefore = await page.evaluate(() => window.inspector.last.t);
  await page.waitForFunction((t) => window.inspector.last.t > t + 0.5, tBefore, timeout);
  const baseline = await page.evaluate((t) => Math.max(0, ...window.inspector.truthSince(2, t).map(Math.abs)), tBefore);
  const tPush = await page.evaluate(() => window.inspector.last.t);
  const dv = await page.evaluate(() => Number(document.getElementById('push-dv').value));
  await page.click('button.push[data-dir="left"]');
  await page.waitForFunction((t) => window.inspector.last.t > t + 0.6, tPush, timeout);
  const spike = await page.evaluate((t) => Math.max(0, ...window.inspector.truthSince(2, t).map(Math.abs)), tPush);
  check(spike > Math.max(0.3, baseline + 0.25),
        `push left (Δv ${dv} m/s) shows as a vy spike: max |vy| ${fmt(spike)} m/s after, ${fmt(baseline)} m/s before`);

  // ---- skills: the buttons follow the server's advertised availability
  const skills = (await getState()).skills;
  for (const name of skillNames)
    check(Boolean(skills[name]) === offered.includes(name),
          `the server ${skills[name] ? 'offers' : 'does not offer'} ${name} (expected: ${offered.includes(name) ? 'offered' : 'not offered, WITHOUT_SKILLS'})`);
  for (const name of skillNames) {
    const disabled = await page.evaluate((id) => document.getElementById(id).disabled, name);
    check(disabled === !skills[name], `${name} button ${disabled ? 'disabled' : 'enabled'} (server: ${skills[name] ? 'available' : 'not available'})`);
    if (disabled) {
      const title = await page.evaluate((id) => document.getElementById(id).title, name);
      check(/not available/.test(title), `${name} button's tooltip gives the reason: "${title}"`);
    }
  }
  // Each skill the server must offer (Policy II): its button starts it from locomotion; the telemetry
  // shows the skill state, then locomotion again. Backflip first, then the rest.
  let lastBack = -Infinity;  // when the previous skill handed back to locomotion
  const heightsSet = {};     // the height each skill's request carried
  for (const name of offered) {
    const label = name[0].toUpperCase() + name.slice(1);
    await page.waitForFunction(() => window.inspector.last && window.inspector.last.state === 'locomotion', null, timeout);
    // Each skill keeps its own height: the slider, set to this skill, spans the skill's own range
    // from /api/state's skill_table; a height a quarter into it is the one the request carries.
    const entry = (await getState()).skill_table.find((e) => e.name === name);
    await page.selectOption('#height-skill', name);
    const slider = await page.evaluate(() => { const el = document.getElementById('jump-height'); return [+el.min, +el.max, +el.value]; });
    const [lo, hi] = entry.height_range;
    check(slider[0] === lo && slider[1] === hi && slider[2] >= lo && slider[2] <= hi,
          `${label}: the height slider spans its own range [${lo}, ${hi}] m (shows [${slider[0]}, ${slider[1]}], at ${slider[2]})`);
    const height = Math.round((lo + 0.25 * (hi - lo)) * 100) / 100;
    heightsSet[name] = height;
    await page.evaluate((h) => {
      const el = document.getElementById('jump-height');
      el.value = String(h);
      el.dispatchEvent(new Event('input'));
    }, height);
    const tStart = await page.evaluate(() => window.inspector.last.t);
    await page.click(`#${name}`);
    const carried = await waitFor(async () => { const s = await getState(); return Math.abs(s.command.jump_height - height) < 1e-9 && s; }, 10000);
    check(carried !== null, `${label}: the request carries its own height ${height} m (cmd[3] in /api/state)`);
    const inSkill = await page.waitForFunction(
      (t) => { const s = window.inspector.last; return s.t > t && s.state === 'skill' && s.t; }, tStart, { timeout: 10000 })
      .then((h) => h.jsonValue(), () => null);
    check(inSkill !== null, `${label}: the telemetry shows the skill state (at t ${fmt(inSkill)} s)`);
    const back = await page.waitForFunction(
      (t) => { const s = window.inspector.last; return s.t > t && s.state === 'locomotion' && s.t; }, inSkill ?? tStart, { timeout: 15000 })
      .then((h) => h.jsonValue(), () => null);
    check(back !== null, `${label}: then back to locomotion (at t ${fmt(back)} s)`);
    const fsm = await page.evaluate(() => document.body.dataset.fsmState);
    check(fsm === 'locomotion' || fsm === 'skill', `${label}: the page's FSM state shows it (${fsm})`);
    // The robot really left the ground: the true trunk-CoM height in the telemetry CSV rises during
    // the skill well above its height just before the button was pressed (in locomotion: not the
    // end of the previous skill's fall, which may lie within that half second).
    const rows = await telemetryRows();
    const since = Math.max(tStart - 0.5, lastBack);
    const before = rows.filter((r) => r.t <= tStart && r.t >= since).map((r) => r.h_true);
    lastBack = back ?? tStart + 5;
    const during = rows.filter((r) => r.t >= tStart && r.t <= (back ?? tStart + 5)).map((r) => r.h_true);
    const h0 = before.length ? Math.max(...before) : NaN, apex = during.length ? Math.max(...during) : NaN;
    check(apex > h0 + 0.05, `${label}: the true height rises from ${fmt(h0, 3)} m to ${fmt(apex, 3)} m`);
  }
  // Every skill kept the height set for it while the others were set.
  for (const name of offered) {
    await page.selectOption('#height-skill', name);
    const shown = await page.evaluate(() => +document.getElementById('jump-height').value);
    check(shown === heightsSet[name], `${name}: the slider still shows its own ${heightsSet[name]} m (${shown})`);
  }
  // A skill the server's policy lacks: its key says "not available" and nothing reaches the session.
  for (const missing of withoutSkills) {
    const key = { jump: 'j', backflip: 'b', sideflip: 'l' }[missing];
    const before = (await getState()).applied_request;
    await page.keyboard.press(key);
    const said = await page.waitForFunction((n) => window.inspector.errors.some((e) => e.startsWith(`${n}: not available`)), missing, { timeout: 5000 })
      .then(() => true, () => false);
    check(said, `key ${key.toUpperCase()} with no ${missing} skill says "not available"`);
    const r = await fetch(api('/api/jump'), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ type: missing }) });
    check(r.status === 409, `POST /api/jump ${missing} answers 409 (${r.status})`);
    const after = (await getState()).applied_request;
    check(after === before, `no request reached the session (applied_request ${before} -> ${after})`);
  }

  // ---- the record button: the page shows it recording; stopped after 1.5 s of sim time, it offers a
  // download link to an MP4 of that length; the status line counts the page's requests.
  const tRec = (await getState()).time;
  await page.click('#record');
  const recOn = await page.waitForFunction(() => document.body.dataset.recording === '1', null, { timeout: 5000 }).then(() => true, () => false);
  check(recOn, `record: the page shows it recording (${await page.textContent('#record')})`);
  await waitFor(async () => (await getState()).time > tRec + 1.5, 15000);
  await page.click('#record');
  const link = await page.waitForFunction(() => {
    const a = document.getElementById('recording-link');
    return document.body.dataset.recording === '0' && !a.hidden && a.href;
  }, null, { timeout: 15000 }).then((h) => h.jsonValue(), () => null);
  check(link !== null, `record again: stopped, with a download link (${link})`);
  if (link) {
    const mp4 = await page.evaluate(async (href) => {
      const r = await fetch(href);
      const b = new Uint8Array(await r.arrayBuffer());
      return { status: r.status, type: r.headers.get('content-type'), size: b.length, box: String.fromCharCode(...b.slice(4, 8)) };
    }, link);
    check(mp4.status === 200 && mp4.type === 'video/mp4' && mp4.box === 'ftyp' && mp4.size > 5000,
          `the link downloads an MP4 (${mp4.status}, ${mp4.type}, ${mp4.size} bytes, first box ${mp4.box})`);
    // It holds the sim time from the first frame rendered after the start to the last one before
    // the stop: most of the 1.5 s waited for, and at most what passed between the two clicks.
    const st = await getState();
    const last = st.recording.last;
    check(last && last.duration >= 1.2 && last.duration <= st.time - tRec + 0.1,
          `the recording lasts the sim time recorded (${last && fmt(last.duration)} s of ${fmt(st.time - tRec)} s between the clicks)`);
  }
  // ---- save the last 20 s: the server re-renders its buffer of recent states into an MP4 while the
  // sim runs on; the page shows the progress, then a link to an MP4 of 25 frames per buffered second.
  const saveBefore = await getState();
  await page.click('#save-last');
  const saving = await page.waitForFunction(() => document.body.dataset.saving === '1', null, { timeout: 10000 }).then(() => true, () => false);
  check(saving, `save the last 20 s: the page shows it saving (${await page.textContent('#save-last')})`);
  // The clip renders at a lower CPU priority, so a busy machine slows it down: wait for as long as
  // its frame count keeps rising, and call it stuck after 60 s without a new frame.
  const saved = await waitWhileAdvancing(page, () => {
    const a = document.getElementById('last-link');
    const m = /(\d+)\/\d+ frames/.exec(document.getElementById('save-last').textContent);
    return { done: document.body.dataset.saving === '0' && !a.hidden ? a.href : null, progress: m ? Number(m[1]) : -1 };
  }, 60000);
  const lastLink = saved.done;
  check(lastLink !== null, `save the last 20 s: done, with a download link (${lastLink}; ${saved.why})`);
  if (lastLink) {
    const mp4 = await page.evaluate(async (href) => {
      const r = await fetch(href);
      const b = new Uint8Array(await r.arrayBuffer());
      return { status: r.status, type: r.headers.get('content-type'), size: b.length, box: String.fromCharCode(...b.slice(4, 8)) };
    }, lastLink);
    check(mp4.status === 200 && mp4.type === 'video/mp4' && mp4.box === 'ftyp' && mp4.size > 5000,
          `the link downloads an MP4 (${mp4.status}, ${mp4.type}, ${mp4.size} bytes, first box ${mp4.box})`);
    const st = await getState();
    const clip = st.save_last.last;
    const want = Math.round(25 * Math.min(20, saveBefore.save_last.buffered));
    check(clip && clip.frames >= want - 1 && clip.frames <= 500,
          `the clip holds 25 frames per buffered second (${clip && clip.frames} frames, ${fmt(saveBefore.save_last.buffered, 1)} s buffered; rendered in ${clip && fmt(clip.render_seconds, 1)} s)`);
    check(st.time > saveBefore.time + 0.5, `the sim ran on while the clip was made (t ${fmt(saveBefore.time)} -> ${fmt(st.time)} s)`);
  }

  await timeTravel();

  // ---- the report tab: the newest report.md (serve --reports) as HTML, its table and its figure
  await page.click('#tab-report');
  const reportShown = await page.waitForFunction(() => document.body.dataset.report === 'shown', null, timeout).then(() => true, () => false);
  check(reportShown, `report tab: the report is shown (${await page.textContent('#report-meta')})`);
  const rep = await page.evaluate(() => {
    const r = document.getElementById('report');
    return {
      h1: (r.querySelector('h1') || {}).textContent, h2: [...r.querySelectorAll('h2')].map((h) => h.textContent),
      cols: r.querySelectorAll('table thead th').length, rows: r.querySelectorAll('table tbody tr').length,
      code: (r.querySelector('table tbody td code') || {}).textContent,
      img: (r.querySelector('img') || { getAttribute: () => null }).getAttribute('src'),
      plotsHidden: document.getElementById('plots-view').hidden,
    };
  });
  check(/Evaluation report/.test(rep.h1 || '') && rep.h2.includes('Figures'), `report tab: headings (${rep.h1}; ${rep.h2.join(', ')})`);
  check(rep.cols === 4 && rep.rows === 2 && rep.code === 'set:walk', `report tab: the pipe table is a table (${rep.cols} columns, ${rep.rows} rows, first estimator ${rep.code})`);
  check(rep.img === '/api/report/fig4-cross-transfer.png', `report tab: the figure comes from the report folder (${rep.img})`);
  const figureWidth = await page.waitForFunction(() => {
    const i = document.querySelector('#report img');
    return i && i.complete && i.naturalWidth;
  }, null, timeout).then((h) => h.jsonValue(), () => 0);
  check(figureWidth === 120, `report tab: the figure decodes (${figureWidth} px wide)`);
  check(rep.plotsHidden, 'report tab: the plots are hidden while it shows');
  await page.screenshot({ path: reportShot, fullPage: true }).then(() => console.log(`screenshot: ${reportShot}`), (e) => check(false, `screenshot: ${e}`));
  await page.click('#tab-plots');
  const n1 = await page.evaluate(() => window.inspector.samples);
  const backToPlots = await page.waitForFunction((n) => !document.getElementById('plots-view').hidden && document.getElementById('report-view').hidden &&
    window.inspector.samples > n + 10, n1, timeout).then(() => true, () => false);
  check(backToPlots, 'plots tab: the plots show again and samples keep arriving');

  await learnedPolicy();

  const posts = await page.evaluate(() => window.inspector.posts);
  const counted = await page.textContent('#status');
  check(posts.applied >= 4 && /requests: \d+ applied/.test(counted), `the status line counts requests (${counted.slice(counted.indexOf('this page'))})`);

  // ---- no page errors
  check(pageErrors.length === 0, `no page errors${pageErrors.length ? ': ' + pageErrors.join('; ') : ''}`);
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join('; ') : ''}`);
} catch (e) {
  check(false, String(e && e.stack ? e.stack : e));
} finally {
  if (page) await page.screenshot({ path: shot }).then(() => console.log(`screenshot: ${shot}`), (e) => check(false, `screenshot: ${e}`));
  if (context) await context.close().catch(() => {});
  if (ownProfile) rmSync(profile, { recursive: true, force: true });
}
console.log(failed ? `${failed} check(s) failed` : 'all page checks passed');
process.exit(failed ? 1 : 0);

// ---- the learned walking policy: the policy menu switches to rl-walk (a new episode; every skill
// button disabled, saying why), the estimator switch works as before, and with its own SET
// (set:rl-walk, trained on its rollouts) driving, a forward command of 0.6 m/s makes it walk; then
// back to the model-based controller with truth driving.
async function learnedPolicy() {
  const timeout = { timeout: 30000 };
  const s0 = await getState();
  check(s0.policies.includes('rl-walk'), `the server offers the learned policy (policies: ${s0.policies.join(', ')})`);
  await page.selectOption('#policy', 'rl-walk');
  const switched = await waitFor(async () => {
    const s = await getState();
    return s.policy === 'rl-walk' && s.episode > s0.episode && s;
  }, 10000);
  check(switched !== null, `the policy menu switches to rl-walk in a new episode (${s0.episode} -> ${switched && switched.episode})`);
  await page.selectOption('#estimator', 'kf');
  const kf = await waitFor(async () => { const s = await getState(); return s.driver === 'kf' && s.policy === 'rl-walk' && s; }, 10000);
  check(kf !== null, 'the estimator switch works under the learned policy (kf drives)');
  check(s0.estimators.includes('set:rl-walk'), `serve runs the learned policy's own SET (estimators: ${s0.estimators.join(', ')})`);
  await page.selectOption('#estimator', 'set:rl-walk');
  const set = await waitFor(async () => { const s = await getState(); return s.driver === 'set:rl-walk' && s; }, 10000);
  check(set !== null, 'set:rl-walk drives the learned policy');
  const buttons = await waitFor(async () => {
    const all = await page.evaluate(() => [...document.querySelectorAll('button.skill')].map((b) => [b.disabled, b.title]));
    return all.every(([d]) => d) && all;
  }, 5000);
  check(buttons !== null && /learned policy rl-walk/.test(buttons[0][1]), `every skill button is disabled: "${buttons && buttons[0][1]}"`);
  await page.waitForFunction(() => window.inspector.last && window.inspector.last.state === 'locomotion', null, timeout);
  await page.evaluate(() => document.activeElement && document.activeElement.blur());  // keys to the page, not the menu
  const before = await getState();
  for (let i = 0; i < 6; i++) await page.keyboard.press('w');
  const commanded = await waitFor(async () => { const s = await getState(); return Math.abs(s.command.vx - 0.6) < 1e-6 && s; }, 5000);
  check(commanded !== null, 'six presses of W command vx 0.6 m/s');
  const t0 = await page.evaluate(() => window.inspector.last.t);
  await page.waitForFunction((t) => window.inspector.last.t > t + 4, t0, timeout);
  const vx = await page.evaluate((t) => window.inspector.truthSince(1, t + 2), t0);
  const mean = vx.reduce((a, b) => a + b, 0) / Math.max(1, vx.length);
  const st = await getState();
  check(vx.length > 50 && mean > 0.3 && st.reset_triggers === before.reset_triggers && st.episode === before.episode &&
        st.driver === 'set:rl-walk',
        `the learned policy walks with SET driving (${st.driver}): true vx ${fmt(mean)} m/s over ${vx.length} ticks 2-4 s after the command, ${st.reset_triggers - before.reset_triggers} reset triggers`);
  await page.keyboard.press('0');
  await page.selectOption('#estimator', 'truth');
  await waitFor(async () => { const s = await getState(); return s.driver === 'truth' && s; }, 10000);
  await page.selectOption('#policy', 'model');
  const back = await waitFor(async () => { const s = await getState(); return s.policy === 'model' && s.driver === 'truth' && s.skills.backflip && s; }, 10000);
  check(back !== null, 'back to the model-based controller with truth driving: its skills return');
}

// ---- time travel: request a jump, pause (space), drag the timeline back to before the jump: the
// video shows the stored state there (PSNR >= 35 dB against a direct re-render), the plots' legends
// show the values GET /api/review gives; five presses of "." step five ticks; a fork with kf
// driving goes on live from the reviewed tick in exactly the recorded state.
async function timeTravel() {
  const timeout = { timeout: 30000 };
  await page.waitForFunction(() => window.inspector.last && window.inspector.last.state === 'locomotion', null, timeout);
  const tClick = await page.evaluate(() => window.inspector.last.t);
  await page.click('#jump');
  // The jump's time is the server's: the tick its request was applied, as the timeline marks it
  // (a click Playwright had to retry, or a slow POST on a loaded machine, lands later than tClick).
  const jumpMark = await page.waitForFunction((t) => window.inspector.timeline.markers.find((m) =>
    m.kinds.includes('skill') && m.text.startsWith('jump') && m.t >= t - 0.05) || null, tClick, timeout)
    .then((h) => h.jsonValue(), () => null);
  const markers = await page.evaluate(() => window.inspector.timeline.markers.map((m) => `${m.t.toFixed(2)} ${m.text}`).join('; '));
  check(jumpMark !== null, `the timeline marks the jump request (${jumpMark ? `at t ${fmt(jumpMark.t)} s, clicked at ${fmt(tClick)} s` :
    `none after the click at t ${fmt(tClick)} s; markers: ${markers}`})`);
  const tJump = jumpMark ? jumpMark.t : tClick;
  await page.waitForFunction((t) => window.inspector.last.t > t + 1.5, tJump, timeout);
  await page.keyboard.press(' ');
  const reviewing = await page.waitForFunction(() => document.body.dataset.reviewing === '1', null, { timeout: 10000 }).then(() => true, () => false);
  const s1 = await getState();
  check(reviewing && s1.paused && s1.review.active, `space pauses and enters the review (paused ${s1.paused}, review at t ${fmt(s1.review.t)} s)`);
  const kept = await page.waitForFunction((t) => window.inspector.timeline.markers.some((m) => m.kinds.includes('skill') && Math.abs(m.t - t) < 1e-9), tJump, timeout)
    .then(() => true, () => false);
  check(kept, `the paused timeline still marks the jump (t ${fmt(tJump)} s)`);

  const pictureBefore = await pictureOf('#video');
  const target = tJump - 0.5;
  const box = await page.locator('#timeline').boundingBox();
  const span = await page.evaluate(() => ({ from: window.inspector.timeline.from, to: window.inspector.timeline.to }));
  const xAt = (t) => box.x + ((t - span.from) / (span.to - span.from)) * box.width;
  await page.mouse.move(xAt(span.to) - 1, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(xAt(target + 1), box.y + box.height / 2, { steps: 4 });
  await page.mouse.move(xAt(target), box.y + box.height / 2, { steps: 2 });
  await page.mouse.up();
  const perPixel = (span.to - span.from) / box.width;
  const cursorT = await page.waitForFunction(([t, tol]) => {
    const r = window.inspector.review;
    return r && r.reviewing && Math.abs(r.cursor.t - t) <= tol && r.cursor.t;
  }, [target, perPixel + 0.02], timeout).then((h) => h.jsonValue(), () => null);
  check(cursorT !== null && cursorT < tJump, `dragging the timeline reviews t ${fmt(cursorT, 3)} s (wanted ${fmt(target, 3)} s, before the jump at ${fmt(tJump)} s)`);
  // The frame shown: the server rendered the stored state (its frame time is the cursor's), and
  // the page's picture equals a direct re-render of that tick.
  const direct = await pictureOf(null, `/api/review/frame.jpg?t=${cursorT}`);
  const shown = await waitFor(async () => {
    const st = await getState();
    if (st.video.frame_time !== cursorT) return null;
    const p = await pictureOf('#video');
    const db = psnr(p, direct);
    return db >= 35 ? { p, db } : null;
  }, 15000);
  check(shown !== null, `the video shows the reviewed tick: PSNR ${shown ? (Number.isFinite(shown.db) ? fmt(shown.db, 1) : 'inf') : '<35'} dB against a direct re-render`);
  check(shown !== null && psnr(shown.p, pictureBefore) < 35, 'the frame shown changed from the one before the drag');
  // Each plot's legend at the cursor: truth and every estimator, as GET /api/review says.
  const review = await (await fetch(api('/api/review'))).json();
  const keys = ['h', 'vx', 'vy', 'vz'];
  let worst = 0, compared = 0;
  for (let q = 0; q < 4; q++) {
    const legend = await page.evaluate((k) => window.inspector.legend(k), q);
    const want = { true: review.cursor.truth[keys[q]] };
    for (const [n, e] of Object.entries(review.cursor.estimates)) want[n] = e[keys[q]];
    for (const [n, v] of Object.entries(want)) {
      const d = Math.abs(Number(legend[n]) - v);
      worst = Math.max(worst, Number.isFinite(d) ? d : Infinity);
      compared += 1;
    }
  }
  check(worst <= 1.5e-4, `the plots' legends at the cursor equal GET /api/review (${compared} values, largest difference ${worst.toExponential(1)})`);
  for (let i = 0; i < 5; i++) await page.keyboard.press('.');
  const stepped = await page.waitForFunction((t) => {
    const r = window.inspector.review;
    return r && r.reviewing && Math.abs(r.cursor.t - (t + 0.1)) < 1e-6 && r.cursor.t;
  }, cursorT, { timeout: 10000 }).then((h) => h.jsonValue(), () => null);
  check(stepped !== null, `five presses of "." step five ticks (t ${fmt(cursorT, 3)} -> ${fmt(stepped, 3)} s)`);

  const at = await (await fetch(api('/api/review'))).json();
  const hasKf = (await getState()).estimators.includes('kf');
  check(hasKf, 'kf is loaded to fork with');
  await page.selectOption('#fork-estimator', 'kf');
  await page.click('#fork');
  const forked = await waitFor(async () => { const st = await getState(); return st.fork.finished && !st.fork.replaying && st; }, 60000);
  check(forked && forked.fork.identical && forked.fork.driver === 'kf' && forked.driver === 'kf',
        `fork with kf: replayed ${forked && fmt(forked.fork.until)} s at ${forked && fmt(forked.fork.replay_rate, 1)}x real time, state identical ${forked && forked.fork.identical}, driver ${forked && forked.driver}`);
  const going = await waitFor(async () => { const st = await getState(); return !st.paused && st.time > at.cursor.t + 0.5 && st; }, 15000);
  check(going !== null, `the forked run goes on live (t ${going && fmt(going.time)} s)`);
  const overlaid = await page.waitForFunction(() => window.inspector.ghostPoints > 10 && window.inspector.ghostPoints, null, timeout).then((h) => h.jsonValue(), () => 0);
  check(overlaid > 10, `the plots overlay the original run after the fork (${overlaid} of its ticks)`);
  const again = await (await fetch(api('/api/review'), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ t: at.cursor.t }) })).json();
  const same = again.cursor && again.cursor.t === at.cursor.t && JSON.stringify(again.cursor.truth) === JSON.stringify(at.cursor.truth) &&
    JSON.stringify(again.cursor.qpos) === JSON.stringify(at.cursor.qpos);
  check(same, `the fork's truth at the fork tick equals the original's bit for bit (h ${again.cursor && again.cursor.truth.h} vs ${at.cursor.truth.h})`);
  await page.waitForFunction(() => window.inspector.state.paused && window.inspector.state.review.active, null, timeout);
  await page.keyboard.press(' ');
  const live = await waitFor(async () => { const st = await getState(); return !st.paused && !st.review.active && st; }, 10000);
  check(live !== null, 'space again: live');
}

// A picture as {w, h, data} decoded in the page: the <img> of selector, or the JPEG at url.
async function pictureOf(selector, url) {
  return page.evaluate(async ([sel, src]) => {
    const img = sel ? document.querySelector(sel) : new Image();
    if (!sel) { img.src = src; await img.decode(); }
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return { w: c.width, h: c.height, data: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
  }, [selector, url]);
}

// Peak signal-to-noise ratio (dB) of two pictures' RGB; -Infinity for different sizes.
function psnr(a, b) {
  if (!a || !b || a.w !== b.w || a.h !== b.h) return -Infinity;
  let se = 0, n = 0;
  for (let i = 0; i < a.data.length; i += 4)
    for (let c = 0; c < 3; c++) { const d = a.data[i + c] - b.data[i + c]; se += d * d; n += 1; }
  return se === 0 ? Infinity : 10 * Math.log10((255 * 255) / (se / n));
}

// The session's telemetry (GET /api/telemetry.csv) as objects keyed by the header's names.
async function telemetryRows() {
  const text = await (await fetch(api('/api/telemetry.csv'))).text();
  const [head, ...lines] = text.trim().split('\n');
  const keys = head.split(',');
  return lines.map((l) => {
    const v = l.split(',');
    return Object.fromEntries(keys.map((k, i) => [k, k === 'state' || k === 'driver' ? v[i] : Number(v[i])]));
  });
}

// Polls fn (async) every 100 ms until it returns a truthy value (returned) or ms pass (null).
async function waitFor(fn, ms) {
  const until = Date.now() + ms;
  while (Date.now() < until) {
    const v = await fn().catch(() => null);
    if (v !== null && v !== false && v !== undefined) return v;
    await sleep(100);
  }
  return null;
}

// Polls probe (run in the page; returns { done, progress }) every 500 ms until done is set, while
// progress keeps rising: { done, why }, done null once progress has not risen for stallMs.
async function waitWhileAdvancing(page, probe, stallMs) {
  let best = -Infinity, since = Date.now();
  for (;;) {
    const p = await page.evaluate(probe).catch(() => ({ done: null, progress: best }));
    if (p.done) return { done: p.done, why: 'finished' };
    if (p.progress > best) { best = p.progress; since = Date.now(); }
    if (Date.now() - since > stallMs) return { done: null, why: `stuck at ${best} for ${stallMs / 1000} s` };
    await sleep(500);
  }
}
