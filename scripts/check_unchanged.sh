#!/usr/bin/env bash
# Writes the outputs that a behaviour-preserving refactor must leave unchanged into OUT_DIR:
# eval --scenario trial logs for walk, jump, backflip, sideflip and reset (truth, set, mlp, kf;
# 4 trials, seed 7), the frames of `record --scenario showcase --estimator set`, and the paper
# suite's report at a small N. Compare two such folders with --compare A B.
#   bash scripts/check_unchanged.sh OUT_DIR [BIN [ROOT]]   (ROOT: the --root with configs/ and assets/)
#   bash scripts/check_unchanged.sh --compare OLD_DIR NEW_DIR
set -euo pipefail
if [ "${1:-}" = "--compare" ]; then
  old="$2" new="$3" status=0
  for s in walk jump backflip sideflip reset; do
    if cmp -s "$old/eval-$s.trials.jsonl" "$new/eval-$s.trials.jsonl"; then echo "eval $s: trials.jsonl identical"
    else echo "eval $s: trials.jsonl DIFFERS"; status=1; fi
  done
  ofr=$(ls "$old/frames" | wc -l) nfr=$(ls "$new/frames" | wc -l)
  echo "record showcase: $ofr frames before, $nfr after"
  [ "$ofr" = "$nfr" ] || status=1
  # Least PSNR over all frames (ffmpeg's psnr filter on the two MP4s).
  ffmpeg -hide_banner -nostats -i "$old/showcase.mp4" -i "$new/showcase.mp4" -lavfi psnr=stats_file="$new/psnr.log" \
    -f null - 2>/dev/null || status=1
  least=$(awk '{for(i=1;i<=NF;i++) if ($i ~ /^psnr_avg:/) {split($i,a,":"); v=(a[2]=="inf")?1000:a[2]; if (min==""||v<min) min=v}} END {print min}' "$new/psnr.log")
  echo "record showcase: least per-frame PSNR $least dB"
  awk -v v="$least" 'BEGIN {exit !(v >= 40)}' || status=1
  if diff <(grep -v -i 'wall' "$old/paper/report.md") <(grep -v -i 'wall' "$new/paper/report.md") >/dev/null; then
    echo "paper suite: report.md identical apart from wall-time lines"
  else echo "paper suite: report.md DIFFERS"; status=1; fi
  exit $status
fi
out="$1" bin="${2:-build/bin/set-inspector}" root="${3:-.}"
run() { "$bin" --root "$root" "$@"; }
mkdir -p "$out/frames"
for s in walk jump backflip sideflip reset; do
  run eval --scenario "$s" --estimators truth,set,mlp,kf --trials 4 --seed 7 --threads 2 --quiet \
    --json "$out/eval-$s.json" > "$out/eval-$s.txt"
done
run record --scenario showcase --estimator set --out "$out/showcase.mp4" > "$out/record.txt" 2>&1
ffmpeg -hide_banner -loglevel error -i "$out/showcase.mp4" "$out/frames/%05d.png"
run eval --suite paper --trials 2 --threads 2 --quiet --out "$out/paper" > "$out/paper.txt" 2>&1
