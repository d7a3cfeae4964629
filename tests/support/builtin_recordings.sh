#!/usr/bin/env bash
# The ctest fixture builtin_recordings: each built-in scenario simulated once
# with its defaults (recording, truth and trajectory), for the tests that
# read them (testing::BuiltInRecording). usage: builtin_recordings.sh BODYSCHEMA DIR
set -euo pipefail
cli=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir"
for scenario in khepera-rotate khepera-random khepera-avoid khepera-follow khepera-turret \
                quadruped-walk; do
  "$cli" simulate "$scenario" -o "$dir/$scenario.csv" --truth "$dir/$scenario.truth.csv" \
    --trajectory "$dir/$scenario.traj"
done
