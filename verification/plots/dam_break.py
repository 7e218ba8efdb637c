"""Figures of dam_break: surge front Z = x/a against T = t sqrt(2g/a), with Martin & Moyce (1952)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(out):
    sph = rows(os.path.join(out, "front.csv"))
    exp = rows(os.path.join(out, "experiment.csv"))
    T = [float(r["T"]) for r in sph]
    Z = [float(r["Z"]) for r in sph]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(T, Z, "b-", label="SPH")
    ax.plot([float(r["T"]) for r in exp], [float(r["Z"]) for r in exp], "ko", mfc="none",
            label="Martin & Moyce (1952), a = 2.25 in")
    # Ritter: x = a + 2 t sqrt(g 2a)  ->  Z = 1 + T sqrt(2)  (T = t sqrt(2 g / a))
    ax.plot(T, [1 + math.sqrt(2) * t for t in T], "k--", lw=1, label="Ritter (1892) shallow water")
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_ylim(0, max(Z) * 1.1)
    ax.legend()
    ax.set_title("Dam break: surge front")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "surge_front.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
