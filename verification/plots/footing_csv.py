"""Reading the CSV files the footing cases write (shared by bearing_capacity_clay.py and
bearing_capacity_sand.py): one '#' header line with "key = value unit" items, then a CSV table."""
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
