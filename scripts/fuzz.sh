#!/usr/bin/env bash
# Runs every fuzz target of tests/fuzz with libFuzzer for MINUTES minutes each
# (default 10), one after another, and prints per target the executions, the
# coverage (libFuzzer's edges "cov" and features "ft"), the corpus size and
# whether anything was found. Limits: any input over 1 s (-timeout=1) or
# 256 MB (-rss_limit_mb, -malloc_limit_mb) counts as a crash, and so does any
# AddressSanitizer or UndefinedBehaviorSanitizer report.
#
#   scripts/fuzz.sh [MINUTES] [TARGET...]     (TARGET: car, set, track_csv, ...)
#   FUZZ_SECONDS=20 scripts/fuzz.sh            (a smoke run: 20 s per target)
#
# Needs clang and libclang-rt-14-dev (Debian 12); CI does not run it. The
# corpora grow in build-fuzz/corpus/TARGET (seeded from the shipped files and
# tests/fuzz/regress); a crash leaves its input in build-fuzz/crashes/TARGET:
# add it to tests/fuzz/regress/TARGET once fixed. The summary is also in
# build-fuzz/summary.txt.
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
minutes=${1:-10}
[ $# -gt 0 ] && shift
seconds=${FUZZ_SECONDS:-$((minutes * 60))}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(car set track_csv cone_map spectrum material cli_numbers)
for tool in clang; do
  command -v $tool >/dev/null || { echo "fuzz.sh: needs $tool (apt-get install clang libclang-rt-14-dev)"; exit 2; }
done

cmake -S tests/fuzz -B build-fuzz -DCMAKE_C_COMPILER=clang >/dev/null
cmake --build build-fuzz -j "${FUZZ_JOBS:-2}" >/dev/null

# the seeds of each target: the shipped files of its kind
seeds() {
  case $1 in
    car) echo data/cars ;;
    set) echo tests/fuzz/seed/set ;;
    track_csv) echo data/tracks data/tracks/generated data/tracks/amz_fssim/derived \
                    data/tracks/tumftm_racetrack_database/tracks ;;
    cone_map) echo data/tracks/amz_fssim ;;
    spectrum) echo tests/fuzz/seed/spectrum ;;
    material) echo data/materials ;;
    cli_numbers) echo tests/fuzz/seed/cli_numbers ;;
  esac
}
# the longest input: a car file's worth, tracks of a few hundred points
max_len() {
  case $1 in
    car|cone_map|track_csv) echo 16384 ;;
    *) echo 4096 ;;
  esac
}

export DOGBOX_DATA_DIR=$root/data
# a small quarantine, so that the 256 MB limit measures the input, not the
# allocator's memory of freed blocks
export ASAN_OPTIONS=quarantine_size_mb=16:detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
: > build-fuzz/summary.txt
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t crashes=build-fuzz/crashes/$t
  mkdir -p "$corpus" "$crashes"
  log=build-fuzz/$t.log
  echo "== fuzz_$t: $seconds s ($(cat /proc/loadavg))"
  set +e
  build-fuzz/fuzz_$t "$corpus" $(seeds $t) tests/fuzz/regress/$t \
    -max_total_time="$seconds" -timeout=1 -rss_limit_mb=256 -malloc_limit_mb=256 \
    -max_len="$(max_len $t)" -print_final_stats=1 -artifact_prefix="$crashes/" \
    -close_fd_mask=1 >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' || true)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' || true)
  found=$(ls "$crashes" | wc -l)
  line="fuzz_$t: exit $rc, ${execs:-?} executions, $cov, $ft, corpus $(ls "$corpus" | wc -l) inputs, $found crash/timeout/oom inputs"
  echo "$line" | tee -a build-fuzz/summary.txt
  grep -m3 -E 'ERROR|SUMMARY|Timeout|out-of-memory' "$log" || true
  # each new crash, timeout or out-of-memory input minimised (crash-X.min),
  # ready for tests/fuzz/regress/$t once the bug is fixed
  for a in "$crashes"/*; do
    [ -f "$a" ] || continue
    case $a in *.min) continue ;; esac
    [ -f "$a.min" ] && continue
    build-fuzz/fuzz_$t "$a" -minimize_crash=1 -max_total_time=60 -timeout=1 \
      -rss_limit_mb=256 -malloc_limit_mb=256 -exact_artifact_path="$a.min" \
      >"$a.minimise.log" 2>&1 || true
    [ -f "$a.min" ] || cp "$a" "$a.min"
    echo "  minimised: $a.min ($(stat -c %s "$a.min") bytes)" | tee -a build-fuzz/summary.txt
  done
done
