#!/usr/bin/env bash
# Interleaved A/B of the elastic-stage kernel benchmark (bench/flat_joint_benchmark.cpp,
# BM_UcsElasticSteps, one thread) between two solver_benchmarks binaries, e.g. one built in a
# `git worktree` of an earlier commit with this benchmark source copied in. Prints each side's
# best and median particle-steps/s (M/s) and every round: on a shared machine the best of several
# rounds is the steadier figure, and only a difference beyond both sides' spread means anything.
# Usage: scripts/kernel_ab.sh ROUNDS BENCHMARK_A BENCHMARK_B
set -euo pipefail
rounds=$1; a=$2; b=$3
for ((r = 0; r < rounds; ++r)); do
  for x in "$a" "$b"; do
    echo "$x $("$x" --benchmark_filter='UcsElastic.*/1/' 2>&1 |
      grep -o 'particle_steps_per_s=[0-9.]*' | cut -d= -f2)"
  done
done | python3 -c '
import statistics, sys
d = {}
for line in sys.stdin:
    k, v = line.split()
    d.setdefault(k, []).append(float(v))
for k, v in d.items():
    print(f"{k}: best {max(v):.2f} median {statistics.median(v):.2f}  rounds " + " ".join(f"{x:.1f}" for x in v))
'
