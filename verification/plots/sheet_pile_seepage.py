"""Figures of sheet_pile_seepage: the arrangement (paper Fig. 19), the SPH total head against the independent
steady-seepage solution's contours, the pore water's Darcy velocity (Fig. 21), and Q / (k h) and i / h
against time with the reference values."""
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402


def table(path):
    with open(path) as f:
        head = f.readline()
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return head, rows


def col(rows, key):
    return np.array([float(r[key]) for r in rows])


def draw_arrangement(ax, rows, title):
    styles = {"soil": ("saddlebrown", "s", 6), "water": ("tab:blue", "o", 3), "wall": ("0.4", "s", 3),
              "pile": ("k", "s", 6)}
    for name, (c, m, s) in styles.items():
        sel = [r for r in rows if r["set"] == name]
        if sel:
            ax.scatter(col(sel, "x_m"), col(sel, "y_m"), s=s, c=c, marker=m, label=name, alpha=0.7 if
                       name == "water" else 1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=4)


def main(out):
    paths = sorted(glob.glob(os.path.join(out, "series_*.csv")))
    if not paths:
        return
    runs = [table(p) for p in paths]
    head = runs[0][0]
    ref_q = float(re.search(r"Q/\(kh\) = ([0-9.eE+-]+)", head).group(1))
    ref_i = float(re.search(r"i/h = ([0-9.eE+-]+)", head).group(1))
    last = len(paths) - 1  # the finest level

    start = os.path.join(out, "particles_start_0.csv")
    if os.path.exists(start):
        _, rows = table(start)
        fig, ax = plt.subplots(figsize=(10, 4.6))
        draw_arrangement(ax, rows, "arrangement at t = 0 (paper Fig. 19): soil held fixed, water at rest")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "sheet_pile_arrangement.png"), dpi=120)
        plt.close(fig)

    head_line, rows = table(os.path.join(out, f"particles_{last}.csv"))
    dx = float(re.search(r"dx = ([0-9.eE+-]+) m", runs[last][0]).group(1))
    h = float(re.search(r"h = ([0-9.eE+-]+) m", head_line).group(1))
    water = [r for r in rows if r["set"] == "water" and float(r["porosity"]) < 0.999]
    pile = [r for r in rows if r["set"] == "pile"]
    _, ref = table(os.path.join(out, "reference_head.csv"))
    rx, ry, rh = col(ref, "x_m"), col(ref, "y_m"), col(ref, "head_per_h")
    xs, ys = np.unique(rx), np.unique(ry)
    grid = np.full((len(ys), len(xs)), np.nan)
    grid[np.searchsorted(ys, ry), np.searchsorted(xs, rx)] = rh
    levels = np.linspace(0.05, 0.95, 10)

    fig, ax = plt.subplots(figsize=(10, 4))
    wx, wy = col(water, "x_m"), col(water, "y_m")
    wh = col(water, "head_m") / h
    inside = wy < 0.16
    tri = mtri.Triangulation(wx[inside], wy[inside])
    # drop triangles that span the pile (the pile's faces at x = 0.28 and 0.30 above its tip)
    cx = wx[inside][tri.triangles].mean(axis=1)
    cy = wy[inside][tri.triangles].mean(axis=1)
    span = np.ptp(wx[inside][tri.triangles], axis=1)
    tri.set_mask(((cx > 0.28 - dx / 2) & (cx < 0.30 + dx / 2) & (cy > 0.13 - dx / 2)) | (span > 3 * dx))
    cs = ax.tricontourf(tri, wh[inside], levels=np.linspace(0, 1, 21), cmap="viridis", extend="both")
    fig.colorbar(cs, ax=ax, label="SPH total head / h")
    ax.contour(xs, ys, grid, levels=levels, colors="w", linewidths=1.0)
    ax.plot([], [], "w-", label="independent steady solution (head / h = 0.05 ... 0.95)")
    if pile:
        ax.scatter(col(pile, "x_m"), col(pile, "y_m"), s=6, c="k", marker="s", label="pile")
    ax.set_ylim(0, 0.17)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"total head in the soil at the end, dx = {dx} m: SPH (colour) and reference (white lines)")
    ax.legend(fontsize=8, loc="lower left", facecolor="0.7")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sheet_pile_head.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(10, 4))
    n = col(water, "porosity")
    qx, qy = n * col(water, "vx_m_per_s"), n * col(water, "vy_m_per_s")
    q = np.hypot(qx, qy)
    q_safe = np.where(q > 0, q, 1.0)
    # arrows of one length (the direction), coloured by the speed on a log scale: the tip's speed is singular
    qv = ax.quiver(wx, wy, qx / q_safe, qy / q_safe, np.log10(np.maximum(q, 1e-7)), cmap="plasma",
                   scale_units="xy", angles="xy", scale=1.0 / (0.8 * dx), width=0.002)
    fig.colorbar(qv, ax=ax, label="log10 |n (v_w - v_s)| [m/s]")
    if pile:
        ax.scatter(col(pile, "x_m"), col(pile, "y_m"), s=6, c="k", marker="s")
    ax.set_ylim(0, 0.17)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"direction of the Darcy velocity at the end, dx = {dx} m (paper Fig. 21)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sheet_pile_velocity.png"), dpi=120)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for head_k, series in runs:
        t = col(series, "t_s")
        keep = t > 0
        lab = "dx = " + re.search(r"dx = ([0-9.eE+-]+) m", head_k).group(1) + " m"
        a1.plot(t[keep], col(series, "Q_over_kh")[keep], ".-", ms=3, label="SPH under the pile, " + lab)
        a2.plot(t[keep], col(series, "i_over_h_per_m")[keep], ".-", ms=3, label="SPH in the prism, " + lab)
    for ax, ref_v, unit, name in ((a1, ref_q, "", "Q / (k h)"), (a2, ref_i, " 1/m", "i / h [1/m]")):
        ax.axhline(ref_v, color="k", ls="--", label=f"reference {ref_v:.4g}{unit}")
        ax.axhspan(0.9 * ref_v, 1.1 * ref_v, color="0.88", label="±10 %")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(name)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sheet_pile_series.png"), dpi=120)
    plt.close(fig)

    runs = sorted(glob.glob(os.path.join(out, "heave_*.csv")))
    for path in runs:
        coupled(out, path, path[path.rindex("_") + 1:-4])
    if len(runs) > 1:
        onset(out, runs)


