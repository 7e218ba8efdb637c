#!/usr/bin/python3
"""Check an XDMF file of particle snapshots against the HDF5 files it references.

Usage: scripts/check_xdmf.py FILE.xdmf [FILE.xdmf ...]

Parses the XML and checks its structure (Xdmf > Domain > temporal collection > one spatial collection
per step with a Time > Uniform grids with Polyvertex topology, XY/XYZ geometry and node attributes),
then opens every referenced HDF5 dataset (`file.h5:/set/field`, path relative to the XDMF file) with
h5py and checks that it exists with the declared Dimensions, NumberType and Precision, and that the
shapes agree with the topology and the attribute type. Prints every problem found; exits 1 if there
is any, 2 on a usage error, 0 otherwise. Needs numpy and h5py (Debian: python3-h5py).
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

DTYPES = {("Float", "8"): np.float64, ("Float", "4"): np.float32, ("Int", "4"): np.int32, ("Int", "8"): np.int64}
COMPONENTS = {"Scalar": {1}, "Vector": {2, 3}, "Tensor": {9}, "Tensor6": {6}}


class Checker:
    def __init__(self, xdmf_path):
        self.path = xdmf_path
        self.dir = os.path.dirname(os.path.abspath(xdmf_path))
        self.errors = []
        self.datasets = 0
        self.files = {}

    def error(self, where, message):
        self.errors.append(f"{self.path}: {where}: {message}")

    def open_h5(self, name):
        if name not in self.files:
            full = os.path.join(self.dir, name)
            try:
                self.files[name] = h5py.File(full, "r")
            except OSError as e:
                self.files[name] = None
                self.error(name, f"cannot open HDF5 file {full}: {e}")
        return self.files[name]

    def data_item(self, item, where):
        """Check one DataItem against its dataset; returns its dimensions or None."""
        if item is None:
            self.error(where, "has no DataItem")
            return None
        try:
            dims = tuple(int(d) for d in item.get("Dimensions", "").split())
        except ValueError:
            self.error(where, f"bad Dimensions '{item.get('Dimensions')}'")
            return None
        if item.get("Format") != "HDF":
            self.error(where, f"Format is '{item.get('Format')}', expected 'HDF'")
            return dims
        ref = (item.text or "").strip()
        if ":" not in ref:
            self.error(where, f"reference '{ref}' is not FILE:/DATASET")
            return dims
        name, dataset = ref.split(":", 1)  # XDMF splits at the first ':'
        f = self.open_h5(name)
        if f is None:
            return dims
        if dataset not in f:
            self.error(where, f"dataset '{dataset}' not found in {name}")
            return dims
        d = f[dataset]
        self.datasets += 1
        if tuple(d.shape) != dims:
            self.error(where, f"{ref} has shape {tuple(d.shape)}, XDMF declares {dims}")
        key = (item.get("NumberType", "Float"), item.get("Precision", "4"))
        if key not in DTYPES:
            self.error(where, f"unsupported NumberType/Precision {key}")
        elif d.dtype != DTYPES[key]:
            self.error(where, f"{ref} has type {d.dtype}, XDMF declares {key[0]} {key[1]}")
        return dims

    def grid(self, grid, where):
        topo = grid.find("Topology")
        if topo is None or topo.get("TopologyType") != "Polyvertex":
            self.error(where, "needs a Polyvertex Topology")
            return
        try:
            n = int(topo.get("NumberOfElements", ""))
        except ValueError:
            self.error(where, "Topology has no NumberOfElements")
            return
        geom = grid.find("Geometry")
        gtype = geom.get("GeometryType") if geom is not None else None
        if gtype not in ("XY", "XYZ"):
            self.error(where, f"GeometryType is '{gtype}', expected XY or XYZ")
            return
        dims = self.data_item(geom.find("DataItem"), f"{where}/Geometry")
        if dims is not None and dims != (n, len(gtype)):
            self.error(where, f"geometry Dimensions {dims}, expected ({n}, {len(gtype)})")
        for attr in grid.findall("Attribute"):
            aw = f"{where}/Attribute[{attr.get('Name')}]"
            if not attr.get("Name"):
                self.error(aw, "has no Name")
            if attr.get("Center") != "Node":
                self.error(aw, f"Center is '{attr.get('Center')}', expected Node")
            dims = self.data_item(attr.find("DataItem"), aw)
            if dims is None:
                continue
            if len(dims) not in (1, 2) or dims[0] != n:
                self.error(aw, f"Dimensions {dims} do not match {n} points")
                continue
            ncomp = 1 if len(dims) == 1 else dims[1]
            atype = attr.get("AttributeType", "Scalar")
            if atype in COMPONENTS and ncomp not in COMPONENTS[atype]:
                self.error(aw, f"AttributeType {atype} with {ncomp} components")
            if atype == "Vector" and ncomp != len(gtype):
                self.error(aw, f"Vector with {ncomp} components in a {len(gtype)}-D geometry")

    def run(self):
        try:
            root = ET.parse(self.path).getroot()
        except (ET.ParseError, OSError) as e:
            self.error("XML", str(e))
            return
        if root.tag != "Xdmf" or not root.get("Version", "").startswith("3"):
            self.error("root", f"expected <Xdmf Version=\"3...\">, found <{root.tag} Version={root.get('Version')}>")
        domain = root.find("Domain")
        series = domain.find("Grid") if domain is not None else None
        if series is None or series.get("GridType") != "Collection" or series.get("CollectionType") != "Temporal":
            self.error("Domain", "needs a temporal collection Grid")
            return
        last_time = None
        for i, step in enumerate(series.findall("Grid")):
            where = f"step {i} ({step.get('Name')})"
            if step.get("GridType") != "Collection" or step.get("CollectionType") != "Spatial":
                self.error(where, "is not a spatial collection")
            time = step.find("Time")
            try:
                t = float(time.get("Value"))
            except (AttributeError, TypeError, ValueError):
                self.error(where, "has no Time Value")
                t = None
            if t is not None and last_time is not None and t < last_time:
                self.error(where, f"time {t} is earlier than the previous step's {last_time}")
            last_time = t if t is not None else last_time
            for grid in step.findall("Grid"):
                if grid.get("GridType", "Uniform") != "Uniform":
                    self.error(where, "nested grids must be Uniform")
                    continue
                self.grid(grid, f"{where}/{grid.get('Name')}")
        self.steps = len(series.findall("Grid"))
        for f in self.files.values():
            if f is not None:
                f.close()


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    failed = False
    for path in argv[1:]:
        c = Checker(path)
        c.run()
        for e in c.errors:
            print(e)
        if c.errors:
            failed = True
        else:
            print(f"{path}: OK ({c.steps} steps, {c.datasets} datasets checked)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
