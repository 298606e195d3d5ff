#!/usr/bin/env python3
"""The rooted-shear study's tables (tests/studies/README.md) from a rhizod: each succeeded child of the
sweeps given (a rooted shear) with its unrooted control, then means over seeds and the Mohr–Coulomb
line. Usage: shear_table.py "rhizo --server HOST:PORT" SWEEP_ID [SWEEP_ID ...]"""
import json, math, subprocess, sys

R = sys.argv[1].split()      # the rhizo command with --server
sweeps = sys.argv[2:]

def run(*a):
    return subprocess.run(R + list(a), check=True, capture_output=True, text=True).stdout

def job(i): return json.loads(run("get", i, "-o", "json"))
def metrics(i):
    return {m["name"]: m.get("value", 0.0) for m in json.loads(run("result", i, "-o", "json"))["metrics"]}
def series(i, name):
    d = json.loads(run("series", i, "--name", name, "-o", "json"))
    s = d["series"][0]
    return [(p.get("x", 0.0), p.get("y", 0.0)) for p in s.get("points", [])]

kids = [l.split()[0] for s in sweeps for l in run("list", "--parent", s).splitlines()[1:] if l.strip()]
rows = []
for k in kids:
    j = job(k)
    if j["state"] != "JOB_STATE_SUCCEEDED":
        continue
    sh = j["spec"]["shear"]
    growth = j["input_ids"][0]; control = j["input_ids"][1]
    seed = job(job(growth)["input_ids"][0])["seed"]
    m, mc = metrics(k), metrics(control)
    rise, slip = series(k, "root_rise"), series(k, "root_slip")
    # Wu–Waldron's form with the measured bond forces at the peak instead of the root's
    # strength: Δτ ≈ (F_x + F_n·tan φ_control) / A (F_n > 0 pulls the halves together).
    ww_measured = (m.get("bond_shear_force_at_peak", 0.0) + m.get("bond_normal_force_at_peak", 0.0)
                   * math.tan(mc["friction_angle_rad"])) / m["area_m2"]
    rows.append(dict(id=k, ww_measured=ww_measured, control=control, growth=growth, seed=int(seed),
                     sigma=sh["normal_stress_pa"], m=m, mc=mc,
                     rise_end=rise[-1][1], slip_end=slip[-1][1],
                     rise_max=max(y for _, y in rise), slip_max=max(y for _, y in slip),
                     warnings=[w["code"] for w in j.get("warnings", [])],
                     cwarnings=[w["code"] for w in job(control).get("warnings", [])]))
rows.sort(key=lambda r: (r["sigma"], r["seed"]))

def mse(xs):
    n = len(xs); mu = sum(xs) / n
    se = math.sqrt(sum((x - mu) ** 2 for x in xs) / (n - 1) / n) if n > 1 else float("nan")
    return mu, se
kpa = lambda v: v / 1e3

print("## One row per rooted shear (and its control)\n")
print("| σ_n [kPa] | seed | rooted / control | peak τ rooted [kPa] | peak τ control [kPa] | residual rooted [kPa] | residual control [kPa] | φ rooted [°] | φ control [°] | reinforcement [kPa] | Wu–Waldron [kPa] | bond-carried [kPa] | bond (F_x + F_n tan φ)/A [kPa] | root-carried [kPa] | crossing bonds | σ error rooted / control | rise at end [mm] | slip at end [mm] | warnings rooted / control |")
print("|" + "---|" * 20)
for r in rows:
    m, mc = r["m"], r["mc"]
    print(f"| {kpa(r['sigma']):g} | {r['seed']} | {r['id']} / {r['control']} | {kpa(m['peak_shear_pa']):.2f} | {kpa(mc['peak_shear_pa']):.2f} | "
          f"{kpa(m['residual_shear_pa']):.2f} | {kpa(mc['residual_shear_pa']):.2f} | {math.degrees(m['friction_angle_rad']):.1f} | "
          f"{math.degrees(mc['friction_angle_rad']):.1f} | {kpa(m['reinforcement_pa']):.2f} | {kpa(m['wu_waldron_pa']):.0f} | "
          f"{kpa(m.get('bond_carried_pa', float('nan'))):.2f} | {kpa(r['ww_measured']):.2f} | {kpa(m.get('root_carried_pa', float('nan'))):.2f} | {m['crossing_bonds']:.0f} | "
          f"{m['normal_stress_error']:.3f} / {mc['normal_stress_error']:.3f} | {1e3*r['rise_end']:.2f} | {1e3*r['slip_end']:.2f} | "
          f"{','.join(r['warnings']) or '—'} / {','.join(r['cwarnings']) or '—'} |")

print("\n## Mean ± standard error over the specimen seeds\n")
print("| σ_n [kPa] | n | peak τ rooted [kPa] | peak τ control [kPa] | residual rooted [kPa] | residual control [kPa] | reinforcement [kPa] | Wu–Waldron [kPa] | bond-carried [kPa] | bond (F_x + F_n tan φ)/A [kPa] | root-carried [kPa] | rise at end [mm] | slip at end [mm] |")
print("|" + "---|" * 13)
groups = {}
for r in rows: groups.setdefault(r["sigma"], []).append(r)
means = {}
for s, g in sorted(groups.items()):
    f = lambda fn: mse([fn(r) for r in g])
    cols = [f(lambda r: kpa(r["m"]["peak_shear_pa"])), f(lambda r: kpa(r["mc"]["peak_shear_pa"])),
            f(lambda r: kpa(r["m"]["residual_shear_pa"])), f(lambda r: kpa(r["mc"]["residual_shear_pa"])),
            f(lambda r: kpa(r["m"]["reinforcement_pa"])), f(lambda r: kpa(r["m"]["wu_waldron_pa"])),
            f(lambda r: kpa(r["m"].get("bond_carried_pa", float("nan")))),
            f(lambda r: kpa(r["ww_measured"])),
            f(lambda r: kpa(r["m"].get("root_carried_pa", float("nan")))),
            f(lambda r: 1e3 * r["rise_end"]), f(lambda r: 1e3 * r["slip_end"])]
    means[s] = cols
    print(f"| {kpa(s):g} | {len(g)} | " + " | ".join(f"{mu:.3g} ± {se:.2g}" for mu, se in cols) + " |")

ss = sorted(means)
if len(ss) >= 2:
    print("\n## Mohr–Coulomb line through the mean peaks (τ = c + σ tan φ, least squares over σ_n)\n")
    print("| soil | φ peak [°] | c peak [kPa] | φ residual [°] | c residual [kPa] |")
    print("|---|---|---|---|---|")
    for name, ip, ir in (("rooted", 0, 2), ("control", 1, 3)):
        out = []
        for i in (ip, ir):
            xs = [kpa(s) for s in ss]; ys = [means[s][i][0] for s in ss]
            n = len(xs); mx = sum(xs) / n; my = sum(ys) / n
            b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            out += [math.degrees(math.atan(b)), my - b * mx]
        print(f"| {name} | {out[0]:.1f} | {out[1]:.2f} | {out[2]:.1f} | {out[3]:.2f} |")
