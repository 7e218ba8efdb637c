"""Figures of bearing_capacity_clay: footing pressure against settlement for each cohesion with Prandtl's
(2 + pi) c (paper Figs. 15-16), q_u / c against c and against resolution, and the particles coloured by
accumulated plastic shear strain with Prandtl's mechanism drawn over them (paper Fig. 13)."""
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from footing_csv import draw_particles, draw_velocity, field, rows  # noqa: E402

NC = 2.0 + math.pi


def prandtl_outline(xc, ys, B):
    """Prandtl's mechanism for a strip footing on weightless clay: the active wedge under the footing
    (45 degrees), the radial-shear fans (radius B/sqrt 2 about the footing edges) and the passive wedges."""
    r = B / math.sqrt(2.0)
    lines = []
    for side in (-1.0, 1.0):
        edge = xc + side * B / 2
        pts = [(xc, ys - B / 2)]
        for k in range(31):  # the fan, from the wedge apex (-135 deg about the right edge) to -45 deg
            a = math.radians(-135.0 + 90.0 * k / 30.0)
            dx, dy = r * math.cos(a), r * math.sin(a)
            pts.append((edge + (dx if side > 0 else -dx), ys + dy))
        pts.append((edge + side * B, ys))
        lines.append(pts)
        lines.append([(edge, ys), (xc, ys - B / 2)])
        lines.append([(edge, ys), (edge + side * B / 2, ys - B / 2)])
        lines.append([(edge, ys), (edge + side * B, ys)])
    return lines


def main(out):
    files = sorted(glob.glob(os.path.join(out, "pressure_*.csv")), key=lambda p: int(p.split("_")[-1][:-4]))
    if not files:
        return
    runs = []
    for path in files:
        head, d = rows(path)
        runs.append((field(head, "c", "Pa"), field(head, "dx", "m"), "small deformation" in head, d))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for c, dx, small, d in runs:
        s = [float(r["s_over_B"]) for r in d]
        tag = ", small deformation" if small else ""
        (line,) = a1.plot(s, [float(r["q_over_ref"]) for r in d], "-." if small else "-", lw=1,
                          label=f"c = {c / 1e3:g} kPa, dx = {dx:g} m{tag}")
        if "q_beside_Pa" in d[0] and not small:  # the reaction less the part from the soil beside the sunk footing
            a1.plot(s, [float(r["q_over_ref"]) - float(r["q_beside_Pa"]) / c for r in d], ":", lw=1,
                    color=line.get_color())
    a1.axhline(NC, color="k", ls="--", lw=1, label=r"Prandtl $(2+\pi)c$")
    a1.axvspan(0.09, 0.11, color="gray", alpha=0.2, label="read q_u here")
    a1.set_xlabel("settlement s / B")
    a1.set_ylabel("footing pressure q / c")
    a1.set_ylim(0, 7)
    a1.legend(fontsize=7, loc="lower right")
    a1.text(0.02, 0.98, "dotted: less the part from the soil beside the footing (above its base)",
            transform=a1.transAxes, fontsize=7, ha="left", va="top")

    def qu(d):
        v = [float(r["q_over_ref"]) for r in d if 0.09 <= float(r["s_over_B"]) <= 0.11]
        return sum(v) / len(v) if v else float("nan")

    dx0 = runs[0][1]
    for small, style, what in ((False, "bo-", ""), (True, "r^", ", small deformation")):
        same = [(c, qu(d)) for c, dx, sm, d in runs if dx == dx0 and sm == small]
        if not same:
            continue
        a2.plot([c / 1e3 for c, _ in same], [q for _, q in same], style, label=f"SPH, dx = {dx0:g} m{what}")
        c0 = same[0][0]
        for dx, q in [(dx, qu(d)) for c, dx, sm, d in runs if c == c0 and sm == small and dx != dx0]:
            a2.plot([c0 / 1e3], [q], "s" if not small else "v", label=f"SPH, c = {c0 / 1e3:g} kPa, dx = {dx:g} m{what}")
    a2.axhline(NC, color="k", ls="--", lw=1, label="Prandtl 5.142")
    a2.set_xlabel("cohesion c [kPa]")
    a2.set_ylabel(r"$q_u / c$ at s/B = 0.1")
    a2.set_ylim(0, 7)
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bearing_pressure.png"), dpi=120)

    for path in sorted(glob.glob(os.path.join(out, "particles_*.csv"))):
        head, d = rows(path)
        B = field(head, "B", "m")
        fig, (ax, ax_v) = plt.subplots(2, 1, figsize=(7, 8))
        foot = draw_particles(fig, ax, d, 4)
        xc = sum(float(r["x_m"]) for r in foot) / len(foot)
        dx = field(head, "dx", "m")
        ys = min(float(r["y_m"]) for r in foot) - dx / 2  # the footing's base
        for pts in prandtl_outline(xc, ys, B):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "m-", lw=1.2)
        ax.set_xlim(xc - 2.5 * B, xc + 2.5 * B)  # the mechanism reaches B beyond each edge, B/sqrt(2) deep
        ax.set_ylim(ys - 1.5 * B, ys + 0.5 * B)
        ax.set_title(head.strip("# \n"), fontsize=8)
        ax.text(0.01, 0.01, "magenta: Prandtl's mechanism", transform=ax.transAxes, fontsize=7, color="k")
        draw_velocity(fig, ax_v, d, B, dx)
        for pts in prandtl_outline(xc, ys, B):
            ax_v.plot([p[0] for p in pts], [p[1] for p in pts], "m-", lw=1.0)
        ax_v.set_title("soil velocity near the footing, over the footing's speed V (Prandtl's wedge moves with the "
                       "footing: |v|/V = 1)", fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, os.path.basename(path)[:-4] + ".png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
