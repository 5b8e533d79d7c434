#!/usr/bin/env python3
"""Probe the CLI the way a new user would: a grid of stiff, extreme and odd scenes, each run with
`rockcal run --test both --json --no-db` on several seeds, counting crashes (exit status other
than 0, 2, 3), results reported as lab values that are not physically possible, and warnings.

    scripts/probe_grid.py [--exe build/rockcal] [--seeds 3] [--wd 10] [--jobs 2]

Prints one line per run and the counts; exits 1 if any crash or absurd result was found.
"""
import argparse, json, math, os, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

CASES = {  # name: {table: {key: value}}
    "defaults": {},
    "kstar_1": {"flat_joint": {"stiffness_ratio": 1.0}},
    "kstar_20": {"flat_joint": {"stiffness_ratio": 20.0}},
    "kstar_100": {"flat_joint": {"stiffness_ratio": 100.0}},
    "Estar_1GPa": {"flat_joint": {"E_star_GPa": 1.0}},
    "Estar_200GPa": {"flat_joint": {"E_star_GPa": 200.0}},
    "Estar_500GPa": {"flat_joint": {"E_star_GPa": 500.0}},
    "ratio_1": {"specimen": {"radius_ratio": 1.0}},
    "ratio_3": {"specimen": {"radius_ratio": 3.0}},
    "kstar20_ratio3_Estar200": {"flat_joint": {"stiffness_ratio": 20.0, "E_star_GPa": 200.0},
                                "specimen": {"radius_ratio": 3.0}},
    "friction_angle_89": {"flat_joint": {"friction_angle_deg": 89.0}},
    "friction_angle_0": {"flat_joint": {"friction_angle_deg": 0.0}},
    "friction_0": {"flat_joint": {"friction": 0.0}},
    "friction_10": {"flat_joint": {"friction": 10.0}},
    "strength_1kPa": {"flat_joint": {"tensile_strength_MPa": 1e-3, "cohesion_MPa": 1e-3}},
    "strength_10GPa": {"flat_joint": {"tensile_strength_MPa": 1e4, "cohesion_MPa": 1e4}},
    "c_over_t_100": {"flat_joint": {"tensile_strength_MPa": 1.0, "cohesion_MPa": 100.0}},
    "c_over_t_0.1": {"flat_joint": {"tensile_strength_MPa": 10.0, "cohesion_MPa": 1.0}},
    "elements_1": {"flat_joint": {"element_count": 1}},
    "elements_32": {"flat_joint": {"element_count": 32}},
    "lambda_0.01": {"flat_joint": {"radius_multiplier": 0.01}},
    "wall_Estar_500": {"flat_joint": {"wall_E_star_GPa": 500.0}},
    "wall_Estar_0.1": {"flat_joint": {"wall_E_star_GPa": 0.1}},
    "rate_1": {"test": {"strain_rate_per_s": 1.0}},
    "rate_100": {"test": {"strain_rate_per_s": 100.0}},
    "rate_1e4": {"test": {"strain_rate_per_s": 1e4}},
    "platen_99": {"test": {"platen_velocity_m_s": 99.0, "grip_velocity_m_s": 99.0}},
    "platen_1e-4": {"test": {"platen_velocity_m_s": 1e-4, "max_strain": 0.002}},
    "undamped": {"run": {"local_damping": 0.0}},
    "damping_0.99": {"run": {"local_damping": 0.99}},
    "density_scaling_100": {"run": {"density_scaling": 100.0}},
    "density_scaling_1e6": {"run": {"density_scaling": 1e6}},
    "timestep_safety_1": {"run": {"timestep_safety": 1.0}},
    "porosity_0.01": {"specimen": {"porosity": 0.01}},
    "porosity_0.49": {"specimen": {"porosity": 0.49}},
    "pressure_1kPa": {"specimen": {"material_pressure_MPa": 0.001}},
    "pressure_150MPa": {"specimen": {"material_pressure_MPa": 150.0}},
    "gap_0": {"specimen": {"installation_gap_mm": 0.0, "installation_gap_ratio": 0.0}},
    "gap_ratio_1": {"specimen": {"installation_gap_mm": 0.0, "installation_gap_ratio": 1.0}},
    "squat": {"specimen": {"height_mm": 20.0}},
    "slender": {"specimen": {"height_mm": 500.0}},
    "stop_0.99": {"test": {"stop_fraction": 0.99}},
    "coarse_sampling": {"test": {"sample_strain": 0.005}},
}


