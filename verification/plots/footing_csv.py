"""Shared by bearing_capacity_clay.py and bearing_capacity_sand.py: reading the CSV files the footing cases
write (one '#' header line with "key = value unit" items, then a CSV table) and drawing their particles."""
import csv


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
