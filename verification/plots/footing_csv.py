"""Shared by bearing_capacity_clay.py and bearing_capacity_sand.py: reading the CSV files the footing cases
write (one '#' header line with "key = value unit" items, then a CSV table) and drawing their particles."""
import csv
import math

import numpy as np
from matplotlib.colors import LogNorm


def rows(path):
    """The header line and the rows (as dicts) of a footing CSV."""
    with open(path) as f:
        head = f.readline()
        data = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return head, data


def field(head, key, unit):
    """The number after "key =" in the header line, up to its unit."""
    return float(head.split(key + " =")[1].split(unit)[0].strip().rstrip(","))


def draw_particles(fig, ax, rows_, size):
    """The soil particles coloured by accumulated plastic shear strain and the footing's as black squares;
    returns the footing's rows."""
    soil = [r for r in rows_ if r["set"] == "soil"]
    foot = [r for r in rows_ if r["set"] == "footing"]
    sc = ax.scatter([float(r["x_m"]) for r in soil], [float(r["y_m"]) for r in soil],
                    c=[float(r["plastic_shear_strain"]) for r in soil], s=size, cmap="jet", vmin=0, vmax=0.2,
                    rasterized=True)
    ax.scatter([float(r["x_m"]) for r in foot], [float(r["y_m"]) for r in foot], s=1.5 * size, c="k", marker="s")
    fig.colorbar(sc, ax=ax, label=r"accumulated plastic shear strain $\varepsilon_p^s$")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return foot


def draw_velocity(fig, ax, rows_, B, dx):
    """The soil's velocity relative to the footing's speed V near the footing, as arrows of length
    0.9 min(|v|/V, 1) dx (so that they do not overlap) coloured by |v|/V on a log scale (the squeezed-out edges
    run at tens of V). In the exact rough-footing mechanisms the soil under the footing moves with it (|v|/V = 1,
    straight down)."""
    soil = [r for r in rows_ if r["set"] == "soil"]
    foot = [r for r in rows_ if r["set"] == "footing"]
    V = math.hypot(float(foot[0]["vx_m_s"]), float(foot[0]["vy_m_s"]))
    xc = sum(float(r["x_m"]) for r in foot) / len(foot)
    base = min(float(r["y_m"]) for r in foot) - dx / 2
    x = np.array([float(r["x_m"]) for r in soil])
    y = np.array([float(r["y_m"]) for r in soil])
    u = np.array([float(r["vx_m_s"]) for r in soil]) / V
    w = np.array([float(r["vy_m_s"]) for r in soil]) / V
    near = (np.abs(x - xc) < 2.5 * B) & (y > base - 1.5 * B)
    x, y, u, w = x[near], y[near], u[near], w[near]
    speed = np.hypot(u, w)
    scale = 0.9 * np.minimum(speed, 1.0) / np.maximum(speed, 1e-12) * dx  # length 0.9 min(|v|/V, 1) dx
    q = ax.quiver(x, y, u * scale, w * scale, np.clip(speed, 0.1, 30.0), angles="xy", scale_units="xy", scale=1.0,
                  width=0.002, cmap="viridis", norm=LogNorm(vmin=0.1, vmax=30.0))
    ax.scatter([float(r["x_m"]) for r in foot], [float(r["y_m"]) for r in foot], s=6, c="k", marker="s")
    fig.colorbar(q, ax=ax, label=r"$|v| / V$ (arrow length: 0.9 min($|v|/V$, 1) $\Delta d$)")
    ax.set_xlim(xc - 2.5 * B, xc + 2.5 * B)
    ax.set_ylim(base - 1.5 * B, base + 0.3 * B)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
