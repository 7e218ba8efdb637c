"""Figures of falling_head (paper Figs. 9-11): q against i, k_sph against time (with the kernel study's runs, if
any, dotted), mean k_sph against the input k, h(t) against Darcy's exponential decay, and the final particles
coloured by pore pressure."""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from series_csv import read  # noqa: E402


def main(out):
    runs = [read(p) for p in sorted(glob.glob(os.path.join(out, "series_*.csv")))]
    if not runs:
        return
    skip = 0.1  # s, as the case file's check.skip
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    (ax_qi, ax_kt), (ax_kk, ax_h) = axes
    kin, kmean, kcount = [], [], []
    for meta, c in runs:
        k, L = meta["k"], meta["L"]
        rate = 1.0 + meta["W_s"] / meta["W_t"]
        keep = [j for j, t in enumerate(c["t_s"]) if t >= skip]
        t = [c["t_s"][j] for j in keep]
        i = [c["i"][j] for j in keep]
        q = [c["q_m_per_s"][j] * 100 for j in keep]
        ksph = [c["k_sph_m_per_s"][j] * 100 for j in keep]
        label = f"k = {k * 100:g} cm/s, h0 = {meta.get('h0', c['h_m'][0]):g} m"
        ax_qi.plot(i, q, "o", ms=3, label=label)
        ax_qi.plot([0, max(i)], [0, k * 100 * max(i)], "k-", lw=0.8)
        ax_kt.plot(t, ksph, "-", lw=1, label=label)
        ax_kt.axhline(k * 100, color="k", lw=0.6, ls="--")
        h0 = c["h_m"][0]
        ax_h.plot(c["t_s"], [h / h0 for h in c["h_m"]], "-", lw=1, label=label + " (SPH)")
        ax_h.plot(c["t_s"], [math.exp(-rate * k * tt / L) for tt in c["t_s"]], "k--", lw=0.8)
        if k * 100 not in kin:  # one mean k_sph per k, over the output times of all its heads
            kin.append(k * 100)
            kmean.append(0.0)
            kcount.append(0)
        n = kin.index(k * 100)
        kmean[n] += sum(ksph) / len(ksph)
        kcount[n] += 1
    ax_qi.set_xlim(left=0)
    ax_qi.set_ylim(bottom=0)
    ax_qi.set_xlabel("hydraulic gradient i = h / L")
    ax_qi.set_ylabel("Darcy flux q = n v_pore [cm/s]")
    ax_qi.set_title("q against i (lines: q = k i)")
    ax_qi.legend(fontsize=8)
    for path in sorted(glob.glob(os.path.join(out, "study_series_*.csv"))):  # the kernel study (not checked)
        meta, c = read(path)
        keep = [j for j, t in enumerate(c["t_s"]) if t >= skip]
        ax_kt.plot([c["t_s"][j] for j in keep], [c["k_sph_m_per_s"][j] * 100 for j in keep], ":", lw=1.2,
                   label=f"k = {meta['k'] * 100:g} cm/s, h0 = {meta['h0']:g} m, kernel study (h = {meta['h_over_dx']:g} dx; "
                   "reported)")
    ax_kt.set_xlabel("t [s]")
    ax_kt.set_ylabel("k_sph = q / i [cm/s]")
    ax_kt.set_title("k_sph at the output times (dashed: input k)")
    ax_kt.legend(fontsize=8)
    kmean = [m / n for m, n in zip(kmean, kcount)]
    top = max(kin) * 1.2
    ax_kk.plot([0, top], [0, top], "k-", lw=0.8, label="k_sph = k")
    ax_kk.plot(kin, kmean, "o", label="SPH, mean over t")
    ax_kk.set_xlabel("input k [cm/s]")
    ax_kk.set_ylabel("k_sph [cm/s]")
    ax_kk.set_title("mean k_sph against the input")
    ax_kk.legend(fontsize=8)
    ax_h.set_yscale("log")
    ax_h.set_xlabel("t [s]")
    ax_h.set_ylabel("h / h0")
    ax_h.set_title("head against Darcy (dashed: h0 exp(-(1 + Ws/Wt) k t / L))")
    ax_h.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "falling_head_darcy.png"), dpi=120)

    paths = sorted(glob.glob(os.path.join(out, "particles_*.csv")))
    if paths:
        with open(paths[-1]) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        water = [r for r in rows if r["set"] == "water"]
        soil = [r for r in rows if r["set"] == "soil"]
        fig, ax = plt.subplots(figsize=(6, 8))
        sc = ax.scatter([float(r["x_m"]) for r in water], [float(r["y_m"]) for r in water],
                        c=[float(r["p_Pa"]) / 1e3 for r in water], s=4, cmap="viridis")
        ax.scatter([float(r["x_m"]) for r in soil], [float(r["y_m"]) for r in soil], s=2, c="saddlebrown",
                   marker="s", alpha=0.4, label="soil")
        fig.colorbar(sc, ax=ax, label="pore pressure [kPa]")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title("final state: water coloured by pressure, soil (brown)")
        ax.legend(fontsize=8, loc="upper right")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "falling_head_particles.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
