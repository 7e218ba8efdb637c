"""Figures of bearing_capacity_sand: footing pressure against settlement with the band of classical
N_gamma solutions (paper Fig. 18) and, below it, the heave of the soil beside the footing; and the particles
coloured by accumulated plastic shear strain (paper Fig. 17)."""
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from footing_csv import draw_particles, draw_velocity, field, rows  # noqa: E402


def textbook(phi_deg):
    """N_gamma of the classical solutions (the same formulas and values as the case's report)."""
    phi = math.radians(phi_deg)
    nq = math.exp(math.pi * math.tan(phi)) * math.tan(math.pi / 4 + phi / 2) ** 2
    return {
        "Terzaghi (1943)": 45.4,
        "Meyerhof (1963)": (nq - 1) * math.tan(1.4 * phi),
        "Hansen (1970)": 1.5 * (nq - 1) * math.tan(phi),
        "Vesic (1973)": 2 * (nq + 1) * math.tan(phi),
        "exact smooth (Martin 2005)": 17.58,
        "exact rough (Martin 2005)": 34.48,
    }


def main(out):
    files = sorted(glob.glob(os.path.join(out, "pressure_*.csv")), key=lambda p: int(p.split("_")[-1][:-4]))
    if not files:
        return
    fig, (ax, ax_h) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]})
    phi = None
    for path in files:
        head, d = rows(path)
        phi = field(head, "phi", "deg")
        B = field(head, "B", "m")
        s = [float(r["s_over_B"]) for r in d]
        label = f"SPH, psi = {field(head, 'psi', 'deg'):g} deg, dx = {field(head, 'dx', 'm'):g} m"
        if "small deformation" in head:
            label += ", small deformation"
        (line,) = ax.plot(s, [float(r["q_over_ref"]) for r in d], lw=1, label=label)
        if "q_beside_Pa" in d[0]:  # the reaction less the part from the soil beside the sunk footing
            unit = next(float(r["q_Pa"]) / float(r["q_over_ref"]) for r in d if float(r["q_over_ref"]) != 0.0)
            ax.plot(s, [(float(r["q_Pa"]) - float(r["q_beside_Pa"])) / unit for r in d], ":", lw=1,
                    color=line.get_color())
        if "heave_m" in d[0]:
            ax_h.plot(s, [float(r["heave_m"]) / B for r in d], lw=1, label=label)
    values = textbook(phi)
    lo, hi = min(values.values()), max(values.values())
    ax.axhspan(lo, hi, color="tab:green", alpha=0.12, label="classical solutions")
    label_y = -1e9
    for name, v in sorted(values.items(), key=lambda kv: kv[1]):
        ax.axhline(v, lw=0.8, ls="--" if "rough" in name else ":", color="k" if "rough" in name else "gray")
        label_y = max(v, label_y + 2.5)  # keep close values' labels apart
        ax.text(0.151, label_y, f"{name}: {v:.2f}", fontsize=6, va="center")
    ax.axvspan(0.09, 0.11, color="gray", alpha=0.2, label="read q_u here")
    ax.set_xlim(0, 0.2)
    ax.set_ylabel(r"$q / (\frac{1}{2}\gamma B)$  (= $N_\gamma$ at failure)")
    ax.legend(fontsize=7, loc="upper left")
    ax.text(0.01, 0.02, "dotted: less the part from the soil beside the footing (above its base)",
            transform=ax.transAxes, fontsize=6)
    ax.set_title(f"strip footing on sand, phi = {phi:g} deg", fontsize=9)
    ax_h.axvspan(0.09, 0.11, color="gray", alpha=0.2)
    ax_h.set_xlabel("settlement s / B")
    ax_h.set_ylabel("heave beside the footing / B", fontsize=8)
    ax_h.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bearing_pressure.png"), dpi=120)

    for path in sorted(glob.glob(os.path.join(out, "particles_*.csv"))):
        head, d = rows(path)
        fig, (ax, ax_v) = plt.subplots(2, 1, figsize=(9, 7.6))
        draw_particles(fig, ax, d, 6)
        ax.set_title(head.strip("# \n"), fontsize=7)
        draw_velocity(fig, ax_v, d, field(head, "B", "m"), field(head, "dx", "m"))
        ax_v.set_title("soil velocity near the footing, over the footing's speed V (a rigid wedge under a rough "
                       "footing would move with it: |v|/V = 1)", fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, os.path.basename(path)[:-4] + ".png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
