#!/usr/bin/env bash
# Issue 18's verification measure: one calibration batch of Avro granite (w/d 45; 2 UCS and 6
# direct-tension tests on seeds 1-6, on the 2-core worker pool, each run on one thread) with two
# binaries, alternating which goes first, each on a fresh store (so nothing is reused). The
# binary under test gets first_seed = 1 and tension_per_ucs = 3, so it runs the batch an older
# binary (before those keys, e.g. 2fe4c7e) runs by default. Prints each side's wall time, per-test
# wall times from its store and whether both ran the same steps. Run with nothing else on the
# cores.
#   bench/avro_batch.sh OTHER_BINARY [ROUNDS=1] [THIS_BINARY=build/rockcal]
set -euo pipefail
cd "$(dirname "$0")/.."
other=$(realpath "$1"); rounds=${2:-1}; this=$(realpath "${3:-build/rockcal}")
work=$(mktemp -d)
sed 's/^\[calibration\]/[calibration]\nfirst_seed = 1\ntension_per_ucs = 3/' data/rocks/avro_granite.toml \
  > "$work/avro_this.toml"
run() {  # side binary rock round
  local db="$work/$1_$4.db" t0 t1
  t0=$(date +%s.%N)
  "$2" calibrate --rock "$3" --budget-runs 8 --db "$db" --out "$work/out_$1_$4" --no-progress \
    > "$work/$1_$4.log" 2>&1 || true
  t1=$(date +%s.%N)
  local per
  per=$(sqlite3 "$db" "select kind, seed, steps, printf('%.1f', wall_seconds) from runs order by kind, seed" 2>/dev/null | tr '\n' ' ' || true)
  echo "$1 round $4: $(echo "$t1 - $t0" | bc) s; runs (kind|seed|steps|wall): $per"
  sqlite3 "$db" "select kind, seed, steps from runs order by kind, seed" > "$work/steps_$1_$4" 2>/dev/null || true
}
for r in $(seq 1 "$rounds"); do
  if (( r % 2 )); then
    run other "$other" data/rocks/avro_granite.toml "$r"; run this "$this" "$work/avro_this.toml" "$r"
  else
    run this "$this" "$work/avro_this.toml" "$r"; run other "$other" data/rocks/avro_granite.toml "$r"
  fi
  if cmp -s "$work/steps_other_$r" "$work/steps_this_$r"; then echo "round $r: the same steps in every run"
  else echo "round $r: the steps differ (not the same batch):"; diff "$work/steps_other_$r" "$work/steps_this_$r" || true; fi
done
echo "logs and stores: $work"
