#!/usr/bin/python3
# The validation of `iceload design` (docs/design.md, "Validation"): IMU layouts × seeds on the
# paper's short ice case, each simulated twice with the estimator's own truth model
# ([truth] model = "estimator") — with the sensors' noise and noise-free — so that the noisy
# estimate minus the noise-free one is the sensor-driven error the tool predicts; and once with
# the independent truth, whose error against the truth is the model floor beside it. The noise-
# free mode also stills the wind's gusts, so the wind is steady in every run (then the two runs'
# truths are identical, bit for bit), and the wind and propulsion sensors are exact: the tool
# predicts the IMUs', GNSS's and gyrocompass's share.
# Usage: /usr/bin/python3 tools/design_validation.py BUILD/scenarios/iceload OUT [SEEDS] [JOBS]
# (Debian's python3-numpy, python3-scipy, python3-matplotlib). Prints the markdown tables and
# writes OUT/design_validation.png and OUT/results.json.
import concurrent.futures, json, os, subprocess, sys
import numpy as np
from scipy.signal import butter, filtfilt

ICELOAD, OUT = sys.argv[1], sys.argv[2]
SEEDS = [2015 + k for k in range(int(sys.argv[3]) if len(sys.argv) > 3 else 2)]
JOBS = int(sys.argv[4]) if len(sys.argv) > 4 else 2
DURATION, SKIP = 300.0, 60.0
BANDS = ["0.05", "0.2", "1"]
DOFS = ["X", "Y", "N"]
PIPES = {"paper": "paper", "aided": "aided", "aided_smoothed": "smoothed"}

TABLE1 = [((1.60, 0.97, -0.6), (180, 0, 90)), ((33.0, -1.25, 5.0), (0, 0, 180)),
          ((-15.2, -10.0, 7.0), (0, 0, 180)), ((-47.81, 3.975, 1.0), (180, 0, 90))]
LAYOUTS = {
    # the paper's Table 1
    "table1": ("mems", TABLE1),
    # the tool's optimum of scenarios/design/oden_candidates.csv (iceload design --candidates)
    "optimum": ("mems", [((-45, 10, 7), (0, 0, 0)), ((-25, -10, -5), (0, 0, 0)),
                         ((35, -10, 7), (0, 0, 0)), ((35, 10, -5), (0, 0, 0))]),
    # nearly coplanar and compact: four IMUs on one deck within ±8 m, 0.3 m of height between them
    "coplanar": ("mems", [((8, 4, 2.0), (0, 0, 0)), ((-8, -4, 2.3), (0, 0, 0)),
                          ((-8, 4, 1.9), (0, 0, 0)), ((8, -4, 2.2), (0, 0, 0))]),
    # three IMUs: Table 1 without IMU 4
    "three": ("mems", TABLE1[:3]),
    # Table 1 with the tactical grade
    "tactical": ("tactical", TABLE1),
}


def scenario(layout, seed, truth, noise_free):
    grade, imus = LAYOUTS[layout]
    s = f"""[scenario]
name = "design_{layout}_{seed}_{truth}{'_clean' if noise_free else ''}"
[run]
duration = {DURATION}
seed = {seed}
initial_speed = 6.0
initial_heading = 180.0
[[autopilot.command]]
t = 0.0
speed = 6.0
heading = 180.0
[wind]
speed = 10.0
direction = 290.0
gust_sigma = 0.0
direction_sigma = 0.0
[ice]
concentration = 0.7
thickness_mean = 0.95
thickness_std = 0.125
floe_size_min = 4.0
floe_size_max = 30.0
[sensors]
grade = "{grade}"
noise_free = {str(noise_free).lower()}
origin = [81.3, 15.0, 0.0]
wind_speed_sigma = 0.0
wind_angle_sigma = 0.0
rpm_sigma = 0.0
pd_sigma = 0.0
rudder_sigma = 0.0
torque_sigma = 0.0
[truth]
model = "{truth}"
[score]
skip = {SKIP}
[vessel]
name = "oden"
"""
    for k, (l, inst) in enumerate(imus):
        s += f"[[vessel.imu]]\nfile = \"sensors/imu{k + 1}.csv\"\nlever_arm = [{l[0]}, {l[1]}, {l[2]}]\n"
        s += f"installation = [{inst[0]}, {inst[1]}, {inst[2]}]\n"
    return s


