#!/usr/bin/env bash
# Outputs that must stay byte-identical across refactors: simulate
# recordings, truth and trajectory files, estimate positions, history and
# summary (both backends, a dead channel, stdout), and the experiment's
# errors.csv, over several scenarios and seeds. Compares their SHA-256 sums
# with golden.sha256 (captured from the code before the layout change; the
# waving arm's truth gained its body column, its sensors sitting on two
# links, when truths named bodies; the summaries gained their "sample
# period" line, and nothing else, when the time column's steps were checked;
# the robust method, the direct backend and the state files were added with
# sums from the code before the estimator became stages; the state files
# changed once more, and only they, when version 5 added two options, and
# again when version 6 added the similarity sums' rest levels: the version,
# and the three new groups' lengths, 0 for these methods; and when version 7
# added the candidate pairs: the version, nearest_pairs 0 and the group's
# length 0; and when version 8 added the activity's window: the version and
# activity_window 0: these methods keep no activity; and when version 9 added
# the parts' correlation statistics: the version and the new group, which
# every method keeps; and when version 10 added the part signals' sums: the
# version and the two new groups, which every method keeps up to 128 sensors;
# and when version 11 left out the arrays a method never writes: the version,
# and the robust method's two eq. (7) averages, n^2 zeros each).
#
# usage: outputs_unchanged.sh BODYSCHEMA_BINARY WORK_DIR [--write]
set -euo pipefail
bin=$1
work=$2
golden="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/golden.sha256"
rm -rf "$work"
mkdir -p "$work"
cd "$work"

for scenario in khepera-rotate khepera-random khepera-avoid khepera-follow quadruped-walk; do
  preset=khepera
  [[ $scenario == quadruped-walk ]] && preset=quadruped
  for seed in 1 7; do
    tag=$scenario-$seed
    "$bin" simulate "$scenario" --steps 1500 --seed "$seed" -o "$tag.rec.csv" \
      --truth "$tag.truth.csv" --trajectory "$tag.traj.csv" 2>/dev/null
    "$bin" estimate "$tag.rec.csv" --preset "$preset" --truth "$tag.truth.csv" \
      -o "$tag.pos.csv" --history "$tag.hist.csv" --history-every 10 > "$tag.summary.txt"
  done
done
# the slow reference backend, positions on stdout, a dead channel
"$bin" estimate khepera-random-1.rec.csv --backend reference --truth khepera-random-1.truth.csv \
  > reference.summary.txt
"$bin" estimate quadruped-walk-7.rec.csv --preset quadruped --backend reference -o - \
  > reference.stdout.csv 2>/dev/null
awk -F, 'BEGIN { OFS = "," } NR > 1 { $4 = "0.5" } { print }' khepera-avoid-1.rec.csv > dead.rec.csv
"$bin" estimate dead.rec.csv --truth khepera-avoid-1.truth.csv --dim 2 --window 40 --max-lag 60 \
  --rate 0.01 -o dead.pos.csv > dead.summary.txt 2>dead.warnings.txt
# the robust method with its state file, both methods on the direct
# backend, and lags measured as turns
for tag in khepera-follow-1 quadruped-walk-7; do
  preset=khepera
  [[ $tag == quadruped-* ]] && preset=quadruped
  "$bin" estimate "$tag.rec.csv" --preset "$preset" --method robust --truth "$tag.truth.csv" \
    -o "$tag.robust.pos.csv" --save-state "$tag.robust.state" > "$tag.robust.summary.txt"
done
"$bin" estimate khepera-rotate-7.rec.csv --backend direct --save-state khepera-rotate-7.paper.state \
  -o khepera-rotate-7.direct.pos.csv > /dev/null
"$bin" estimate khepera-rotate-7.rec.csv --backend direct --method robust \
  -o khepera-rotate-7.robust-direct.pos.csv > /dev/null
"$bin" simulate khepera-rotate --steps 1500 --seed 4 --odometry -o turns.rec.csv 2>/dev/null
"$bin" estimate turns.rec.csv --method robust --ego-turn-rate turn_rate --save-state turns.state \
  -o turns.pos.csv > /dev/null
# the user examples
for example in tumbling-cube waving-arm khepera-kiks-rotate; do
  "$bin" simulate "$(dirname "$golden")/../../models/examples/$example.json" --steps 600 \
    -o "example-$example.csv" --truth "example-$example.truth.csv" 2>/dev/null
done
# the experiment
"$bin" experiment all --runs 2 --jobs 2 --steps 700 --seed 3 --method paper --out experiment >/dev/null
cp experiment/errors.csv experiment.errors.csv
rm -rf experiment
# a length that is no multiple of the error rows' spacing (the last row is extra)
"$bin" experiment khepera --runs 1 --jobs 1 --steps 555 --seed 5 --method paper --out experiment >/dev/null
cp experiment/errors.csv experiment-555.errors.csv
rm -rf experiment

sha256sum -- *.csv *.txt *.state | LC_ALL=C sort -k2 > actual.sha256
if [[ ${3:-} == --write ]]; then
  cp actual.sha256 "$golden"
  echo "wrote $golden"
  exit 0
fi
if ! diff -u "$golden" actual.sha256; then
  echo "outputs changed (lines with - are the golden ones; files kept in $work)" >&2
  exit 1
fi
echo "all $(wc -l < actual.sha256) outputs byte-identical"
