#!/usr/bin/env bash
# Calibrates the five shipped thesis rocks with their rock files' defaults (w/d, auto batches, 2 %
# tolerance, 10 min budget, Hawkesbury 25 min), then runs each result's fresh-specimen check
# (scripts/fresh_check.sh: 10 UCS and 30 tension tests on seeds from 500001), and prints one
# summary line per rock. Every calibration run goes to the store, so a rerun reuses what is there
# (pass a fresh --db to measure run times).
#   [ROCKCAL=path/to/rockcal] scripts/calibrate_thesis_rocks.sh [DB] [OUT]
set -uo pipefail
cd "$(dirname "$0")/.."
db=${1:-rockcal.db}
out=${2:-out/calibrate}
for rock in avro_granite sandstone transjurane_sandstone coal hawkesbury_sandstone; do
  "${ROCKCAL:-./build/rockcal}" calibrate --rock "data/rocks/$rock.toml" --db "$db" --out "$out/$rock" \
    --no-progress > "$out.$rock.log" 2>&1
  code=$?
  ROCKCAL="${ROCKCAL:-./build/rockcal}" scripts/fresh_check.sh "data/rocks/$rock.toml" "$out/$rock" \
    > "$out.$rock.fresh.log" 2>&1
  echo "$rock: exit $code -- $(tail -1 "$out.$rock.log"); fresh check: $(tail -1 "$out.$rock.fresh.log")"
done