def toml_text(tables):
    out = []
    for table, keys in tables.items():
        out.append(f"[{table}]")
        out += [f"{k} = {json.dumps(v) if isinstance(v, str) else repr(float(v)) if not isinstance(v, int) else v}"
                for k, v in keys.items()]
    return "\n".join(out) + "\n"


def absurd(kind, r):
    """Why a result reported as a lab value is not physically possible (empty: it is)."""
    if r.get("status") not in ("completed", "strain_limit"):
        # Anything else must carry no lab values (dynamic: a strength only).
        extra = [k for k in ("E_GPa", "nu") if r.get(k) is not None]
        return f"{r.get('status')} carries {extra}" if extra else ""
    why = []
    peak = r.get("UCS_MPa" if kind == "ucs" else "TS_MPa")
    if peak is None or not math.isfinite(peak) or peak <= 0:
        why.append(f"peak {peak}")
    if kind == "ucs":
        E, nu = r.get("E_GPa"), r.get("nu")
        if E is None or not math.isfinite(E) or E <= 0:
            why.append(f"E {E}")
        if nu is None or not math.isfinite(nu) or abs(nu) >= 1:
            why.append(f"nu {nu}")
    return ", ".join(why)


def run(exe, name, tables, seed, wd, tmp):
    path = os.path.join(tmp, f"{name}.toml")
    with open(path, "w") as f:
        f.write(toml_text(tables))
    out = os.path.join(tmp, f"out_{name}_{seed}")
    p = subprocess.run([exe, "run", "--scene", path, "--test", "both", "--json", "--no-db",
                        "--seed", str(seed), "--wd", str(wd), "--out", out],
                       capture_output=True, text=True, timeout=1800)
    return name, seed, p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="build/rockcal")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--wd", type=float, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    crashes = absurd_count = refused = usable = warned = 0
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(a.jobs) as pool:
        jobs = [pool.submit(run, a.exe, n, t, s, a.wd, tmp)
                for n, t in CASES.items() for s in range(1, a.seeds + 1)]
        for job in jobs:
            name, seed, rc, out, err = job.result()
            if rc not in (0, 2, 3):
                crashes += 1
                print(f"CRASH {name} seed {seed}: exit {rc}: {err.strip()[-300:]}")
                continue
            if rc == 3:
                refused += 1
                print(f"{name:26s} seed {seed}: refused: {err.strip().splitlines()[-1]}")
                continue
            report = json.loads(out)
            for kind in ("ucs", "tension"):
                r = report[kind]
                why = absurd(kind, r)
                if why:
                    absurd_count += 1
                if r["status"] in ("completed", "strain_limit"):
                    usable += 1
                warned += bool(r.get("warnings"))
                value = r.get("UCS_MPa" if kind == "ucs" else "TS_MPa")
                print(f"{name:26s} seed {seed} {kind:7s} {r['status']:18s} peak {value} "
                      f"E {r.get('E_GPa')} nu {r.get('nu')} transit {r.get('transit_ratio')}"
                      + (f"  ABSURD: {why}" if why else ""))
    print(f"\n{len(CASES)} cases x {a.seeds} seeds: crashes {crashes}, absurd lab values "
          f"{absurd_count}, refused {refused}, lab values {usable}, nu warnings {warned}")
    return 1 if crashes or absurd_count else 0


if __name__ == "__main__":
    sys.exit(main())
