"""Figures of geostatic_column: time-averaged vertical and horizontal stress against depth with gamma d, K0 gamma d."""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        head = f.readline()
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    dx = head.split("dx =")[1].split("m")[0].strip()
    k0 = float(head.split("K0 =")[1])
    gamma = float(head.split("gamma =")[1].split("N/m3")[0])
    return dx, k0, gamma, rows


def main(out):
    fig, ax = plt.subplots(figsize=(6, 5))
    dmax, k0, gamma = 0.0, 0.0, 0.0
    for path in sorted(glob.glob(os.path.join(out, "stress_dx*.csv"))):
        dx, k0, gamma, rows = read(path)
        r = [x for x in rows if x["interior"] == "1"]
        d = [float(x["depth_m"]) for x in r]
        dmax = max(dmax, max(d))
        ax.plot([-float(x["sigma_v_Pa"]) / 1e3 for x in r], d, ".", ms=3, label=rf"$\sigma_v$, dx = {dx} m")
        ax.plot([-float(x["sigma_h_Pa"]) / 1e3 for x in r], d, "x", ms=3, label=rf"$\sigma_h$, dx = {dx} m")
    g = gamma / 1e3
    ax.plot([0, g * dmax], [0, dmax], "k-", lw=1, label=r"$\gamma d$")
    ax.plot([0, k0 * g * dmax], [0, dmax], "k--", lw=1, label=rf"$K_0 \gamma d$, $K_0$ = {k0:.3f}")
    ax.invert_yaxis()
    ax.set_xlabel("compressive stress [kPa]")
    ax.set_ylabel("depth d [m]")
    ax.legend(fontsize=8)
    ax.set_title("Geostatic column (interior particles, time-averaged)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "geostatic_stress.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
