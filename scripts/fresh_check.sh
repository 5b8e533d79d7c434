#!/usr/bin/env bash
# The fresh-specimen check of a calibration (docs/calibration.md): the calibration's final
# micro-parameters run with `rockcal run`'s default settings on specimens it never ran (seeds from
# FIRST_SEED, default 500000 + the rock's default first seed, i.e. 500001 + 1000 (FNV-1a(rock.name)
# mod 400): far from the calibration's batches, which count up from at most 399001, and a packing
# sample of the rock's own, since genesis ignores the micro-parameters), N_UCS UCS
# tests and N_TENSION tests of the rock's tensile test (direct tension, or the Brazilian test when
# target.ts_test = "brazilian": a disc that did not split centrally is no BTS) (defaults 10 and
# 80: a tension test costs a tenth of a UCS test, and a weak-section specimen comes one in four to
# six, so 30-40 may hold one and sit 2-3 % high: granite's seeds 749001-749037 did), two at a
# time; prints per property
# the fresh mean, its standard error and 95 % interval, the relative error from the target and
# whether it is within 3 % (UCS, TS) or 2 % (E, nu); writes fresh_check.json beside the report.
# N_UCS and N_TENSION are the first round; where the scatter leaves the fresh mean's standard
# error above MAX_SE (default 0.01, i.e. 1 % of the mean), a second round adds the specimens it
# needs (at most MAX_UCS = 60 UCS and MAX_TENSION = 120 tension tests in all).
# With a friction-angle target (target.friction_angle_deg), every UCS seed also runs a biaxial test
# at the target's sigma_3 (target.friction_sigma3_MPa, default UCS / 5): the Mohr-Coulomb secant
# of the pairs, with its 95 % interval, is within calibration.friction_tolerance_deg (default 2).
# Each run's curve and specimen VTK go to CALIBRATION_DIR/fresh/files_<test>_<seed>/ (for
# scripts/tension_sections.py: where the tension specimens broke).
# Usage: scripts/fresh_check.sh ROCK.toml CALIBRATION_DIR [N_UCS] [N_TENSION] [FIRST_SEED]
set -euo pipefail
rock=$1; dir=$2; n_ucs=${3:-10}; n_tension=${4:-80}
# calibrate::rock_first_seed (calibrate/include/rockcal/calibrate/rock.hpp), moved by 500000.
first=${5:-$(python3 - "$rock" <<'PY'
import sys, tomllib
h = 0xcbf29ce484222325
for ch in tomllib.load(open(sys.argv[1], "rb"))["rock"]["name"].encode():
    h = ((h ^ ch) * 0x100000001b3) % 2**64
print(500001 + 1000 * (h % 400))
PY
)}
# The tensile test: "tension" (direct tension, TS_MPa) or "brazilian" (BTS_MPa).
tt=$(python3 -c 'import sys, tomllib; t = tomllib.load(open(sys.argv[1], "rb"))["target"].get("ts_test", "direct_tension"); print("brazilian" if t == "brazilian" else "tension")' "$rock")
export FRESH_TS_TEST=$tt
# The friction target's confinement, or nothing without one.
s3=$(python3 -c 'import sys, tomllib; t = tomllib.load(open(sys.argv[1], "rb"))["target"]; print(t.get("friction_sigma3_MPa", t["ucs_MPa"] / 5) if "friction_angle_deg" in t else "")' "$rock")
rockcal=${ROCKCAL:-$(dirname "$0")/../build/rockcal}
jobs=${JOBS:-2}
work="$dir/fresh"
mkdir -p "$work"
python3 - "$rock" "$dir/calibration.json" "$work/scene.toml" <<'PY'
import json, sys, tomllib
rock = tomllib.load(open(sys.argv[1], "rb"))
p = json.load(open(sys.argv[2]))["proposal"]
st = rock.get("structure", {})
spec = {"width_mm": st.get("width_mm", 54.0), "height_mm": st.get("height_mm", 108.0),
        "width_over_d": st.get("width_over_d", 45.0), "radius_ratio": st.get("radius_ratio", 1.66),
        "porosity": st.get("porosity", 0.16)}