def run(case):
    layout, seed, truth, clean = case
    name = f"{layout}_{seed}_{truth}{'_clean' if clean else ''}"
    d = os.path.join(OUT, "runs", name)
    if not os.path.exists(os.path.join(d, "metrics.json")):
        os.makedirs(os.path.join(OUT, "scenarios"), exist_ok=True)
        f = os.path.join(OUT, "scenarios", name + ".toml")
        open(f, "w").write(scenario(layout, seed, truth, clean))
        if len(LAYOUTS[layout][1]) >= 4:
            subprocess.run([ICELOAD, "run", f, "--compare", "--no-report", "-o", d], check=True,
                           stdout=subprocess.DEVNULL)
        else:  # three IMUs: no paper pipeline, so no --compare; the aided pipeline causal and smoothed
            for sub, extra in (("aided", []), ("smoothed", ["--smooth"])):
                subprocess.run([ICELOAD, "run", f, "--pipeline", "aided", *extra, "--no-report",
                                "-o", d + "_" + sub], check=True, stdout=subprocess.DEVNULL)
                os.makedirs(os.path.join(d, "compare", sub), exist_ok=True)
                for x in ("estimate.csv", "metrics.json"):
                    os.replace(os.path.join(d + "_" + sub, x), os.path.join(d, "compare", sub, x))
                if sub == "aided":
                    for x in ("truth", "vessel.toml"):
                        os.replace(os.path.join(d + "_" + sub, x), os.path.join(d, x))
            open(os.path.join(d, "metrics.json"), "w").write("{}\n")
    return case, d


def read(path, cols):
    with open(path) as fh:
        lines = [l for l in fh if not l.startswith("#")]
    names = lines[0].strip().split(",")
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return {c: data[:, names.index(c)] for c in cols + ["t"] if c in names}


def band_sigma(t, e, fc):
    b, a = butter(2, fc / 50.0)
    lp = filtfilt(b, a, e, padtype="odd")
    m = t >= SKIP
    return float(np.std(lp[m]))


cases = [(l, s, "estimator", c) for l in LAYOUTS for s in SEEDS for c in (False, True)]
cases += [(l, s, "independent", False) for l in LAYOUTS for s in SEEDS]
dirs = {}
with concurrent.futures.ThreadPoolExecutor(JOBS) as pool:
    for case, d in pool.map(run, cases):
        dirs[case] = d

results = {}
for layout in LAYOUTS:
    grade = LAYOUTS[layout][0]
    d0 = dirs[(layout, SEEDS[0], "estimator", False)]
    pred = json.loads(subprocess.run(
        [ICELOAD, "design", os.path.join(d0, "vessel.toml"), "--grade", grade, "--window",
         str(DURATION - SKIP), "--json"], check=True, capture_output=True, text=True).stdout)
    res = {"predicted": {}, "measured": {}, "independent": {}}
    for p, sub in PIPES.items():
        pp = pred["pipelines"][p]
        res["predicted"][p] = {dof: {b: pp[dof][b] for b in BANDS} for dof in DOFS} \
            if pp.get("available", True) else None
        var = {dof: {b: [] for b in BANDS} for dof in DOFS}
        vind = {dof: {b: [] for b in BANDS} for dof in DOFS}
        ok = True
        for s in SEEDS:
            cols = [f"ice_{dof}" for dof in DOFS]
            try:
                noisy = read(os.path.join(dirs[(layout, s, "estimator", False)], "compare", sub,
                                          "estimate.csv"), cols)
                clean = read(os.path.join(dirs[(layout, s, "estimator", True)], "compare", sub,
                                          "estimate.csv"), cols)
                ind = read(os.path.join(dirs[(layout, s, "independent", False)], "compare", sub,
                                        "estimate.csv"), cols)
                truth = read(os.path.join(dirs[(layout, s, "independent", False)], "truth",
                                          "loads.csv"), cols)
            except (OSError, ValueError):
                ok = False
                break
            n = min(len(noisy["t"]), len(clean["t"]))
            t0 = noisy["t"][:n]
            for dof in DOFS:
                e = noisy[f"ice_{dof}"][:n] - clean[f"ice_{dof}"][:n]
                # the independent truth: estimate − truth at the estimate's times
                tr = np.interp(ind["t"], truth["t"], truth[f"ice_{dof}"])
                ei = ind[f"ice_{dof}"] - tr
                for b in BANDS:
                    var[dof][b].append(band_sigma(t0, e, float(b)) ** 2)
                    vind[dof][b].append(band_sigma(ind["t"], ei, float(b)) ** 2)
        res["measured"][p] = {dof: {b: float(np.sqrt(np.mean(var[dof][b]))) for b in BANDS}
                              for dof in DOFS} if ok else None
        res["independent"][p] = {dof: {b: float(np.sqrt(np.mean(vind[dof][b]))) for b in BANDS}
                                 for dof in DOFS} if ok else None
    results[layout] = res
