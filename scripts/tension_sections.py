#!/usr/bin/env python3
"""Where a direct-tension specimen breaks, and how weak its weakest section is.

Reads the specimen VTK files `rockcal run --test tension --out DIR` writes (final positions, the
flat joints as lines, each joint's intact percentage) and, per specimen, prints:
  - the failure band: the window of one band width (default 6 mm) holding the most broken joints;
  - the bonded ligament profile along the height: at every height y the flat joints whose centre
    line crosses y, summed as  sum(w * n_y^2)  (w = 2 min(r_i, r_j), the joint's width; n_y the
    vertical component of its unit normal: the share a joint carries of a vertical pull), averaged
    over one median grain diameter, in the gauge length between the grips (10 % of the height at
    each end);
  - its weakest section (position, ligament relative to the specimen's mean ligament), the
    ligament at the failure band, and the band's porosity (grain area fraction) and coordination
    against the specimen's.
Then, over all specimens given, the correlation of TS with the weakest section's ligament and how
often the failure band is the weakest section. Usage:
  scripts/tension_sections.py [--band-mm 6] [--json OUT.json] RESULT.json:SPECIMEN.vtk ...
(RESULT.json is the `rockcal run --json` output holding TS_MPa.)"""
import argparse, json, math, sys


def read_vtk(path):
    tok = open(path).read().split()
    i = 0
    pts, lines, radius, intact = [], [], [], []
    while i < len(tok):
        t = tok[i]
        if t == "POINTS":
            n = int(tok[i + 1]); i += 3
            pts = [(float(tok[i + 3 * k]), float(tok[i + 3 * k + 1])) for k in range(n)]
            i += 3 * n; continue
        if t == "LINES":
            n = int(tok[i + 1]); i += 3
            lines = [(int(tok[i + 3 * k + 1]), int(tok[i + 3 * k + 2])) for k in range(n)]
            i += 3 * n; continue
        if t == "SCALARS" and tok[i + 1] == "radius":
            i += 6
            radius = [float(tok[i + k]) for k in range(len(pts))]
            i += len(pts); continue
        if t == "SCALARS" and tok[i + 1] == "bond_intact_percent":
            i += 6
            cells = [int(tok[i + k]) for k in range(len(pts) + len(lines))]
            intact = cells[len(pts):]
            i += len(cells); continue
        i += 1
    return pts, lines, radius, intact


