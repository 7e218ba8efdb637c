"""Shared by falling_head.py and consolidation.py: reading the series CSV files the soil-water cases write (one '#'
header line with "key = value unit" items, then a CSV table of numbers)."""
import csv


def read(path):
    """The header's numbers by key and the table's columns (lists of floats) by name. A header item with several
    '=' ("u0 = B q = 16455 Pa") takes its last value; an item whose value is not a number is left out."""
    with open(path) as f:
        head = f.readline()
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    meta = {}
    for part in head.split(",")[1:]:
        if "=" in part:
            key, value = part.split("=")[0], part.split("=")[-1]
            try:
                meta[key.strip()] = float(value.strip().split()[0])
            except ValueError:
                pass
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    return meta, cols
