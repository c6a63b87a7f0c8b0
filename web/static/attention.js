// The Attention tab: GET /api/attention about 4 times a second while the tab is shown, drawn as a
// heatmap on a <canvas>: one row per block, one column per context token (o_t, o'_t), colour =
// the weight the last o_t query gives that token (one head, or the mean over heads).
'use strict';

(function attentionTab() {
  const view = document.getElementById('attention-view');
  const canvas = document.getElementById('attention-canvas');
  const headSelect = document.getElementById('attention-head');
  const meta = document.getElementById('attention-meta');
  const state = (window.inspector.attention = { polls: 0, shown: null, error: null });

  // White (0) to dark blue (the largest weight shown).
  function colour(v) {
    const t = Math.max(0, Math.min(1, v));
    const c = (a, b) => Math.round(a + (b - a) * t);
    return `rgb(${c(255, 26)}, ${c(255, 54)}, ${c(255, 130)})`;
  }

  function fillHeads(heads) {
    if (headSelect.options.length === heads + 1) return;
    const keep = headSelect.value;
    headSelect.innerHTML = '<option value="mean">mean over heads</option>';
    for (let h = 0; h < heads; ++h) headSelect.add(new Option(`head ${h + 1}`, String(h)));
    headSelect.value = [...headSelect.options].some((o) => o.value === keep) ? keep : 'mean';
  }

  // rows[block][token] for the selected head (or the mean over heads).
  function rowsOf(j) {
    const head = headSelect.value;
    return j.weights.map((block) => {
      if (head !== 'mean') return block[Number(head)];
      return block[0].map((_, t) => block.reduce((s, w) => s + w[t], 0) / block.length);
    });
  }

  function draw(j) {
    const ctx = canvas.getContext('2d');
    const width = canvas.clientWidth || 600;
    const left = 64, top = 8, bottom = 40, cellH = 26;
    const height = top + j.blocks * cellH + bottom;
    const dpr = window.devicePixelRatio || 1;
    canvas.width = width * dpr;
    canvas.height = height * dpr;
    canvas.style.height = `${height}px`;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, width, height);
    const rows = rowsOf(j);
    const max = Math.max(1e-6, ...rows.flat());
    const cellW = (width - left - 8) / Math.max(1, j.tokens);
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'middle';
    rows.forEach((row, b) => {
      ctx.fillStyle = '#1d232b';
      ctx.textAlign = 'right';
      ctx.fillText(`block ${b + 1}`, left - 6, top + (b + 0.5) * cellH);
      row.forEach((w, t) => {
        ctx.fillStyle = colour(w / max);
        ctx.fillRect(left + t * cellW, top + b * cellH, Math.ceil(cellW), cellH - 1);
      });
    });
    // Token labels, thinned to what fits; the current step's o_t is the last column.
    ctx.fillStyle = '#6b7480';
    ctx.textAlign = 'center';
    const every = Math.max(1, Math.ceil(36 / cellW));
    j.labels.forEach((label, t) => {
      if ((j.tokens - 1 - t) % every === 0) ctx.fillText(label, left + (t + 0.5) * cellW, top + j.blocks * cellH + 12);
    });
    ctx.textAlign = 'left';
    ctx.fillText(`colour: weight / ${max.toFixed(3)} (the largest shown); query = ${j.labels[j.tokens - 1]} (now)`,
      left, top + j.blocks * cellH + 30);
  }

  async function poll() {
    const started = performance.now();
    if (!view.hidden) {
      try {
        const r = await fetch('/api/attention');
        const j = await r.json();
        state.polls += 1;
        if (!r.ok) {
          state.error = j.error || String(r.status);
          meta.textContent = `No attention: ${state.error}`;
          document.body.dataset.attention = 'missing';
        } else if (!j.available) {
          meta.textContent = `${j.estimator}: no estimator tick yet`;
          document.body.dataset.attention = 'waiting';
        } else {
          fillHeads(j.heads);
          draw(j);
          state.shown = { estimator: j.estimator, blocks: j.blocks, heads: j.heads, tokens: j.tokens, time: j.time };
          state.error = null;
          meta.textContent = `${j.estimator} · ${j.blocks} blocks × ${j.heads} heads · ${j.tokens} tokens · t = ${j.time.toFixed(2)} s`;
          document.body.dataset.attention = 'shown';
        }
      } catch (e) {
        state.error = String(e);
        meta.textContent = `No attention: ${e}`;
      }
    }
    setTimeout(poll, Math.max(0, 250 - (performance.now() - started)));  // ~4 a second
  }
  poll();
})();