with open(sys.argv[3], "w") as f:
    f.write("# the calibration's final micro-parameters, rockcal run's default loading\n[specimen]\n")
    for k, v in spec.items(): f.write(f"{k} = {float(v)!r}\n")
    f.write("[flat_joint]\n")
    f.write(f"E_star_GPa = {p['E_star_GPa']!r}\nstiffness_ratio = {p['k_star']!r}\n")
    f.write(f"tensile_strength_MPa = {p['t_MPa']!r}\ncohesion_MPa = {p['c_MPa']!r}\n")
    f.write(f"friction_angle_deg = {float(p['phi_b_deg'])!r}\nfriction = {float(p['friction'])!r}\n")
    f.write(f"element_count = {int(p['element_count'])}\n")
PY
if [ -n "$s3" ]; then
  { cat "$work/scene.toml"; printf '[test]\nconfining_stress_MPa = %s\n' "$s3"; } > "$work/scene_biaxial.toml"
fi
# Runs "TEST SEED" lines from stdin, two at a time; a run whose result is already there is kept
# (a stopped check resumes).
run_lines() {
  xargs -P "$jobs" -L 1 sh -c '[ -s "$1/$2_$3.json" ] && exit 0; sc="$1/scene.toml"; [ -f "$1/scene_$2.toml" ] && sc="$1/scene_$2.toml"
      "$0" run --scene "$sc" --test "$2" --seed "$3" --threads 1 \
      --no-db --no-progress --json --out "$1/files_$2_$3" > "$1/$2_$3.json" 2>/dev/null || true' \
      "$rockcal" "$work"
}
# How many specimens of each test the fresh mean needs for a standard error of at most
# max_se (default 1.5 %) of the mean, from the scatter of the runs so far, capped at MAX_UCS (60)
# and MAX_TENSION (120): prints "UCS_COUNT TENSION_COUNT".
needed() {
  python3 - "$work" "${MAX_SE:-0.01}" "${MAX_UCS:-60}" "${MAX_TENSION:-120}" "$1" "$2" <<'PY'
import glob, json, math, os, sys
work, max_se, cap_u, cap_t, n_u, n_t = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
tt = os.environ["FRESH_TS_TEST"]
vals = {"ucs": [], tt: []}
for f in glob.glob(work + "/*_*.json"):
    try: j = json.load(open(f))
    except Exception: continue
    for kind, key in (("ucs", "UCS_MPa"), ("tension", "TS_MPa"), ("brazilian", "BTS_MPa")):
        r = j.get(kind)
        if kind not in vals or not r or kind == "brazilian" and r.get("central_split") != 1.0: continue
        if r.get("status") in ("completed", "strain_limit") and key in r: vals[kind].append(r[key])
def need(v, n, cap):
    if len(v) < 3: return n
    m = sum(v) / len(v); sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return min(cap, max(n, math.ceil((sd / m / max_se) ** 2)))
print(need(vals["ucs"], n_u, cap_u), need(vals[tt], n_t, cap_t))
PY
}
{
  for ((s = first; s < first + n_ucs; ++s)); do echo "ucs $s"; [ -n "$s3" ] && echo "biaxial $s"; done
  for ((s = first; s < first + n_tension; ++s)); do echo "$tt $s"; done
} | run_lines
# Sequentially: more specimens where the scatter leaves the standard error above max_se.
read -r want_ucs want_tension < <(needed "$n_ucs" "$n_tension")
if ((want_ucs > n_ucs || want_tension > n_tension)); then
  echo "fresh check: the scatter asks for $want_ucs UCS and $want_tension $tt specimens (standard error <= ${MAX_SE:-0.01} of the mean)" >&2
  {
    for ((s = first + n_ucs; s < first + want_ucs; ++s)); do echo "ucs $s"; [ -n "$s3" ] && echo "biaxial $s"; done
    for ((s = first + n_tension; s < first + want_tension; ++s)); do echo "$tt $s"; done
  } | run_lines
