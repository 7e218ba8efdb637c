"""Figures of consolidation: degree of consolidation against the time factor (SPH from the settlement, Terzaghi's
step-load curve and the reference with the load ramp), the base's excess pore pressure against T, the isochrones
u/u0 against depth at the checked time factors, and the settlement against time; and each row's vertical strain at
the end of the run against the reference's (consolidation_profile.png)."""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from series_csv import read  # noqa: E402


def main(out):
    series = sorted(glob.glob(os.path.join(out, "series_*.csv")))
    if not series:
        return
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    (ax_U, ax_u), (ax_iso, ax_s) = axes
    styles = ["o", "s", "^"]
    for k, path in enumerate(series):
        meta, c = read(path)
        dx, start = meta["dx"], meta["start"]
        T = c["T_s"] if "T_s" in c else c["T"]
        keep = [j for j, t in enumerate(c["t_s"]) if t > 0.0]
        Tk = [T[j] for j in keep]
        mark = styles[k % len(styles)]
        ax_U.plot(Tk, [c["U_sph"][j] for j in keep], mark, ms=3, mfc="none", label=f"SPH, dx = {dx:g} m")
        ax_u.plot(Tk, [c["u_base_Pa"][j] / 1e3 for j in keep], mark, ms=3, mfc="none", label=f"SPH, dx = {dx:g} m")
        ax_s.plot([c["t_s"][j] for j in keep], [1e3 * c["settlement_m"][j] for j in keep], mark, ms=3, mfc="none",
                  label=f"SPH, dx = {dx:g} m")
        if k == 0:
            ax_U.plot(Tk, [c["U_ref"][j] for j in keep], "k-", lw=1.2, label="reference (load ramp)")
            ax_U.plot(Tk, [c["U_step"][j] for j in keep], "k--", lw=0.8, label="Terzaghi, step load")
            ax_u.plot(Tk, [c["u_base_ref_Pa"][j] / 1e3 for j in keep], "k-", lw=1.2, label="reference")
            ax_s.plot([c["t_s"][j] for j in keep], [1e3 * c["settlement_ref_m"][j] for j in keep], "k-", lw=1.2,
                      label=f"reference (depth {dx / 2:g} m)")
            t_start = start * meta["c_v"] / meta["H"] ** 2
            for ax in (ax_U, ax_u):
                ax.axvline(t_start, color="0.6", lw=0.8, ls=":")
    ax_U.set_xscale("log")
    ax_U.set_ylim(-0.3, 1.05)
    ax_U.set_xlabel("time factor T = c_v t / H^2")
    ax_U.set_ylabel("degree of consolidation U")
    ax_U.set_title("U from the settlement (dotted: checks start)")
    ax_U.legend(fontsize=8)
    ax_u.set_xlabel("T")
    ax_u.set_ylabel("excess pore pressure at the base [kPa]")
    ax_u.set_title("base of the layer (impermeable)")
    ax_u.legend(fontsize=8)
    ax_s.set_xlabel("t [s]")
    ax_s.set_ylabel("settlement of the top row [mm]")
    ax_s.legend(fontsize=8)
    for k, path in enumerate(sorted(glob.glob(os.path.join(out, "isochrones_*.csv")))):
        _, c = read(path)
        for j, Tv in enumerate(sorted(set(c["T"]))):
            rows = [i for i, x in enumerate(c["T"]) if x == Tv]
            z = [c["z_over_H"][i] for i in rows]
            color = f"C{j}"
            ax_iso.plot([c["u_over_u0"][i] for i in rows], z, styles[k % len(styles)], ms=3, mfc="none", color=color)
            if k == 0:
                ax_iso.plot([c["u_ref_over_u0"][i] for i in rows], z, "-", color=color, lw=1.2, label=f"T = {Tv:g}")
    ax_iso.invert_yaxis()
    ax_iso.set_xlabel("u / u0")
    ax_iso.set_ylabel("depth z / H")
    ax_iso.set_title("isochrones: lines reference, markers SPH")
    ax_iso.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "consolidation.png"), dpi=110)
    profiles = sorted(glob.glob(os.path.join(out, "profile_*.csv")))
    if profiles:
        fig, ax = plt.subplots(figsize=(5.5, 6))
        for k, path in enumerate(profiles):
            meta, c = read(path)
            rows = range(len(c["z_m"]) - 1)  # the base row has no row below it
            z = [c["z_m"][i] for i in rows]
            ax.plot([c["strain"][i] for i in rows], z, styles[k % len(styles)], ms=3, mfc="none",
                    label=f"SPH, dx = {meta['dx']:g} m")
            ax.plot([c["strain_ref"][i] for i in rows], z, "-", color=f"C{k}", lw=1.0,
                    label=f"reference, dx = {meta['dx']:g} m")
        ax.invert_yaxis()
        ax.set_xlabel("vertical strain between a row and the next below")
        ax.set_ylabel("depth z [m]")
        ax.set_title(f"strain profile at the end (t = {meta['t']:g} s)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "consolidation_profile.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
