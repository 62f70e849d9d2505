#!/usr/bin/env bash
# Line and branch coverage of the test suite (gcov through lcov), per library.
# Builds dogbox with --coverage in build-cov, runs the CTest suite (or the
# tests whose names match REGEX), and prints for each library (core, sim,
# geartooth, strength, shiftdrum, fea, cad_out, design, io, cli) the lines and
# branches the suite ran; the whole report is build-cov/coverage.info (for
# genhtml) and the table build-cov/coverage.txt.
#
#   scripts/coverage.sh [REGEX]
#
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
regex=${1:-.}
command -v lcov >/dev/null || { echo "coverage.sh: needs lcov (scripts/install-deps.sh)"; exit 2; }
jobs=${COVERAGE_JOBS:-2}

cmake -S . -B build-cov -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS="-O1 --coverage" -DCMAKE_CXX_FLAGS="-O1" \
  -DCMAKE_EXE_LINKER_FLAGS=--coverage -DCMAKE_SHARED_LINKER_FLAGS=--coverage >/dev/null
cmake --build build-cov -j "$jobs" >/dev/null
lcov -q --zerocounters -d build-cov
ctest --test-dir build-cov -j "$jobs" -R "$regex" --output-on-failure | tail -3 || true
lcov -q --rc lcov_branch_coverage=1 --capture -d build-cov -b "$root" --no-external \
  -o build-cov/coverage.info 2>/dev/null

{
  printf '| library | lines | line %% | branches | branch %% |\n|---|---|---|---|---|\n'
  for lib in core sim geartooth strength shiftdrum fea cad_out design io cli; do
    lcov -q --rc lcov_branch_coverage=1 --extract build-cov/coverage.info "$root/$lib/*" \
      -o build-cov/$lib.info 2>/dev/null || continue
    lcov --rc lcov_branch_coverage=1 --summary build-cov/$lib.info 2>&1 | awk -v lib=$lib '
      /lines\.*:/    { lp = $2; split($3, a, "("); lh = substr(a[2], 1); ln = $5 }
      /branches\.*:/ { bp = $2; bh = substr($3, 2); bn = $5 }
      END { printf "| %s | %s of %s | %s | %s of %s | %s |\n", lib, lh, ln, lp, bh, bn, bp }'
  done
} | tee build-cov/coverage.txt
echo "(suite: ctest -R '$regex'; $(cat /proc/loadavg))"
