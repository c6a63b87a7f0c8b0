#!/usr/bin/env bash
# Re-makes the shipped estimator weights in assets/weights/ (docs/estimators.md, "Shipped weights")
# with the exact collect and train commands behind them. Datasets go to datasets/.
#
#   bash scripts/make_weights.sh              # everything, in order (hours on two cores)
#   DRY_RUN=1 bash scripts/make_weights.sh    # print the commands only
#   SET_INSPECTOR=/path/to/set-inspector bash scripts/make_weights.sh
#
# Needs a built binary (bash scripts/run.sh or scripts/setup.sh builds build/bin/set-inspector).
# Every model: seed 1, split seed 1 (80/10/10 by episode); the weights are the same for any thread
# count. Times below are rough, per command, for one training at 1 thread on a shared 2-core machine.
# A dataset directory that already exists is kept (collect refuses to overwrite without --force);
# delete datasets/ to collect everything again.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
B="${SET_INSPECTOR:-build/bin/set-inspector}"
if [ -z "${DRY_RUN:-}" ] && [ ! -x "$B" ]; then
  echo "make_weights: $B not found; build first (bash scripts/test.sh or scripts/setup.sh), or set SET_INSPECTOR" >&2
  exit 1
fi
[ -n "${DRY_RUN:-}" ] || mkdir -p datasets assets/weights

run() {
  echo "+ $B $*" >&2
  [ -n "${DRY_RUN:-}" ] || "$B" "$@"
}

# collect ... --out DIR, skipped when DIR already holds a finished dataset.
collect() {
  local out="" prev=""
  for a in "$@"; do
    [ "$prev" = "--out" ] && out="$a"
    prev="$a"
  done
  if [ -n "$out" ] && [ -d "$out" ] && [ -z "${DRY_RUN:-}" ]; then
    echo "make_weights: $out exists, kept" >&2
    return 0
  fi
  run collect "$@"
}

# --- The truth-driven datasets (the paper's stage-2 data) -----------------------------------------
# The s1 and s2 datasets behind the shipped weights were collected walking from the first tick
# (--start locomotion); the s3 rounds stand up first (configs/collect.json's default). The s1
# datasets keep the IMU extension (--imu): tune --estimator kf scores the filter on them.
collect --task walk     --episodes 150 --seconds 20 --seed 1 --start locomotion --imu --out datasets/walk-s1      # ~1-2 min
collect --task jump     --episodes 100 --seconds 20 --seed 1 --start locomotion --imu --out datasets/jump-s1      # ~1 min
collect --task backflip --episodes 100 --seconds 20 --seed 1 --start locomotion --imu --out datasets/backflip-s1  # ~1 min
collect --task sideflip --episodes 100 --seconds 20 --seed 1 --start locomotion --imu --out datasets/sideflip-s1  # ~1 min

# --- Per task: set-<task>.safetensors and mlp-<task>.safetensors ----------------------------------
# Round 0 SET on the truth-driven data, a DAgger round driven by it (s2), round 1 SET, a second
# DAgger round driven by that (s3, episodes that stand up first), then the shipped SET and MLP on
# all three datasets.
for t in walk jump backflip sideflip; do
  n=40; [ $t = walk ] && n=150
  run train --model set --data datasets/$t-s1 --out assets/weights/set-$t.safetensors --steps 1500          # round 0, ~5-6 min
  collect --task $t --driver set:$t --episodes $n --seconds 20 --seed 2 --start locomotion --out datasets/$t-setdriven-s2      # ~0.5-3.5 min
  run train --model set --data datasets/$t-s1,datasets/$t-setdriven-s2 --out assets/weights/set-$t.safetensors --steps 3500  # round 1, ~12 min
  collect --task $t --driver set:$t --episodes $n --seconds 20 --seed 3 --out datasets/$t-setdriven-s3      # stands up first, ~1-3.5 min
  D=datasets/$t-s1,datasets/$t-setdriven-s2,datasets/$t-setdriven-s3
  run train --model set --data $D --out assets/weights/set-$t.safetensors --steps 3500                      # shipped set-$t, ~13-15 min
  run train --model mlp --data $D --out assets/weights/mlp-$t.safetensors --steps 8000                      # shipped mlp-$t, ~6-7 min
done

# --- set-all.safetensors and mlp-all.safetensors (every task; the default `set` and `mlp`) --------
# 3000 truth-driven episodes, task i mod 4 (750 of each task), and 200 walking episodes with
# knockdown shoves (probability 0.5 per walk segment), kept up to the reset policy's trigger
# (falling, tilted trunks: without them the reset policy fires on a shoved trunk that is still
# up). SET on o tokens alone (no fed-back o'), both models with the Huber loss at delta 0.1
# (configs/training/set-all.json, mlp-all.json) for the same 16000 steps on the same data
# (docs/results/set-all/).
collect --task all --episodes 3000 --seconds 20 --seed 21 --start locomotion --out datasets/all-s21                 # ~20 min, 655 MB
collect --task walk --episodes 200 --seconds 20 --seed 23 --start locomotion --knockdowns 0.5 --keep-falls \
   --out datasets/reset-s23                                                                                 # ~1.5 min, 16 MB