def onset(out, runs):
    """Every coupled run's surface rise within D of the pile (at the end and the largest over the run) against
    Terzaghi's factor of safety F = i_c / i_prism: where the head sweep brackets the onset of heave."""
    fig, ax = plt.subplots(figsize=(6, 4))
    marks = {"coupled": ("tab:red", "o"), "control": ("tab:green", "s"), "sweep": ("tab:blue", "D")}
    seen = set()
    for path in runs:
        head, rows = table(path)
        kind = head.lstrip("# ").split(" run")[0]
        F = float(re.search(r"F = ([0-9.eE+-]+)\)", head).group(1))
        dx = float(re.search(r"dx = ([0-9.eE+-]+) m", head).group(1))
        rise = col(rows, "rise_near_m") / dx
        color, marker = marks.get(kind, ("k", "x"))
        ax.plot([F], [max(rise[-1], 1e-3)], marker=marker, color=color, ls="none",
                label=f"{kind} run, rise at the end" if kind not in seen else None)
        ax.plot([F], [max(rise.max(), 1e-3)], marker=marker, mfc="none", color=color, ls="none")
        seen.add(kind)
    ax.axvline(1.0, color="k", lw=0.8, label="Terzaghi: F = 1")
    ax.axhline(1.0, color="k", ls="--", lw=0.8, label="dx (heave criterion)")
    ax.axhline(0.2, color="k", ls=":", lw=0.8, label="0.2 dx (control criterion)")
    ax.set_yscale("log")
    ax.set_xlabel("Terzaghi factor of safety F = i_c / i_prism")
    ax.set_ylabel("surface rise within D of the pile / dx (open: largest)")
    ax.set_title("onset of heave")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sheet_pile_onset.png"), dpi=120)
    plt.close(fig)


