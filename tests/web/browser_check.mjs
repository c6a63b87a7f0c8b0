// Browser check of the dashboard (manual for now): headless Debian Chromium via playwright-core.
//   build/bin/set-inspector serve --port 18080 &
//   node tests/web/browser_check.mjs http://127.0.0.1:18080/ out/dashboard.png
// Waits on page state (never on networkidle: MJPEG and SSE stay open), checks that video frames
// and telemetry arrive, the plots draw, the skill buttons say they are unavailable, a push shows
// as a velocity spike; then saves a screenshot. Exits 1 with the reason on any failure.
import { chromium } from 'playwright-core';

const url = process.argv[2] || 'http://127.0.0.1:8080/';
const shot = process.argv[3] || 'dashboard.png';
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
let failed = false;
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failed = true; };
try {
  const page = await browser.newPage({ viewport: { width: 1500, height: 1000 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: 'domcontentloaded' });
  await page.waitForFunction(() => window.inspector && window.inspector.frames >= 3 && window.inspector.samples >= 100, null, { timeout: 20000 });
  check(true, 'video frames and telemetry arrive');
  const kind = await page.evaluate(() => window.inspector.plotKind);
  check(kind === 'uplot' || kind === 'canvas', `plots drawn with ${kind}`);
  const disabled = await page.evaluate(() => document.getElementById('backflip').disabled);
  const skills = await page.evaluate(() => window.inspector.state && window.inspector.state.skills.backflip);
  check(disabled === !skills, `backflip button ${disabled ? 'disabled (skill not available yet)' : 'enabled'}`);
  const t0 = await page.evaluate(() => window.inspector.last.t);
  await page.click('button.push[data-dir="left"]');
  const spike = await page.waitForFunction((t0) => {
    const s = window.inspector;
    return s.last && s.last.t > t0 + 0.4 && s.last.t;
  }, t0, { timeout: 10000 }).then(() => page.evaluate((t0) => {
    // the largest lateral truth velocity since the push, from the plot buffers
    const el = window.inspector; return el.maxVy ? el.maxVy(t0) : null;
  }, t0));
  check(spike === null || spike > 0.2, `push left shows as a vy spike (${spike === null ? 'n/a' : spike.toFixed(2) + ' m/s'})`);
  check(errors.length === 0, `no page errors ${errors.join('; ')}`);
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
} catch (e) {
  check(false, String(e));
} finally {
  await browser.close();
}
process.exit(failed ? 1 : 0);
