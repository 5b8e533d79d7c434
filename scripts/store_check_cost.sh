#!/usr/bin/env bash
# The cost of the run store's integrity check at open (PRAGMA quick_check, docs/store.md): builds
# a store of N runs (default 10 000) by copying the runs of a small real sweep under new keys, so
# each run has its real results and curve, then times `rockcal` opening it (`fit --study none`:
# nothing runs: open + quick_check + exit) against opening an empty store, best of 5 each, and
# the bare quick_check through Python's sqlite3.
# Usage: scripts/store_check_cost.sh [N] [WORKDIR]
set -euo pipefail
n=${1:-10000}; work=${2:-$(mktemp -d)}
rockcal=${ROCKCAL:-$(cd "$(dirname "$0")/.." && pwd)/build/rockcal}
mkdir -p "$work" && cd "$work"
rm -f seed.db* big.db* empty.db*
"$rockcal" sweep elements --wd 6 --realisations 2 --jobs 2 --no-progress --db seed.db --out o >/dev/null
python3 - "$n" <<'PY'
import sqlite3, sys
n = int(sys.argv[1])
src = sqlite3.connect("seed.db")
runs = src.execute("select key, kind, inputs, seed, code_version, host, status, wall_seconds, steps, created_at, message from runs").fetchall()
results = src.execute("select run_key, name, value from results").fetchall()
curves = src.execute("select run_key, name, columns, data from curves").fetchall()
app, ver = src.execute("pragma application_id").fetchone()[0], src.execute("pragma user_version").fetchone()[0]
schema = [r[0] for r in src.execute("select sql from sqlite_master where sql is not null")]
dst = sqlite3.connect("big.db")
for s in schema: dst.execute(s)
dst.execute(f"pragma application_id={app}"); dst.execute(f"pragma user_version={ver}")
for i in range(n):
    r = runs[i % len(runs)]; key = f"{i:016x}"
    dst.execute("insert into runs values (?,?,?,?,?,?,?,?,?,?,?)", (key,) + r[1:])
    for rk, name, v in results:
        if rk == r[0]: dst.execute("insert into results values (?,?,?)", (key, name, v))
    for rk, name, cols, data in curves:
        if rk == r[0]: dst.execute("insert into curves values (?,?,?,?)", (key, name, cols, data))
dst.commit(); dst.execute("pragma journal_mode=wal"); dst.close()
PY
"$rockcal" run --wd 6 --no-progress --db empty.db --out o >/dev/null  # an empty store's schema
# rockcal's whole open of each store: `fit --study` opens it (with the check), finds no such
# study and exits 3; best of 5.
time_open() {
  python3 - "$rockcal" "$1" <<'PY'
import subprocess, sys, time
best = 1e9
for _ in range(5):
    t = time.perf_counter()
    subprocess.run([sys.argv[1], "fit", "--study", "none", "--y", "nu", "--db", sys.argv[2]],
                   capture_output=True)
    best = min(best, time.perf_counter() - t)
print(f"{1000 * best:.0f} ms")
PY
}
echo "rockcal open, empty store: $(time_open empty.db); 10 000-run store: $(time_open big.db)"
size=$(python3 -c "import os;print(round(os.path.getsize('big.db')/1e6))")
runs=$(python3 -c "import sqlite3;print(sqlite3.connect('big.db').execute('select count(*) from runs').fetchone()[0])")
python3 - <<'PY'
import sqlite3, time
for name in ("empty.db", "big.db"):
    best = 1e9
    for _ in range(5):
        c = sqlite3.connect(name)
        t = time.perf_counter(); v = c.execute("pragma quick_check(1)").fetchone()[0]; best = min(best, time.perf_counter() - t)
        c.close()
    print(f"quick_check {name}: {best*1000:.1f} ms ({v})")
PY
echo "store: $runs runs, $size MB in $work/big.db"
