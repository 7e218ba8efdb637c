"""Figures of channel_flow: velocity profiles of the Poiseuille and Couette start-up at the comparison times, SPH
(mean of each particle layer) against the series solutions (Morris, Fox & Zhu 1997, Figs. 1-2)."""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    head = ""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                head = line[1:].strip()
                continue
            rows.append(line)
    dx = float(head.split("dx =")[1].split()[0])
    # Group the particles by lattice layer (index of y / dx), then average each layer's y, u and u_ref.
    by_t = defaultdict(lambda: defaultdict(list))
    for r in csv.DictReader(rows):
        y = float(r["y_m"])
        by_t[float(r["t_s"])][round(y / dx - 0.5)].append((y, float(r["u_m_per_s"]), float(r["u_ref_m_per_s"])))
    return head, by_t


def main(out):
    flows = [("poiseuille", "Poiseuille (body force, plates at rest)"), ("couette", "Couette (top plate moving)")]
    present = [(f, t) for f, t in flows if os.path.exists(os.path.join(out, f"profile_{f}.csv"))]
    if not present:
        return
    fig, axes = plt.subplots(1, len(present), figsize=(5.5 * len(present), 4.5), squeeze=False)
    for ax, (flow, title) in zip(axes[0], present):
        head, by_t = read(os.path.join(out, f"profile_{flow}.csv"))
        for k, t in enumerate(sorted(by_t)):
            layers = [by_t[t][j] for j in sorted(by_t[t])]
            ys = [sum(p[0] for p in layer) / len(layer) for layer in layers]
            u = [sum(p[1] for p in layer) / len(layer) for layer in layers]
            ur = [sum(p[2] for p in layer) / len(layer) for layer in layers]
            colour = f"C{k}"
            ax.plot([x * 1e5 for x in ur], [y * 1e3 for y in ys], "-", color=colour, lw=1)
            ax.plot([x * 1e5 for x in u], [y * 1e3 for y in ys], "o", color=colour, ms=3, mfc="none",
                    label=f"t = {t:.4g} s")
        ax.plot([], [], "k-", lw=1, label="series solution")
        ax.set_xlabel(r"u [$10^{-5}$ m/s]")
        ax.set_ylabel("y [mm]")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8)
        ax.text(0.02, 0.02, head, transform=ax.transAxes, fontsize=6, color="0.4")
    fig.suptitle("Channel flow start-up: SPH (markers, layer means) against the series solutions")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "velocity_profiles.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
