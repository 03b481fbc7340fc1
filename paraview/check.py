"""Check an SPH time series (<name>.xdmf over HDF5 snapshots) the way ParaView reads it.

Opens the series with both of ParaView's XDMF readers (the legacy "XDMF Reader" and
"Xdmf3ReaderS"), and for each: the number of time steps, strictly increasing times, and at the
first and last time (and at the first time with particles, when the series starts empty, as
an emitter's does) the number of points against the series' own count, one Polyvertex cell
per point, the expected point arrays, and that points and every array value are finite. A
step the series declares empty (Dimensions "0 ...") may have no points and no arrays; a
series with no particle at any step fails. Prints a summary; exits 1 on any
failure (naming it), 2 on bad arguments.

    xvfb-run -a pvpython paraview/check.py out/dam_break_3d.xdmf --steps 3 \
        --arrays velocity,density,pressure,mass,id [--points 1000]

The helpers below (series parsing, opening, fetching a time) are shared by render.py and
surface.py, which import this file.
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

VTK_VERTEX = 1
VTK_POLY_VERTEX = 2


class CheckError(Exception):
    pass


def series_entries(xdmf):
    """[(step, time, h5 path), ...] from the temporal collection, in file order.

    The step is the numeric suffix of the grid name (<name>_<step>), the h5 path the file
    behind the geometry DataItem, resolved against the xdmf's directory."""
    root = ET.parse(xdmf).getroot()
    base = os.path.dirname(os.path.abspath(xdmf))
    out = []
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        name = grid.get("Name", "")
        tail = name.rsplit("_", 1)[-1]
        step = int(tail) if tail.isdigit() else len(out)
        t = grid.find("Time")
        time = float(t.get("Value")) if t is not None else float(len(out))
        item = grid.find("Geometry/DataItem")
        h5 = None
        if item is not None and item.text and ":" in item.text:
            h5 = os.path.join(base, item.text.strip().split(":", 1)[0])
        out.append((step, time, h5))
    return out


def series_counts(xdmf):
    """The number of particles of each series entry, in file order: the first dimension of
    the geometry DataItem (None when it cannot be read)."""
    root = ET.parse(xdmf).getroot()
    out = []
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        item = grid.find("Geometry/DataItem")
        dims = (item.get("Dimensions") or "").split() if item is not None else []
        out.append(int(dims[0]) if dims and dims[0].isdigit() else None)
    return out


def pick_entry(xdmf, step):
    """The series entry for a simulation step; step < 0 counts from the end (-1 = last)."""
    entries = series_entries(xdmf)
    if not entries:
        raise CheckError("%s: no snapshots in the series" % xdmf)
    if step < 0:
        if -step > len(entries):
            raise CheckError("%s: only %d snapshots" % (xdmf, len(entries)))
        return entries[step]
    for e in entries:
        if e[0] == step:
            return e
    raise CheckError("%s: no snapshot for step %d (steps: %s)"
                     % (xdmf, step, ", ".join(str(e[0]) for e in entries)))


def snapshot_attrs(h5):
    """Root attributes of a snapshot as Python values ({} if h5py is unavailable)."""
    try:
        import h5py
    except ImportError:
        return {}
    out = {}
    with h5py.File(h5, "r") as f:
        for k, v in f.attrs.items():
            if isinstance(v, bytes):
                v = v.decode("utf-8", "replace")
            elif hasattr(v, "shape") and v.shape == ():
                v = v.item()
            out[k] = v
    return out


def open_reader(kind, xdmf):
    """A reader proxy: kind "legacy" (XDMFReader) or "xdmf3" (Xdmf3ReaderS)."""
    from paraview import simple
    path = os.path.abspath(xdmf)
    if kind == "legacy":
        r = simple.XDMFReader(FileNames=[path])
    else:
        r = simple.Xdmf3ReaderS(FileName=[path])
    r.UpdatePipelineInformation()
    return r


def timesteps(reader):
    ts = reader.TimestepValues
    if ts is None:
        return []
    if isinstance(ts, (int, float)):
        return [float(ts)]
    return [float(t) for t in ts]


def fetch(reader, time):
    """The reader's output at `time` as a local vtkDataSet (first leaf of a multiblock)."""
    from paraview import servermanager
    reader.UpdatePipeline(time)
    data = servermanager.Fetch(reader)
    while data is not None and data.IsA("vtkMultiBlockDataSet"):
        if data.GetNumberOfBlocks() < 1:
            return None
        data = data.GetBlock(0)
    return data


def load_step(xdmf, step):
    """The snapshot of `step` (-1: the last) through the legacy XDMF reader:
    (step, time, h5 path, reader, dataset); fails when it holds no particle."""
    step, time, h5 = pick_entry(xdmf, step)
    reader = open_reader("legacy", xdmf)
    data = fetch(reader, time)
    if data is None or data.GetNumberOfPoints() == 0:
        raise CheckError("%s: step %d has no particles" % (xdmf, step))
    return step, time, h5, reader, data


def _finite(arr):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    a = vtk_to_numpy(arr)
    if a.dtype.kind == "f":
        return bool(np.all(np.isfinite(a)))
    return True


