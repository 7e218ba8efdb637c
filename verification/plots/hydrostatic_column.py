"""Figures of hydrostatic_column: time-averaged pressure against depth for each resolution."""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    dx = None
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                dx = line.split("dx =")[-1].strip().split()[0] if "dx =" in line else dx
                continue
            rows.append(line)
    r = list(csv.DictReader(rows))
    return dx, [float(x["depth_m"]) for x in r], [float(x["p_Pa"]) for x in r], [float(x["p_ref_Pa"]) for x in r]


def main(out):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    for path in sorted(glob.glob(os.path.join(out, "pressure_dx*.csv"))):
        dx, d, p, pref = read(path)
        a1.plot([x / 1e3 for x in p], d, ".", ms=3, label=f"SPH, dx = {dx} m")
        a2.plot(d, [(pi - pr) / pr if pr > 0 else 0 for pi, pr in zip(p, pref)], ".", ms=3, label=f"dx = {dx} m")
    dmax = max(d)
    a1.plot([0, 1000 * 9.81 * dmax / 1e3], [0, dmax], "k-", lw=1, label=r"$\rho_0 g d$")
    a1.invert_yaxis()
    a1.set_xlabel("pressure [kPa]")
    a1.set_ylabel("depth d [m]")
    a1.legend()
    a2.axhspan(-0.02, 0.02, color="0.9", label="±2 %")
    a2.set_xlabel("depth d [m]")
    a2.set_ylabel(r"$(p - \rho_0 g d)/\rho_0 g d$")
    a2.set_ylim(-0.1, 0.1)
    a2.legend()
    fig.suptitle("Hydrostatic column: time-averaged pressure")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_profile.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
