#!/usr/bin/python3
# The false ice load in open-water waves (docs/accuracy.md, "Waves"): Oden at 6 m/s in open water,
# no wind, 600 s (scored after 60 s), in JONSWAP seas (H_s, T_p) = (1 m, 7 s), (2 m, 9 s),
# (3 m, 11 s) from ahead, abeam and the quarter, and in calm water for the floor the told model's
# own error sets. The truth has no ice: every ice load the pipelines report is false.
# Usage: /usr/bin/python3 tools/waves_false_load.py BUILD/scenarios/iceload OUT [JOBS [--simulate-only]]
# (the simulations are kept: run again to re-estimate them with another build of the estimator)
import concurrent.futures, json, os, subprocess, sys

ICELOAD, OUT = sys.argv[1], sys.argv[2]
JOBS = int(sys.argv[3]) if len(sys.argv) > 3 else 1
SEAS = [(1.0, 7.0), (2.0, 9.0), (3.0, 11.0)]
# Relative to the ship heading south (180°): head seas come from 180°, beam seas from 270°
# (starboard), quartering seas from 45° (45° off the stern on the port side... from the north-east).
HEADINGS = {"head": 180.0, "beam": 270.0, "quartering": 45.0}
PIPES = {"paper": "paper", "aided": "aided", "aided --smooth": "smoothed"}


def scenario(name, sea):
    s = f"""[scenario]
name = "{name}"
[run]
duration = 600.0
seed = 11
initial_speed = 6.0
initial_heading = 180.0
[[autopilot.command]]
t = 0.0
speed = 6.0
heading = 180.0
[wind]
speed = 0.0
gust_sigma = 0.0
[ice]
enabled = false
[sensors]
grade = "mems"
origin = [81.3, 15.0, 0.0]
[estimator]
calibration = "closed-form"
[score]
skip = 60.0
"""
    if sea:
        hs, tp, direction = sea
        s += f"[waves]\nhs = {hs}\ntp = {tp}\ndirection = {direction}\n"
    return s


def simulate(case):
    name, sea = case
    d = os.path.join(OUT, name)
    if not os.path.exists(os.path.join(d, "vessel.toml")):
        f = os.path.join(OUT, name + ".toml")
        open(f, "w").write(scenario(name, sea))
        subprocess.run([ICELOAD, "simulate", f, "-o", d], check=True, stdout=subprocess.DEVNULL)
    return d


def estimate(d):
    # Each pipeline's estimate scored against the truth: RUN/compare/<pipeline>/metrics.json.
    for label, sub in PIPES.items():
        out = os.path.join(d, "compare", sub)
        os.makedirs(out, exist_ok=True)
        subprocess.run([ICELOAD, "estimate", d, "-q", "-o", os.path.join(d, "estimate.csv")]
                       + label.split()[1:] + ["--pipeline", label.split()[0]], check=True)
        subprocess.run([ICELOAD, "score", d, "--scenario", os.path.join(OUT, os.path.basename(d)
                        + ".toml")], check=True, stdout=subprocess.DEVNULL)
        os.replace(os.path.join(d, "metrics.json"), os.path.join(out, "metrics.json"))


def run(case):
    d = simulate(case)
    if len(sys.argv) <= 4 or sys.argv[4] != "--simulate-only":
        estimate(d)
    return case, d


os.makedirs(OUT, exist_ok=True)
cases = [("calm", None)]
for hs, tp in SEAS:
    for h, direction in HEADINGS.items():
        cases.append((f"hs{hs:g}_tp{tp:g}_{h}", (hs, tp, direction)))
with concurrent.futures.ThreadPoolExecutor(JOBS) as pool:
    done = dict(pool.map(run, cases))
if len(sys.argv) > 4 and sys.argv[4] == "--simulate-only":
    sys.exit(0)

print("| sea | heading | pipeline | mean X (kN) | mean Y (kN) | mean N (MN·m) | "
      "0.2 Hz RMS X (kN) | Y (kN) | N (MN·m) |")
print("|---|---|---|---|---|---|---|---|---|")
results = {}
for name, sea in cases:
    for label, sub in PIPES.items():
        m = json.load(open(os.path.join(done[(name, sea)], "compare", sub, "metrics.json")))
        dofs = m["dofs"]
        row = {d: (dofs[d]["mean_est"], dofs[d]["bands"]["0.2"]["rmse"]) for d in ("X", "Y", "N")}
        results.setdefault(name, {})[label] = row
        seastr = "calm" if sea is None else f"{sea[0]:g} m, {sea[1]:g} s"
        head = "–" if sea is None else name.split("_")[-1]
        print(f"| {seastr} | {head} | {label} | {row['X'][0] / 1e3:+.1f} | "
              f"{row['Y'][0] / 1e3:+.1f} | {row['N'][0] / 1e6:+.2f} | {row['X'][1] / 1e3:.1f} | "
              f"{row['Y'][1] / 1e3:.1f} | {row['N'][1] / 1e6:.2f} |")
json.dump(results, open(os.path.join(OUT, "false_load.json"), "w"), indent=1)
