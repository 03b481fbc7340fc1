"""The summary CSV every validation script writes: case,metric,value,target,pass.

write_summary(path, rows) takes rows (case, metric, value, target, ok): a float value or
target is written %.6g, anything else as it is (a target of None, "" or NaN is left empty);
ok is a bool (true/false) or a string written as it is.

read_probes(path) reads a run's NAME_probes.csv into {column header: numpy array}."""
import csv
import math


def _cell(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    return "%.6g" % x if isinstance(x, float) else x


def write_summary(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "metric", "value", "target", "pass"])
        for case, metric, value, target, ok in rows:
            w.writerow([case, metric, _cell(value), _cell(target),
                        ok if isinstance(ok, str) else ("true" if ok else "false")])


def read_probes(path):
    import numpy as np
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(rows[0])}
