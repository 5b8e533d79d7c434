#!/usr/bin/env bash
# The acceptance round of docs/calibration.md: calibrates each rock with its rock file's defaults
# (w/d, auto batches, tolerances, budget: 10 min, Hawkesbury 25 min) on a store of its own (so
# the wall time is the rock's, not a reuse), then runs its fresh-specimen check
# (scripts/fresh_check.sh: at least 10 UCS and 80 tension tests on the rock's fresh seeds, more
# where a fresh mean's standard error is above 1 %), and prints one summary line per rock. Run it
# with nothing else on the cores: the budget is in minutes.
#   [ROCKCAL=path/to/rockcal] scripts/calibrate_thesis_rocks.sh [OUT] [ROCK...]
#   ROCK: a name in data/rocks/ (default: granite and the five thesis rocks)
# Table: scripts/calibration_table.py OUT/*/
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/round}
shift || true
rocks=("$@")
((${#rocks[@]})) || rocks=(granite coal sandstone transjurane_sandstone avro_granite hawkesbury_sandstone)
mkdir -p "$out"
for rock in "${rocks[@]}"; do
  dir="$out/$rock"
  mkdir -p "$dir"
  "${ROCKCAL:-./build/rockcal}" calibrate --rock "data/rocks/$rock.toml" --db "$dir/rockcal.db" \
    --out "$dir" --no-progress > "$dir/calibrate.log" 2>&1
  code=$?
  ROCKCAL="${ROCKCAL:-./build/rockcal}" scripts/fresh_check.sh "data/rocks/$rock.toml" "$dir" \
    > "$dir/fresh.log" 2>&1
  echo "$rock: exit $code -- $(tail -1 "$dir/calibrate.log"); fresh check: $(tail -1 "$dir/fresh.log")"
done
