"""Figures of the approximation_convergence case: error against particle spacing, per kernel and dimension.

Usage: python3 approximation_convergence.py <out_dir>; reads convergence.csv and orders.csv from <out_dir> and
writes convergence_<kernel>.png there (log-log error vs dd, slope-2 reference, observed orders in the legend).
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

VARIANTS = {
    "plain_sum": dict(color="tab:orange", marker="o", ls="--", label="plain sum"),
    "shepard": dict(color="tab:blue", marker="o", ls="-", label="Shepard"),
    "plain_gradient": dict(color="tab:red", marker="s", ls="--", label="plain gradient"),
    "corrected_gradient": dict(color="tab:green", marker="s", ls="-", label="Bonet-Lok gradient"),
}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    out = Path(sys.argv[1])
    rows = read(out / "convergence.csv")
    orders = {(r["kernel"], int(r["dim"]), r["variant"]): float(r["observed_order"]) for r in read(out / "orders.csv")}
    for kernel in sorted({r["kernel"] for r in rows}):
        dims = sorted({int(r["dim"]) for r in rows if r["kernel"] == kernel})
        fig, axes = plt.subplots(1, len(dims), figsize=(4.6 * len(dims), 4.4), squeeze=False)
        for c, dim in enumerate(dims):
            ax = axes[0][c]
            sel = [r for r in rows if r["kernel"] == kernel and int(r["dim"]) == dim]
            for v, style in VARIANTS.items():
                pts = sorted((float(r["dd"]), float(r["err_max"])) for r in sel if r["variant"] == v)
                if not pts:
                    continue
                dd, err = zip(*pts)
                p = orders.get((kernel, dim, v), float("nan"))
                ax.loglog(dd, err, label=f"{style['label']} (order {p:.2f})",
                          **{k: s for k, s in style.items() if k != "label"})
            ref = sorted((float(r["dd"]), float(r["err_max"])) for r in sel if r["variant"] == "shepard")
            if ref:
                d0, e0 = ref[-1]
                dd = [d for d, _ in ref]
                ax.loglog(dd, [0.5 * e0 * (d / d0) ** 2 for d in dd], color="k", lw=0.8, ls=":", label="slope 2")
            ax.set_title(f"{kernel}, {dim}-D, h/Δd fixed")
            ax.set_xlabel(r"$\Delta d$ / L")
            ax.set_ylabel("max error over the box (f: abs., ∇f: /k)")
            levels = sorted({(float(r["dd"]), int(r["n_per_axis"])) for r in sel})
            ax.set_xticks([d for d, _ in levels])
            ax.set_xticklabels([f"1/{n}" for _, n in levels], fontsize=8)
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / f"convergence_{kernel}.png", dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()