def check_time(label, reader, time, arrays, points, problems, declared=None):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    d = fetch(reader, time)
    where = "%s t=%g" % (label, time)
    if d is None:
        problems.append("%s: no data" % where)
        return None
    info = d.GetInformation()
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    if info.Has(vtkDataObject.DATA_TIME_STEP()):
        got = info.Get(vtkDataObject.DATA_TIME_STEP())
        if not math.isclose(got, time, rel_tol=1e-12, abs_tol=1e-300):
            problems.append("%s: reader delivered time %g" % (where, got))
    npts, ncells = d.GetNumberOfPoints(), d.GetNumberOfCells()
    if declared == 0 and npts == 0:
        return npts, ncells, []  # an empty step (an emitter's start): nothing more to check
    if npts == 0:
        problems.append("%s: no points" % where)
    if declared is not None and npts != declared:
        problems.append("%s: %d points, the series declares %d" % (where, npts, declared))
    if points is not None and npts != points:
        problems.append("%s: %d points, expected %d" % (where, npts, points))
    if ncells != npts:
        problems.append("%s: %d cells for %d points (one Polyvertex per particle expected)"
                        % (where, ncells, npts))
    if ncells and d.IsA("vtkUnstructuredGrid"):
        types = vtk_to_numpy(d.GetCellTypesArray())
        if not np.all((types == VTK_POLY_VERTEX) | (types == VTK_VERTEX)):
            problems.append("%s: cells other than (poly)vertex: types %s"
                            % (where, sorted(set(types.tolist()))))
    elif ncells and d.GetCellType(0) not in (VTK_POLY_VERTEX, VTK_VERTEX):
        problems.append("%s: cell type %d" % (where, d.GetCellType(0)))
    if npts and d.GetPoints() is not None and not _finite(d.GetPoints().GetData()):
        problems.append("%s: non-finite point coordinates" % where)
    pd = d.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    for a in arrays:
        if a not in names:
            problems.append("%s: point array '%s' missing (have: %s)"
                            % (where, a, ", ".join(names)))
    for i, n in enumerate(names):
        arr = pd.GetArray(i)
        if arr.GetNumberOfTuples() != npts:
            problems.append("%s: array '%s' has %d tuples for %d points"
                            % (where, n, arr.GetNumberOfTuples(), npts))
        if not _finite(arr):
            problems.append("%s: array '%s' has non-finite values" % (where, n))
    return npts, ncells, names


def check_series(xdmf, steps, arrays, points):
    problems = []
    summary = []
    if not os.path.isfile(xdmf):
        return ["%s: no such file" % xdmf], summary
    # A missing snapshot makes Xdmf3 abort the process: find it first and say which.
    entries = series_entries(xdmf)
    missing = [e[2] for e in entries if not e[2] or not os.path.isfile(e[2])]
    if missing:
        return ["%s: snapshot file %s missing" % (xdmf, m) for m in missing], summary
    summary.append("series %s: %d snapshots, steps %s" % (
        xdmf, len(entries), ", ".join(str(e[0]) for e in entries)))
    counts = series_counts(xdmf)
    if counts and all(c == 0 for c in counts):
        return ["%s: no particle at any step" % xdmf], summary
    for kind in ("legacy", "xdmf3"):
        label = "XDMFReader" if kind == "legacy" else "Xdmf3ReaderS"
        try:
            r = open_reader(kind, xdmf)
        except Exception as e:  # reader construction errors are check failures
            problems.append("%s: cannot open %s: %s" % (label, xdmf, e))
            continue
        ts = timesteps(r)
        if steps is not None and len(ts) != steps:
            problems.append("%s: %d time steps, expected %d" % (label, len(ts), steps))
        if any(b <= a for a, b in zip(ts, ts[1:])):
            problems.append("%s: times not strictly increasing: %s" % (label, ts))
        if not ts:
            problems.append("%s: no time steps" % label)
            continue
        # the series' own count per time (when the reader lists the entries' times)
        declared = dict(zip(ts, counts)) if len(counts) == len(ts) else {}
        check = set([ts[0], ts[-1]])
        if declared.get(ts[0]) == 0:  # an empty start: also the first step with particles
            check.add(next(t for t in ts if declared.get(t) != 0))
        for t in sorted(check):
            res = check_time(label, r, t, arrays, points if declared.get(t) != 0 else None,
                             problems, declared.get(t))
            if res:
                summary.append("%-12s t=%-12.6g points=%-8d cells=%-8d arrays=%s"
                               % (label, t, res[0], res[1], ",".join(res[2])))
        summary.append("%-12s %d time steps from %g to %g" % (label, len(ts), ts[0], ts[-1]))
        from paraview import simple
        simple.Delete(r)
    return problems, summary


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("xdmf")
    ap.add_argument("--steps", type=int, help="expected number of time steps")
    ap.add_argument("--points", type=int, help="expected number of points at first/last time")
    ap.add_argument("--arrays", default="", help="comma-separated point arrays that must exist")
    args = ap.parse_args(argv)
    arrays = [a for a in args.arrays.split(",") if a]
    try:
        problems, summary = check_series(args.xdmf, args.steps, arrays, args.points)
    except Exception as e:
        problems, summary = ["%s: %s: %s" % (args.xdmf, type(e).__name__, e)], []
    for line in summary:
        print(line)
    if problems:
        for p in problems:
            print("FAIL: " + p, file=sys.stderr)
        return 1
    print("OK: %s" % args.xdmf)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