json.dump(results, open(os.path.join(OUT, "results.json"), "w"), indent=1)

unit = {"X": 1e3, "Y": 1e3, "N": 1e6}
uname = {"X": "kN", "Y": "kN", "N": "MN·m"}
for p in PIPES:
    print(f"\n{p}: σ of the sensor-driven ice-load error, predicted / measured (ratio); "
          f"independent truth: σ of estimate − truth")
    print("| layout | DoF | " + " | ".join(f"{b} Hz" for b in BANDS) + " | independent truth "
          + " / ".join(f"{b}" for b in BANDS) + " |")
    print("|---|---|" + "---|" * len(BANDS) + "---|")
    for layout, res in results.items():
        for dof in DOFS:
            pr, me, ind = res["predicted"][p], res["measured"][p], res["independent"][p]
            if pr is None or me is None:
                print(f"| {layout} | {dof} | not available |" + " |" * len(BANDS))
                break
            cells = [f"{pr[dof][b] / unit[dof]:.3g} / {me[dof][b] / unit[dof]:.3g} "
                     f"({pr[dof][b] / me[dof][b]:.2f})" for b in BANDS]
            indc = " / ".join(f"{ind[dof][b] / unit[dof]:.3g}" for b in BANDS)
            print(f"| {layout} | {dof} ({uname[dof]}) | " + " | ".join(cells) + f" | {indc} |")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, axes = plt.subplots(1, 3, figsize=(15, 5))
marks = {"table1": "o", "optimum": "s", "coplanar": "^", "three": "v", "tactical": "D"}
colors = {"0.05": "tab:gray", "0.2": "tab:blue", "1": "tab:orange"}
for ax, p in zip(axes, PIPES):
    lo, hi = 1e9, 0
    for layout, res in results.items():
        pr, me = res["predicted"][p], res["measured"][p]
        if pr is None or me is None:
            continue
        for dof in DOFS:
            for b in BANDS:
                x, y = me[dof][b] / unit[dof], pr[dof][b] / unit[dof]
                ax.loglog(x, y, marks[layout], color=colors[b], ms=6, mfc="none")
                lo, hi = min(lo, x, y), max(hi, x, y)
    g = np.array([lo / 1.5, hi * 1.5])
    ax.plot(g, g, "k-", lw=0.8)
    ax.plot(g, 1.25 * g, "k:", lw=0.6)
    ax.plot(g, g / 1.25, "k:", lw=0.6)
    ax.set_title(f"{p}: predicted against measured σ")
    ax.set_xlabel("measured σ (kN; N in MN·m)")
    ax.set_ylabel("predicted σ")
for layout, m in marks.items():
    axes[0].plot([], [], m, color="k", mfc="none", label=layout)
for b, c in colors.items():
    axes[0].plot([], [], "o", color=c, label=f"{b} Hz")
axes[0].legend(fontsize=8)
fig.suptitle("iceload design: the predicted sensor-driven ice-load error against the closed "
             "loop (X, Y, N; dotted: ±25 %)")
fig.tight_layout()
fig.savefig(os.path.join(OUT, "design_validation.png"), dpi=90)
print(f"\nfigure: {os.path.join(OUT, 'design_validation.png')}")
