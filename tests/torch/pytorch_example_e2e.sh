#!/usr/bin/env bash
# The PyTorch example end to end (ctest Torch.PyTorchExampleEndToEnd): `set-inspector collect`
# writes a small walk dataset, examples/pytorch/train_gru.py trains a GRU on it in PyTorch and
# exports it with its contract, and `set-inspector eval --scenario walk` runs it beside SET and the
# MLP, in shadow and driving, then in the paper suite's Table II. Passes when every score of the
# exported estimator is finite, its shadow error is below the `none` estimator's in every target,
# and the paper report has its row.
#   tests/torch/pytorch_example_e2e.sh BUILD/bin/set-inspector SOURCE_ROOT OUT_DIR
# Fails (never skips) when Debian's python3-torch is missing: scripts/setup.sh installs it.
set -euo pipefail
BIN="${1:?usage: pytorch_example_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
ROOT="${2:?usage: pytorch_example_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
OUT="${3:?usage: pytorch_example_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
PYTHON=/usr/bin/python3
"$PYTHON" -c 'import torch, numpy' || { echo "pytorch_example_e2e: FAIL: $PYTHON has no torch (python3-torch)" >&2; exit 1; }
rm -rf "$OUT" && mkdir -p "$OUT"
"$BIN" --root "$ROOT" collect --task walk --episodes 6 --seed 1 --out "$OUT/data" --quiet
"$PYTHON" "$ROOT/examples/pytorch/train_gru.py" "$OUT/data" "$OUT/gru.pt" --steps 400 --seed 1
"$BIN" --root "$ROOT" eval --scenario walk --estimators "truth,none,set,torch:$OUT/gru.pt" --trials 2 --seed 5 \
  --threads 2 --quiet --json "$OUT/results.json"
"$PYTHON" - "$OUT/results.json" "torch:$OUT/gru.pt" <<'PY'
import json, math, sys
results, name = json.load(open(sys.argv[1])), sys.argv[2]
runs = {run["estimator"]: run for run in results["runs"]}
shadow = runs["truth"]["shadow_rmse"]
for target in ("h", "vx", "vy", "vz"):
    mine, none = shadow[name][target], shadow["none"][target]
    assert math.isfinite(mine), f"{name} {target}: {mine}"
    assert mine < none, f"{name} {target}: shadow RMSE {mine:.4f} is not below none's {none:.4f}"
    print(f"{target}: {name} {mine:.4f} < none {none:.4f}")
driving = runs[name]
assert all(math.isfinite(v) for v in driving["rmse"].values()), driving["rmse"]
print("the exported estimator drove", driving["trials"], "trials; in-loop RMSE", driving["rmse"])
PY
# The same module in the paper suite: a row of its own in Table II's shadow scores.
"$BIN" --root "$ROOT" eval --suite paper --tables II --trials 1 --seed 5 --threads 2 --quiet \
  --estimators "torch:$OUT/gru.pt" --out "$OUT/paper"
grep -q "| jump | torch:$OUT/gru.pt | shadow | 1 |" "$OUT/paper/report.md" ||
  { echo "pytorch_example_e2e: FAIL: report.md has no Table II row of torch:$OUT/gru.pt" >&2; exit 1; }
echo "pytorch_example_e2e: PASS"