def analyse(result_path, vtk_path, band):
    res = json.load(open(result_path))
    r = res.get("tension", res)
    ts = r.get("TS_MPa")
    pts, lines, radius, intact = read_vtk(vtk_path)
    ys = [p[1] for p in pts]
    height = max(y + rr for y, rr in zip(ys, radius)) - min(y - rr for y, rr in zip(ys, radius))
    y0 = min(ys)
    d = 2 * sorted(radius)[len(radius) // 2]
    lo, hi = y0 + 0.1 * height, y0 + 0.9 * height
    step = d / 8
    grid = [lo + k * step for k in range(int((hi - lo) / step) + 1)]
    lig = [0.0] * len(grid)
    joints = []
    for (a, b) in lines:
        (xa, ya), (xb, yb) = pts[a], pts[b]
        L = math.hypot(xb - xa, yb - ya)
        ny = abs(yb - ya) / L if L > 0 else 0
        w = 2 * min(radius[a], radius[b])
        joints.append((min(ya, yb), max(ya, yb), w * ny * ny, 0.5 * (ya + yb)))
    for (ylo, yhi, c, _) in joints:
        for g, y in enumerate(grid):
            if ylo <= y <= yhi: lig[g] += c
    # Averaged over one grain diameter: a section is a band, not a line.
    half = max(1, int(round(0.5 * d / step)))
    smooth = [sum(lig[max(0, g - half):g + half + 1]) / len(lig[max(0, g - half):g + half + 1])
              for g in range(len(lig))]
    mean_lig = sum(smooth) / len(smooth)
    gmin = min(range(len(smooth)), key=lambda g: smooth[g])
    broken = [joints[k][3] for k in range(len(joints)) if k < len(intact) and intact[k] < 100]
    best, fail_y = -1, float("nan")
    for y in grid:
        n = sum(1 for b in broken if y - band / 2 <= b <= y + band / 2)
        if n > best: best, fail_y = n, y
    gfail = min(range(len(grid)), key=lambda g: abs(grid[g] - fail_y))

    def band_stats(yc):
        inside = {i for i, y in enumerate(ys) if yc - band / 2 <= y <= yc + band / 2}
        area = sum(math.pi * radius[i] ** 2 for i in inside)
        xs = [p[0] for p in pts]
        width = max(xs) - min(xs) + d
        # Joints per grain of the band: each joint counts for each of its grains in the band.
        ends = sum((a in inside) + (b in inside) for (a, b) in lines)
        return 1 - area / (width * band), ends / max(1, len(inside))
    por_f, coord_f = band_stats(fail_y)
    all_area = sum(math.pi * rr ** 2 for rr in radius)
    xs = [p[0] for p in pts]
    por_all = 1 - all_area / ((max(xs) - min(xs) + d) * height)
    coord_all = 2 * len(lines) / len(pts)
    return {"result": result_path, "TS_MPa": ts, "broken_joints": len(broken),
            "failure_band_mm": 1e3 * (fail_y - y0), "broken_in_band": best,
            "weakest_section_mm": 1e3 * (grid[gmin] - y0),
            "weakest_ligament_rel": smooth[gmin] / mean_lig,
            "ligament_at_failure_rel": smooth[gfail] / mean_lig,
            "failure_at_weakest": abs(grid[gmin] - fail_y) <= band / 2 + d,
            "band_porosity": por_f, "specimen_porosity": por_all,
            "band_coordination": coord_f, "specimen_coordination": coord_all,
            "distance_to_grip_mm": 1e3 * min(fail_y - lo, hi - fail_y)}


def draw_svg(vtk_path, row, path, title):
    """The specimen as drawn in docs/specimens.md: grains as grey circles, broken flat joints as
    red lines, the weakest section (blue) and the failure band (shaded)."""
    pts, lines, radius, intact = read_vtk(vtk_path)
    xs = [p[0] for p in pts]; ys = [p[1] for p in pts]
    x0, y0 = min(xs) - max(radius), min(ys) - max(radius)
    w, h = max(xs) + max(radius) - x0, max(ys) + max(radius) - y0
    scale = 260.0 / w
    W, H = w * scale, h * scale
    X = lambda x: (x - x0) * scale
    Y = lambda y: H - (y - y0) * scale
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W + 20:.0f}" height="{H + 40:.0f}" '
           f'viewBox="-10 -30 {W + 20:.0f} {H + 40:.0f}" font-family="sans-serif" font-size="10">',
           f'<text x="0" y="-16">{title}</text>',
           f'<text x="0" y="-4">TS {row["TS_MPa"]:.2f} MPa, {row["broken_joints"]} broken joints</text>']
    fb = row["failure_band_mm"] * 1e-3 + y0 + max(radius)
    out.append(f'<rect x="0" y="{Y(fb + 0.003):.1f}" width="{W:.1f}" height="{0.006 * scale:.1f}" '
               f'fill="#fdd" />')
    for (x, y), r in zip(pts, radius):
        out.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="{r * scale:.2f}" fill="none" '
                   f'stroke="#bbb" stroke-width="0.3"/>')
    for k, (a, b) in enumerate(lines):
        if k < len(intact) and intact[k] < 100:
            out.append(f'<line x1="{X(pts[a][0]):.1f}" y1="{Y(pts[a][1]):.1f}" x2="{X(pts[b][0]):.1f}" '
                       f'y2="{Y(pts[b][1]):.1f}" stroke="#d00" stroke-width="1.5"/>')
    ws = row["weakest_section_mm"] * 1e-3 + y0 + max(radius)
    out.append(f'<line x1="0" y1="{Y(ws):.1f}" x2="{W:.1f}" y2="{Y(ws):.1f}" stroke="#06c" '
               f'stroke-dasharray="4 2" stroke-width="1"/>')
    out.append('</svg>')
    open(path, "w").write("\n".join(out))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--band-mm", type=float, default=6.0)
    ap.add_argument("--json")
    ap.add_argument("--svg", action="append", default=[],
                    help="INDEX:FILE.svg: draw the INDEX-th specimen given (0-based)")
    ap.add_argument("pairs", nargs="+")
    a = ap.parse_args()
    rows = [analyse(*p.split(":"), a.band_mm * 1e-3) for p in a.pairs]
    print("result                         TS MPa  broken  failure band  weakest sect.  ligament min / at failure"
          "  band porosity / specimen  band coord. / specimen  to grip")
    for r in rows:
        print(f"{r['result'][-30:]:<30} {r['TS_MPa']:7.3f}  {r['broken_joints']:6d}  {r['failure_band_mm']:8.1f} mm"
              f"  {r['weakest_section_mm']:8.1f} mm   {r['weakest_ligament_rel']:.3f} / {r['ligament_at_failure_rel']:.3f}"
              f"          {r['band_porosity']:.3f} / {r['specimen_porosity']:.3f}"
              f"         {r['band_coordination']:.2f} / {r['specimen_coordination']:.2f}  {r['distance_to_grip_mm']:6.1f} mm")
    n = len(rows)
    if n >= 3:
        x = [r["weakest_ligament_rel"] for r in rows]; y = [r["TS_MPa"] for r in rows]
        mx, my = sum(x) / n, sum(y) / n
        sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
        sxx = sum((a - mx) ** 2 for a in x); syy = sum((b - my) ** 2 for b in y)
        rr = sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")
        at = sum(1 for r in rows if r["failure_at_weakest"])
        print(f"{n} specimens: correlation of TS with the weakest section's ligament r = {rr:+.2f}; "
              f"failure band at the weakest section (within a band + one grain) in {at} of {n}")
    if a.json: json.dump(rows, open(a.json, "w"), indent=2)
    for spec in a.svg:
        index, path = spec.split(":", 1)
        row = rows[int(index)]
        vtk = a.pairs[int(index)].split(":")[1]
        draw_svg(vtk, row, path, f"{row['result'].split('/')[-1]}: failure band (red), weakest section (blue)")


if __name__ == "__main__":
    main()