run train --model set --config configs/training/set-all.json --data datasets/all-s21,datasets/reset-s23 \
   --out assets/weights/set-all.safetensors --steps 16000 --threads 1                                       # ~15 min
run train --model mlp --config configs/training/mlp-all.json --data datasets/all-s21,datasets/reset-s23 \
   --out assets/weights/mlp-all.safetensors --steps 16000 --threads 1                                       # ~17 min

# --- set-tf-all, set-tf-walk, set-tf-jump: the paper-faithful, purely teacher-forced SETs ----------
# (truth-driven data only, as in the paper)
ALL=datasets/walk-s1,datasets/jump-s1,datasets/backflip-s1,datasets/sideflip-s1
run train --model set-tf --data $ALL --out assets/weights/set-tf-all.safetensors --steps 4000               # ~14 min
run train --model set-tf --data datasets/walk-s1 --out assets/weights/set-tf-walk.safetensors --steps 2500  # ~9 min
run train --model set-tf --data datasets/jump-s1 --out assets/weights/set-tf-jump.safetensors --steps 2500  # ~9 min

# --- The ablations (the paper's Table I) and the leak check ---------------------------------------
# set-walk-1e4.safetensors: SET on a tenth of the walk data (= the first 15 episodes of walk-s1)
collect --task walk --episodes 15 --seconds 20 --seed 1 --start locomotion --out datasets/walk-tenth-s1                        # ~10 s
run train --model set --data datasets/walk-tenth-s1 --out assets/weights/set-walk-1e4.safetensors --steps 2500   # ~9 min
# set-walk-h1.safetensors: context H = 1 (config shipped beside the weights)
run train --model set --config assets/weights/set-walk-h1.config.json --data datasets/walk-s1 \
   --out assets/weights/set-walk-h1.safetensors --steps 1500                                                # H = 1, ~20 s
# set-jump-nocmd.safetensors: set-jump's data and recipe without o's cmd inputs
run train --model set --config assets/weights/set-jump-nocmd.config.json \
   --data datasets/jump-s1,datasets/jump-setdriven-s2,datasets/jump-setdriven-s3 \
   --out assets/weights/set-jump-nocmd.safetensors --steps 3500                                             # ~13-15 min

# --- set-rl-walk, mlp-rl-walk: the estimators of the learned walking policy, on its own rollouts ---
# (docs/learned-policy.md). Made with the shipped policy-rl-walk.safetensors (the datasets' meta.json
# names the policy file): one truth-driven collection, then two rounds driven by each estimator;
# both models train their config's 6000 steps in the DAgger rounds.
collect --task walk --episodes 120 --seed 21 --policy rl-walk --out datasets/rlwalk-s1                              # ~0.5 min
run train --model set --data datasets/rlwalk-s1 --out assets/weights/set-rl-walk.safetensors --steps 3000 --threads 1  # ~5 min
run train --model mlp --data datasets/rlwalk-s1 --out assets/weights/mlp-rl-walk.safetensors --threads 1             # ~5 min
collect --task walk --episodes 120 --seed 22 --policy rl-walk --driver set:rl-walk --out datasets/rlwalk-setdriven-s2 --threads 1
collect --task walk --episodes 120 --seed 23 --policy rl-walk --driver mlp:rl-walk --out datasets/rlwalk-mlpdriven-s3 --threads 1
run train --model set --data datasets/rlwalk-s1,datasets/rlwalk-setdriven-s2 \
   --out assets/weights/set-rl-walk.safetensors --threads 1                                                  # ~7 min
run train --model mlp --data datasets/rlwalk-s1,datasets/rlwalk-mlpdriven-s3 \
   --out assets/weights/mlp-rl-walk.safetensors --threads 1                                                  # ~7 min
collect --task walk --episodes 120 --seed 24 --policy rl-walk --driver set:rl-walk --out datasets/rlwalk-setdriven-s4 --threads 1
collect --task walk --episodes 120 --seed 25 --policy rl-walk --driver mlp:rl-walk --out datasets/rlwalk-mlpdriven-s5 --threads 1
run train --model set --data datasets/rlwalk-s1,datasets/rlwalk-setdriven-s2,datasets/rlwalk-setdriven-s4 \
   --out assets/weights/set-rl-walk.safetensors --threads 1                                                  # shipped, ~8 min
run train --model mlp --data datasets/rlwalk-s1,datasets/rlwalk-mlpdriven-s3,datasets/rlwalk-mlpdriven-s5 \
   --out assets/weights/mlp-rl-walk.safetensors --threads 1                                                  # shipped, ~8 min

echo "make_weights: done; assets/weights/ holds the new weights (git diff --stat assets/weights)" >&2
