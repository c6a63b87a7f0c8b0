// Time travel: the timeline under the video (the last 60 s of this episode with markers for skill
// requests, pushes, falls, estimator switches and skill reports), the review (pause, drag, step
// tick by tick: the video re-renders the stored state, the plots put a cursor at its time) and
// the fork from the reviewed tick. Talks to /api/timeline, /api/review and /api/fork.
'use strict';

(function timeline() {
  const canvas = document.getElementById('timeline');
  const label = document.getElementById('review-time');
  const forkButton = document.getElementById('fork');
  const forkEstimator = document.getElementById('fork-estimator');
  const forkStatus = document.getElementById('fork-status');
  const tl = (window.inspector.timeline = { from: null, to: null, markers: [], polls: 0 });
  const KIND_COLOR = { skill: '#38a169', push: '#dd6b20', estimator: '#805ad5', fall: '#e53e3e', report: '#3182ce' };
  // The reviewed tick's time is app.js's reviewT (null when live), set through setReviewCursor.

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth || 600, h = canvas.clientHeight || 34;
    canvas.width = w * dpr;
    canvas.height = h * dpr;
    const g = canvas.getContext('2d');
    g.scale(dpr, dpr);
    g.clearRect(0, 0, w, h);
    g.fillStyle = '#e2e8f0';
    g.fillRect(0, 8, w, h - 16);
    if (tl.from === null) return;
    const x = (t) => (tl.to > tl.from ? ((t - tl.from) / (tl.to - tl.from)) * (w - 2) + 1 : w - 1);
    for (const m of tl.markers) {
      g.fillStyle = KIND_COLOR[m.kinds[0]] || '#4a5568';
      g.fillRect(x(m.t) - 1.5, 4, 3, h - 8);
    }
    g.fillStyle = '#4a5568';
    g.font = '10px sans-serif';
    g.fillText(`${tl.from.toFixed(1)} s`, 2, h - 1);
    g.fillText(`${tl.to.toFixed(1)} s`, w - 40, h - 1);
    if (reviewT !== null) {
      g.fillStyle = '#1a202c';
      g.fillRect(x(reviewT) - 1, 0, 2, h);
    }
  }

  async function poll() {
    try {
      const r = await fetch('/api/timeline');
      if (r.ok) {
        const j = await r.json();
        tl.from = j.from;
        tl.to = j.to;
        tl.markers = j.markers;
        tl.episode = j.episode;
        tl.polls += 1;
        canvas.title = j.markers.map((m) => `${m.t.toFixed(2)} s: ${m.text}`).join('\n');
        draw();
      }
    } catch (e) { /* the state poll shows a lost connection */
    }
    setTimeout(poll, reviewT === null ? 1000 : 3000);
  }

  function show(j) {
    window.inspector.review = j;
    document.body.dataset.reviewing = j.reviewing ? '1' : '0';
    setReviewCursor(j.reviewing ? j.cursor.t : null);
    if (j.from !== null) {
      tl.from = j.from;
      tl.to = j.to;
    }
    label.textContent = j.reviewing ?
        `reviewing t ${j.cursor.t.toFixed(2)} s: ${j.cursor.state}${
            j.cursor.skill_phase ? ` (${j.cursor.skill_phase})` : ''}, ${j.cursor.driver} driving` :
        '';
    forkButton.disabled = !j.reviewing;
    draw();
  }

  // One review request in flight; while it runs, the wanted position waits (one request).
  let inFlight = false, queued = null;
  window.reviewAt = async (body) => {
    if (inFlight) {  // steps add up (five presses of "." are five ticks); a time replaces what waits
      const steps = queued && queued.t === undefined && body.t === undefined;
      queued = steps ? { step: (queued.step || 0) + (body.step || 0) } : body;
      return;
    }
    inFlight = true;
    const r = await post('/api/review', body);
    inFlight = false;
    if (r.ok) show(r.body);
    if (queued) {
      const next = queued;
      queued = null;
      window.reviewAt(next);
    }
  };
  window.reviewEnd = (end) => {
    if (tl[end] !== null) window.reviewAt({ t: tl[end] });
  };
  window.reviewLeft = () => show({ reviewing: false, from: tl.from, to: tl.to });

  // From GET /api/state: another client may have resumed, and a fork reports its replay.
  window.showReviewState = (s) => {
    if (s.review && !s.review.active && reviewT !== null) window.reviewLeft();
    const key = s.estimators.join(',');
    if (forkEstimator.dataset.key !== key) {
      forkEstimator.dataset.key = key;
      forkEstimator.innerHTML = '';
      for (const n of s.estimators) forkEstimator.add(new Option(n, n));
      forkEstimator.value = s.driver;
    }
    const f = s.fork || {};
    document.body.dataset.fork = f.replaying ? 'replaying' : f.finished ? 'finished' : 'none';
    window.inspector.fork = f;
    forkStatus.textContent = f.replaying ? `replaying… ${(100 * (f.progress || 0)).toFixed(0)} % (${
                                               (f.replayed || 0).toFixed(1)} of ${f.until.toFixed(1)} s)` :
        f.finished ? `forked at t ${f.until.toFixed(2)} s: replayed at ${f.replay_rate.toFixed(1)}x real time, ${
                         f.identical ? 'state identical to the original' :
                                       'STATE DIFFERS from the original'}; ${f.driver} drives` :
                     '';
  };

  forkButton.onclick = async () => {
    if (reviewT === null) return;
    const r = await post('/api/fork', { t: reviewT, estimator: forkEstimator.value });
    if (r.ok) window.reviewLeft();
  };
  document.getElementById('review-back').onclick = () => window.reviewAt({ step: -1 });
  document.getElementById('review-forward').onclick = () => window.reviewAt({ step: 1 });

  // Dragging on the timeline reviews the tick under the pointer.
  let dragging = false;
  const timeAt = (e) => {
    const r = canvas.getBoundingClientRect();
    const f = Math.min(1, Math.max(0, (e.clientX - r.left) / r.width));
    return tl.from + f * (tl.to - tl.from);
  };
  canvas.addEventListener('mousedown', async (e) => {
    if (tl.from === null) return;
    e.preventDefault();
    dragging = true;
    if (reviewT === null) await window.reviewAt({});  // pause first: the span stops moving
    window.reviewAt({ t: timeAt(e) });
  });
  window.addEventListener('mousemove', (e) => {
    if (dragging) window.reviewAt({ t: timeAt(e) });
  });
  window.addEventListener('mouseup', () => {
    dragging = false;
  });
  window.addEventListener('resize', draw);
  forkButton.disabled = true;
  poll();
})();
