"""Figures of simple_shear: tau-gamma curves (paper Figs. 3-4) and stress paths with the D-P line (Fig. 5)."""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        head = f.readline().strip("# \n")
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return head, {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(out):
    runs = [read(p) for p in sorted(glob.glob(os.path.join(out, "run*.csv")))]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for head, d in runs:
        label = head.replace("simple shear, ", "").replace(", central-area averages", "")
        a1.plot(d["nominal_gamma"], [t / 1e3 for t in d["tau_Pa"]], label=label)
        a2.plot([-i / 1e3 for i in d["I1_Pa"]], [s / 1e3 for s in d["sqrtJ2_Pa"]], ".", ms=2, label=label)
    a1.set_xlabel(r"nominal shear strain $V t / H$")
    a1.set_ylabel(r"$\tau_{xy}$ (central area) [kPa]")
    a1.legend(fontsize=8)
    a1.set_title("shear stress against strain")
    line_path = os.path.join(out, "dp_line.csv")
    if os.path.exists(line_path):
        _, line = read(line_path)
        a2.plot([-i / 1e3 for i in line["I1_Pa"]], [s / 1e3 for s in line["sqrtJ2_Pa"]], "k--", lw=1,
                label="D-P failure line (input c, phi)")
    a2.set_xlabel(r"$-I_1$ [kPa]")
    a2.set_ylabel(r"$\sqrt{J_2}$ [kPa]")
    a2.set_title("stress paths")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "simple_shear.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
