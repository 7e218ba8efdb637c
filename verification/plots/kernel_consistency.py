"""Figures of the kernel_consistency case: kernel profiles (with the paper's misprinted Eq. 4) and lattice sums.

Usage: python3 kernel_consistency.py <out_dir>; reads kernel_profiles.csv and lattice_sums.csv from <out_dir>
and writes kernel_profiles.png and lattice_sums.png there.
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "cubic_spline": dict(color="tab:blue", label="cubic spline (M4)"),
    "wendland_c2": dict(color="tab:green", label="Wendland C2"),
    "paper_eq4_misprint": dict(color="tab:red", ls="--", label="paper Eq. 4 as printed"),
}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def profiles(out):
    rows = read(out / "kernel_profiles.csv")
    data = defaultdict(lambda: ([], [], []))
    for r in rows:
        q, w, d = data[(r["kernel"], int(r["dim"]))]
        q.append(float(r["q"]))
        w.append(float(r["W_hD"]))
        d.append(float(r["dWdq_hD"]))
    dims = sorted({d for _, d in data})
    fig, axes = plt.subplots(2, len(dims), figsize=(4.2 * len(dims), 6.5), squeeze=False)
    for c, dim in enumerate(dims):
        for kernel in STYLE:
            if (kernel, dim) not in data:
                continue
            q, w, d = data[(kernel, dim)]
            axes[0][c].plot(q, w, **STYLE[kernel])
            if kernel != "paper_eq4_misprint":  # the misprint has the correct derivative on q < 1
                axes[1][c].plot(q, d, **STYLE[kernel])
        axes[0][c].set_title(f"{dim}-D")
        axes[0][c].set_ylabel(r"$h^D\,W$")
        axes[1][c].set_ylabel(r"$h^D\,dW/dq$")
        axes[1][c].set_xlabel(r"$q = r/h$")
        for a in (axes[0][c], axes[1][c]):
            for knot in (1.0, 2.0):
                a.axvline(knot, color="0.6", lw=0.6, ls=":")
            a.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Kernel profiles; the printed Eq. 4 jumps at q = 1 and integrates to ~2.7 (see the report)")
    fig.tight_layout()
    fig.savefig(out / "kernel_profiles.png", dpi=120)
    plt.close(fig)


def lattice(out):
    rows = read(out / "lattice_sums.csv")
    dims = sorted({int(r["dim"]) for r in rows})
    kernels = sorted({r["kernel"] for r in rows})
    fig, axes = plt.subplots(2, len(dims), figsize=(4.2 * len(dims), 6.5), squeeze=False)
    for c, dim in enumerate(dims):
        for kernel in kernels:
            for kind, ls, mk in (("regular", "-", "o"), ("perturbed", "--", "s")):
                sel = [r for r in rows if int(r["dim"]) == dim and r["kernel"] == kernel and r["lattice"] == kind]
                x = [float(r["h_over_dd"]) for r in sel]
                col = STYLE[kernel]["color"]
                lab = f"{STYLE[kernel]['label']}, {kind}"
                axes[0][c].semilogy(x, [float(r["pu_max"]) for r in sel], ls=ls, marker=mk, color=col, label=lab)
                axes[1][c].semilogy(x, [float(r["moment_max"]) for r in sel], ls=ls, marker=mk, color=col, label=lab)
        axes[0][c].axhline(0.01, color="k", lw=0.8, ls=":", label="1 % (regular-lattice tolerance)")
        axes[0][c].set_title(f"{dim}-D")
        axes[0][c].set_ylabel(r"max $|\sum_j V_j W_{ij} - 1|$")
        axes[1][c].set_ylabel(r"max $|\sum_j V_j (x_j-x_i)\otimes\nabla W_{ij} - I|$")
        axes[1][c].set_xlabel(r"$h/\Delta d$")
        for a in (axes[0][c], axes[1][c]):
            a.grid(alpha=0.3, which="both")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Discrete kernel moments at interior particles (perturbed: ±0.1 Δd, worst over particles and seeds)")
    fig.tight_layout()
    fig.savefig(out / "lattice_sums.png", dpi=120)
    plt.close(fig)


def main():
    out = Path(sys.argv[1])
    profiles(out)
    lattice(out)


if __name__ == "__main__":
    main()