fi
python3 - "$rock" "$work" "$dir/fresh_check.json" <<'PY'
import json, math, os, sys, tomllib, glob
tt = os.environ["FRESH_TS_TEST"]
rock = tomllib.load(open(sys.argv[1], "rb"))
t = rock["target"]
target = {"UCS": t["ucs_MPa"], "TS": t["ts_MPa"], "E": t["E_GPa"], "nu": t["nu"]}
allowed = {"UCS": 0.03, "TS": 0.03, "E": 0.02, "nu": 0.02}
values = {k: [] for k in target}
status = {}
for f in sorted(glob.glob(sys.argv[2] + "/*_*.json")):
    try: j = json.load(open(f))
    except Exception: continue
    for kind in ("ucs", tt, "biaxial"):
        if kind not in j: continue
        r = j[kind]
        status[r.get("status")] = status.get(r.get("status"), 0) + 1
        if r.get("status") not in ("completed", "strain_limit"): continue
        if kind == "ucs":
            for k, name in (("UCS", "UCS_MPa"), ("E", "E_GPa"), ("nu", "nu")):
                if name in r: values[k].append(r[name])
        elif kind == "tension" and "TS_MPa" in r: values["TS"].append(r["TS_MPa"])
        elif kind == "brazilian" and "BTS_MPa" in r:
            if r.get("central_split") == 1.0: values["TS"].append(r["BTS_MPa"])
            else: status["brazilian_not_central"] = status.get("brazilian_not_central", 0) + 1
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
out = {"rock": rock["rock"]["name"], "ts_test": tt, "statuses": status, "properties": {}}
ok = True
print(f"fresh check of {rock['rock']['name']}: run statuses {status}")
print("  property   target     fresh mean   n   std. error   95 % interval        rel. error  allowed  within")
for k, v in values.items():
    n = len(v)
    if n < 2:
        print(f"  {k:<4}  too few runs ({n})"); ok = False; continue
    m = sum(v) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    se = sd / math.sqrt(n)
    q = T95.get(n - 1, 1.96 + 2.372 / (n - 1))
    err = m / target[k] - 1
    within = abs(err) <= allowed[k]
    ok = ok and within
    out["properties"][k] = {"target": target[k], "mean": m, "n": n, "sd": sd, "standard_error": se,
                            "ci95": [m - q * se, m + q * se], "relative_error": err,
                            "allowed": allowed[k], "within": within, "values": v}
    print(f"  {k:<4}  {target[k]:>9.4g}  {m:>10.4g}  {n:>4}  {100*se/m:9.2f} %   [{m-q*se:.4g}, {m+q*se:.4g}]"
          f"  {100*err:+8.2f} %  {100*allowed[k]:5.0f} %   {'yes' if within else 'NO'}")
if "friction_angle_deg" in t:
    # The pairs: a UCS and a biaxial test on each seed (both lab values).
    s3 = t.get("friction_sigma3_MPa", t["ucs_MPa"] / 5)
    tol = rock.get("calibration", {}).get("friction_tolerance_deg", 2.0)
    pair = {}
    for f in sorted(glob.glob(sys.argv[2] + "/*_*.json")):
        kind, seed = os.path.basename(f)[:-5].rsplit("_", 1)
        if kind not in ("ucs", "biaxial"): continue
        try: r = json.load(open(f))[kind]
        except Exception: continue
        key = "UCS_MPa" if kind == "ucs" else "sigma1_MPa"
        if r.get("status") in ("completed", "strain_limit") and key in r:
            pair.setdefault(seed, {})[kind] = r[key]
    d = [p["biaxial"] - p["ucs"] for p in pair.values() if len(p) == 2]
    phi = lambda N: math.degrees(math.asin((N - 1) / (N + 1))) if N > 1 else 0.0
    n = len(d)
    if n < 2:
        print(f"  phi   too few pairs ({n})"); ok = False
    else:
        m = sum(d) / n
        se = math.sqrt(sum((x - m) ** 2 for x in d) / (n - 1)) / math.sqrt(n)
        q = T95.get(n - 1, 1.96 + 2.372 / (n - 1))
        est, lo, hi = phi(m / s3), phi((m - q * se) / s3), phi((m + q * se) / s3)
        within = abs(est - t["friction_angle_deg"]) <= tol
        ok = ok and within
        out["friction"] = {"target_deg": t["friction_angle_deg"], "sigma3_MPa": s3, "pairs": n,
                           "phi_deg": est, "ci95_deg": [lo, hi], "error_deg": est - t["friction_angle_deg"],
                           "allowed_deg": tol, "within": within}
        print(f"  phi   {t['friction_angle_deg']:>9.4g}  {est:>10.4g}  {n:>4}  (pairs at sigma_3 {s3:g} MPa)   [{lo:.4g}, {hi:.4g}]"
              f"  {est - t['friction_angle_deg']:+8.2f} deg  {tol:g} deg   {'yes' if within else 'NO'}")
out["all_within"] = ok
json.dump(out, open(sys.argv[3], "w"), indent=2)
print("all within" if ok else "NOT all within", "->", sys.argv[3])
PY
