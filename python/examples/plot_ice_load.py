#!/usr/bin/python3
"""The estimated surge ice load against the truth, as a PNG (docs/python.md).

    /usr/bin/python3 python/examples/plot_ice_load.py OUT.png [--run-dir RUN] [--scenario S]
        [--duration SECONDS] [--seed N]

Takes a simulated run directory (--run-dir, with truth/loads.csv), or simulates --scenario
(default scenarios/library/oden_miz_short.toml, the paper's case in 300 s) for --duration
seconds into a temporary directory; estimates it with the aided pipeline and plots the estimate's
ice_X and its ±2σ over the truth's ice_X (truth/loads.csv), in kN (a resistance is negative).
"""

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import iceload  # noqa: E402

DEFAULT_SCENARIO = Path(__file__).resolve().parents[2] / "scenarios/library/oden_miz_short.toml"


def moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    """A centred running mean over n samples (the truth's contact peaks, for the eye)."""
    return np.convolve(x, np.ones(n) / n, mode="same") if n > 1 else x


def plot(run_dir: Path, png: Path) -> None:
    est = iceload.estimate(run_dir, pipeline="aided")
    truth = iceload.read_run(run_dir)["truth/loads"]
    t_true, ice_true = truth["t"], truth["ice_X"] / 1e3
    t, ice, sigma = est["t"], est["ice_X"] / 1e3, est["ice_sigma_X"] / 1e3
    dt = float(np.median(np.diff(t_true)))
    fig, ax = plt.subplots(figsize=(10, 4.5), dpi=100)
    ax.plot(t_true, ice_true, color="0.75", lw=0.6, label="truth ice_X")
    ax.fill_between(t, ice - 2 * sigma, ice + 2 * sigma, color="tab:blue", alpha=0.2,
                    label="estimate ±2σ")
    ax.plot(t, ice, color="tab:blue", lw=1.0, label="estimate ice_X (aided)")
    ax.plot(t_true, moving_mean(ice_true, max(1, int(round(2.0 / dt)))), color="k", lw=1.2,
            label="truth ice_X, 2 s mean")
    # the truth's range (the filter's start-up σ and the contact peaks would swamp it)
    lo, hi = np.percentile(ice_true, [0.5, 99.5])
    pad = max(0.5 * (hi - lo), 50.0)
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("surge ice load (kN)")
    ax.set_title(f"{run_dir.name}: mean truth {ice_true.mean():.0f} kN, "
                 f"mean estimate {np.nanmean(ice):.0f} kN")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize="small", ncol=2)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("png", type=Path, help="the figure to write")
    p.add_argument("--run-dir", type=Path, help="a simulated run directory (with truth/)")
    p.add_argument("--scenario", type=Path, default=DEFAULT_SCENARIO)
    p.add_argument("--duration", type=float, default=120.0, help="s simulated (default 120)")
    p.add_argument("--seed", type=int)
    a = p.parse_args(argv)
    try:
        if a.run_dir:
            plot(a.run_dir, a.png)
        else:
            with tempfile.TemporaryDirectory() as tmp:
                run_dir = Path(tmp) / a.scenario.stem
                iceload.simulate(a.scenario, run_dir, seed=a.seed, duration=a.duration)
                plot(run_dir, a.png)
    except iceload.InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    print(f"wrote {a.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