def coupled(out, path, k):
    """The coupled run k: surface rise against time, the soil at the snapshot times (paper Fig. 20), and at the
    end the soil coloured by its net maximum shear strain (Fig. 22) and by its accumulated plastic shear strain, and
    the water's velocity (Fig. 21)."""
    head, rows = table(path)
    tag = head.lstrip("# ").split(", dx")[0]
    dx = float(re.search(r"dx = ([0-9.eE+-]+) m", head).group(1))
    t = col(rows, "t_s")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, col(rows, "rise_near_m") / dx, label="largest rise within D of the pile")
    ax.plot(t, col(rows, "rise_far_m") / dx, label="largest rise beyond 3D")
    ax.plot(t, col(rows, "rise_upstream_m") / dx, label="mean rise upstream")
    ax.axhline(1.0, color="k", ls="--", lw=0.8, label="dx (heave criterion)")
    ax.axhline(0.2, color="k", ls=":", lw=0.8, label="0.2 dx (control criterion)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("surface rise / dx")
    ax.set_title(tag)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"sheet_pile_coupled_{k}_rise.png"), dpi=120)
    plt.close(fig)

    snaps = sorted(glob.glob(os.path.join(out, f"coupled_{k}_t*.csv")))
    if snaps:
        fig, axes = plt.subplots(len(snaps), 1, figsize=(8, 1.9 * len(snaps)), squeeze=False)
        for ax, sp in zip(axes[:, 0], snaps):
            sh, srows = table(sp)
            soil = [r for r in srows if r["set"] == "soil"]
            pile = [r for r in srows if r["set"] == "pile"]
            ax.scatter(col(soil, "x_m"), col(soil, "y_m"), s=5, c=col(soil, "plastic_strain"), cmap="magma_r",
                       vmin=0, marker="s")
            ax.scatter(col(pile, "x_m"), col(pile, "y_m"), s=5, c="k", marker="s")
            ax.axhline(0.16, color="0.5", lw=0.6)
            ax.set_xlim(0.1, 0.5)
            ax.set_ylim(0.05, 0.22)
            ax.set_aspect("equal")
            ax.set_title("t = {:.2f} s".format(float(re.search(r"t = ([0-9.eE+-]+) s", sh).group(1))), fontsize=9)
        axes[-1, 0].set_xlabel("x [m]")
        fig.suptitle(tag + ": soil near the pile (grey line: initial surface)", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"sheet_pile_coupled_{k}_heave.png"), dpi=120)
        plt.close(fig)

    end = os.path.join(out, f"coupled_{k}_end.csv")
    if os.path.exists(end):
        _, erows = table(end)
        soil = [r for r in erows if r["set"] == "soil"]
        water = [r for r in erows if r["set"] == "water"]
        pile = [r for r in erows if r["set"] == "pile"]
        fig, (a0, a1, a2) = plt.subplots(3, 1, figsize=(10, 10.5))
        net = col(soil, "max_shear_strain") if soil and "max_shear_strain" in soil[0] else np.array([])
        if np.isfinite(net).any():
            sc = a0.scatter(col(soil, "x_m"), col(soil, "y_m"), s=8, c=net, cmap="magma_r", vmin=0,
                            vmax=np.nanpercentile(net, 99), marker="s")
            fig.colorbar(sc, ax=a0, label="net maximum shear strain (clipped at its 99th percentile)")
            a0.set_title(tag + ": maximum shear strain of the net movement since the start (paper Fig. 22)",
                         fontsize=10)
        else:
            a0.set_title(tag + ": no net maximum shear strain in this file", fontsize=10)
        sc = a1.scatter(col(soil, "x_m"), col(soil, "y_m"), s=8, c=col(soil, "plastic_strain"), cmap="magma_r",
                        vmin=0, marker="s")
        fig.colorbar(sc, ax=a1, label="accumulated plastic shear strain")
        a1.set_title("accumulated plastic shear strain at the end", fontsize=10)
        wx, wy = col(water, "x_m"), col(water, "y_m")
        vx, vy = col(water, "vx_m_per_s"), col(water, "vy_m_per_s")
        v = np.hypot(vx, vy)
        v_safe = np.where(v > 0, v, 1.0)
        qv = a2.quiver(wx, wy, vx / v_safe, vy / v_safe, np.log10(np.maximum(v, 1e-7)), cmap="plasma",
                       scale_units="xy", angles="xy", scale=1.0 / (0.8 * dx), width=0.0015)
        fig.colorbar(qv, ax=a2, label="log10 |v_w| [m/s]")
        a2.set_title("water velocity direction at the end (paper Fig. 21)", fontsize=10)
        for ax in (a0, a1, a2):
            ax.scatter(col(pile, "x_m"), col(pile, "y_m"), s=5, c="k", marker="s")
            ax.set_aspect("equal")
            ax.set_xlim(0, 0.58)
            ax.set_ylim(0, 0.25)
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"sheet_pile_coupled_{k}_end.png"), dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
