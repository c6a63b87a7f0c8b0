#!/usr/bin/env bash
# Browser end-to-end test of the dashboard (ctest Web.BrowserEndToEnd): starts `set-inspector serve`
# on a free loopback port, waits for /api/state to answer 200, runs tests/web/browser_check.mjs
# (playwright-core driving Debian's headless Chromium), then stops the server with SIGTERM.
#   tests/web/browser_e2e.sh BUILD/bin/set-inspector SOURCE_ROOT OUT_DIR
# Fails (never skips) when Chromium, node or node_modules is missing: scripts/setup.sh installs them.
# Leaves OUT_DIR/dashboard.png (the screenshot), OUT_DIR/report.png (the report tab) and
# OUT_DIR/server.log. Serves a small report (OUT_DIR/report-fixture: report.md as eval --suite paper
# writes it, with a figure made by ffmpeg) with --reports. Serves a project root without
# configs/skills/sideflip.json (OUT_DIR/root-without-sideflip: links to SOURCE_ROOT's files), so the
# page's checks of a skill the policy lacks run whichever flip configs ship. Cleans up on every exit.
set -uo pipefail

BIN="${1:?usage: browser_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
ROOT="${2:?usage: browser_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
OUT="${3:?usage: browser_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"

fail() { echo "browser_e2e: FAIL: $*" >&2; exit 1; }

[ -x "$BIN" ] || fail "no set-inspector binary at $BIN"
[ -x "$CHROMIUM" ] || fail "no Chromium at $CHROMIUM: install Debian's chromium (scripts/setup.sh does)"
command -v node >/dev/null 2>&1 || fail "node is not on PATH: install nodejs (scripts/setup.sh does)"
[ -f "$ROOT/node_modules/playwright-core/package.json" ] ||
  fail "$ROOT/node_modules/playwright-core is missing: run 'npm ci' in $ROOT (scripts/setup.sh does)"
[ -f "$ROOT/node_modules/uplot/dist/uPlot.iife.min.js" ] ||
  fail "$ROOT/node_modules/uplot is missing: run 'npm ci' in $ROOT (scripts/setup.sh does)"

mkdir -p "$OUT" || fail "cannot create $OUT"
command -v ffmpeg >/dev/null 2>&1 || fail "ffmpeg is not on PATH: install ffmpeg (scripts/setup.sh does)"
REPORT="$OUT/report-fixture"
rm -rf "$REPORT" && mkdir -p "$REPORT" || fail "cannot create $REPORT"
cat >"$REPORT/report.md" <<'MD'
# Evaluation report (browser test fixture)

N = 4 trials per cell, seed 1. RMSE: h in m, velocities in m/s.

## Table II: shadow RMSE

| task | estimator | h | vx |
| --- | --- | --- | --- |
| jump | `set:walk` | 0.0123 | 0.045 |
| jump | `mlp:walk` | 0.0234 | 0.067 |

## Figures

![fig4-cross-transfer.png](fig4-cross-transfer.png)
MD
ffmpeg -v error -y -f lavfi -i color=c=0x3182ce:s=120x80 -frames:v 1 "$REPORT/fig4-cross-transfer.png" ||
  fail "ffmpeg could not make the fixture's figure"
SERVE_ROOT="$OUT/root-without-sideflip"
rm -rf "$SERVE_ROOT" && mkdir -p "$SERVE_ROOT/configs/skills" || fail "cannot create $SERVE_ROOT"
for e in "$ROOT"/*; do [ "$(basename "$e")" = configs ] || ln -s "$e" "$SERVE_ROOT/" || fail "cannot link $e"; done
for e in "$ROOT"/configs/*; do [ "$(basename "$e")" = skills ] || ln -s "$e" "$SERVE_ROOT/configs/" || fail "cannot link $e"; done
for e in "$ROOT"/configs/skills/*; do
  [ "$(basename "$e")" = sideflip.json ] || ln -s "$e" "$SERVE_ROOT/configs/skills/" || fail "cannot link $e"
done
PROFILE="$(mktemp -d "${TMPDIR:-/tmp}/set-inspector-e2e.XXXXXX")" || fail "mktemp failed"
SERVER_PID=""
LOG="$OUT/server.log"

# Stops the server with SIGTERM (SIGKILL after 10 s), removes the browser profile. Runs on every exit.
stop_server() {
  [ -n "$SERVER_PID" ] || return 0
  local pid="$SERVER_PID" rc=0 i
  SERVER_PID=""
  kill -0 "$pid" 2>/dev/null || { wait "$pid" 2>/dev/null; return 1; }
  kill -TERM "$pid" 2>/dev/null
  for i in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "browser_e2e: FAIL: the server did not stop within 10 s of SIGTERM; killing it" >&2
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    return 1
  fi
  wait "$pid" 2>/dev/null || rc=$?
  [ "$rc" -eq 0 ] || { echo "browser_e2e: FAIL: the server exited with status $rc after SIGTERM" >&2; return 1; }
  grep -h "stopped in" "$LOG" | sed 's/^/browser_e2e: /'
  return 0
}
cleanup() {
  local rc=$?
  stop_server || rc=1
  rm -rf "$PROFILE"
  [ "$rc" -eq 0 ] && echo "browser_e2e: PASS" || echo "browser_e2e: FAILED (server log: $LOG)" >&2
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

free_port() {
  node -e 'const s = require("net").createServer(); s.listen(0, "127.0.0.1", () => { console.log(s.address().port); s.close(); });'
}

# A free port can be taken between the check and the bind: serve then refuses it, so try again.
PORT=""
for attempt in 1 2 3; do
  PORT="$(free_port)" || fail "could not find a free port"
  "$BIN" --root "$SERVE_ROOT" serve --port "$PORT" --reports "$REPORT" >"$LOG" 2>&1 &
  SERVER_PID=$!
  # Wait (≤ 60 s) for /api/state to answer 200 (it answers 503 until the first video frame exists).
  PORT="$PORT" PID="$SERVER_PID" node -e '
      const deadline = Date.now() + 60000;
      const alive = () => {  // a zombie (exited, not yet reaped) counts as gone
        try { return !/^\d+ \(.*\) Z/.test(require("fs").readFileSync(`/proc/${process.env.PID}/stat`, "utf8")); }
        catch { return false; }
      };
      (async () => {
        while (Date.now() < deadline && alive()) {
          try {
            const r = await fetch(`http://127.0.0.1:${process.env.PORT}/api/state`);
            if (r.status === 200) process.exit(0);
          } catch {}
          await new Promise((f) => setTimeout(f, 100));
        }
        process.exit(alive() ? 2 : 3);
      })();'
  rc=$?
  [ "$rc" -eq 0 ] && break
  if [ "$rc" -eq 3 ] && grep -q "already answers" "$LOG"; then
    wait "$SERVER_PID" 2>/dev/null
    SERVER_PID=""
    continue
  fi
  cat "$LOG" >&2
  fail "the server did not answer /api/state with 200 within 60 s (status $rc)"
done
[ -n "$SERVER_PID" ] || fail "no free port found in 3 tries"
sed 's/^/browser_e2e: /' "$LOG"

CHROMIUM="$CHROMIUM" USER_DATA_DIR="$PROFILE" WITHOUT_SKILLS=sideflip node "$ROOT/tests/web/browser_check.mjs" \
  "http://127.0.0.1:$PORT/" "$OUT/dashboard.png" "$OUT/report.png" || fail "page checks failed"
stop_server || fail "the server did not stop cleanly"
