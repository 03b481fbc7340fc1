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
        --arrays velocity,density,pressure,mass,id [--points 1000] \
        [--solid-bounds 0:0,1.6,0,0.4,0,0.8 --solid-bounds 1:...]

A series with solids (each time step a spatial collection of the particles and the solids'
grid, io/solids.h) is also checked at its last time: the solids' grid is in both readers'
output with the series' cell count, triangles or segments, finite points, and with
--solid-bounds the bounds of each solid id's cells against the given numbers. With moving
solids (each time step its own solids file), --solid-moved ID:dx,dy[,dz] checks that solid
ID's bounds at the last time are those at the first moved by (dx, dy, dz).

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


def _time_grids(xdmf):
    """[(grid, particle grid), ...]: each time step of the temporal collection, in file
    order, with its particles' Uniform grid (the step itself, or the Polyvertex grid of a
    spatial collection of particles + solids)."""
    root = ET.parse(xdmf).getroot()
    out = []
    for coll in root.iter("Grid"):
        if coll.get("CollectionType") != "Temporal":
            continue
        for grid in coll.findall("Grid"):
            if grid.get("GridType") == "Uniform":
                out.append((grid, grid))
            elif grid.get("CollectionType") == "Spatial":
                parts = [g for g in grid.findall("Grid")
                         if g.get("GridType") == "Uniform" and g.find("Topology") is not None
                         and g.find("Topology").get("TopologyType") == "Polyvertex"]
                if parts:
                    out.append((grid, parts[0]))
    return out


def series_entries(xdmf):
    """[(step, time, h5 path), ...] from the temporal collection, in file order.

    The step is the numeric suffix of the time step's grid name (<name>_<step>), the h5 path
    the file behind the particles' geometry DataItem, resolved against the xdmf's
    directory."""
    base = os.path.dirname(os.path.abspath(xdmf))
    out = []
    for grid, part in _time_grids(xdmf):
        name = grid.get("Name", "")
        tail = name.rsplit("_", 1)[-1]
        step = int(tail) if tail.isdigit() else len(out)
        t = grid.find("Time")
        time = float(t.get("Value")) if t is not None else float(len(out))
        item = part.find("Geometry/DataItem")
        h5 = None
        if item is not None and item.text and ":" in item.text:
            h5 = os.path.join(base, item.text.strip().split(":", 1)[0])
        out.append((step, time, h5))
    return out


def series_counts(xdmf):
    """The number of particles of each series entry, in file order: the first dimension of
    the geometry DataItem (None when it cannot be read)."""
    out = []
    for _, part in _time_grids(xdmf):
        item = part.find("Geometry/DataItem")
        dims = (item.get("Dimensions") or "").split() if item is not None else []
        out.append(int(dims[0]) if dims and dims[0].isdigit() else None)
    return out


def series_solids(xdmf):
    """(h5 path, cells) of the solids' grid the time steps show (io/solids.h), or None."""
    base = os.path.dirname(os.path.abspath(xdmf))
    for grid, part in _time_grids(xdmf):
        for g in grid.findall("Grid"):
            topo = g.find("Topology")
            if g is part or topo is None or topo.get("TopologyType") == "Polyvertex":
                continue
            item = topo.find("DataItem")
            return (os.path.join(base, item.text.strip().split(":", 1)[0]),
                    int(topo.get("NumberOfElements")))
    return None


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


def leaves(data):
    """The datasets of a reader's output in order (itself when it is not composite)."""
    if data is None:
        return []
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    out = []
    it = data.NewTreeIterator()
    it.VisitOnlyLeavesOn()
    it.SkipEmptyNodesOn()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def is_solids(d):
    """Whether a dataset is the solids' grid (cells with a `solid` cell array)."""
    return d is not None and d.GetCellData().GetArray("solid") is not None


def fetch_all(reader, time):
    """The reader's output at `time` as (particles, solids) local vtkDataSets (solids None
    when the series has none)."""
    from paraview import servermanager
    reader.UpdatePipeline(time)
    data = servermanager.Fetch(reader)
    ls = leaves(data)
    parts = [d for d in ls if not is_solids(d)]
    solids = [d for d in ls if is_solids(d)]
    if data is not None and not ls and not data.IsA("vtkCompositeDataSet"):
        parts = [data]
    return (parts[0] if parts else None), (solids[0] if solids else None)


def fetch(reader, time):
    """The reader's particles at `time` as a local vtkDataSet."""
    return fetch_all(reader, time)[0]


def local_source(dataset):
    """A pipeline source holding a local copy of a dataset (the builtin session)."""
    from paraview import simple
    copy = dataset.NewInstance()
    copy.DeepCopy(dataset)
    src = simple.TrivialProducer()
    src.GetClientSideObject().SetOutput(copy)
    src.UpdatePipeline()
    return src


def particles_source(reader, time, data):
    """A source of the particles alone at `time`: the reader itself when its output holds
    nothing else, else a copy of the particles' dataset `data` (a series with solids gives
    the particles and the solids as two blocks, and a filter or representation meant for
    the particles must not see the solids)."""
    if fetch_all(reader, time)[1] is None:
        return reader
    return local_source(data)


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
    if d is None and declared == 0:
        return 0, 0, []  # an empty step beside the solids: no particle block at all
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


VTK_LINE = 3
VTK_POLY_LINE = 4  # the legacy reader makes a Polyline of two points one
VTK_TRIANGLE = 5


def solid_bounds(d):
    """{solid id: [xmin, xmax, ymin, ymax, zmin, zmax]} of the points of each id's cells."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pts = vtk_to_numpy(d.GetPoints().GetData()).astype(float)
    cells = d.GetCells()
    conn = vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    off = vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    sid = vtk_to_numpy(d.GetCellData().GetArray("solid")).astype(np.int64)
    owner = np.repeat(np.arange(off.size - 1), np.diff(off))
    out = {}
    for k in np.unique(sid):
        p = pts[conn[sid[owner] == k]]
        out[int(k)] = [v for a in range(3) for v in (float(p[:, a].min()), float(p[:, a].max()))]
    return out


def check_solids(label, reader, time, declared, expect, problems):
    """The solids' grid at `time`: present, its cell count the series' own, triangles (3D)
    or segments (2D), finite points, and per solid id the bounds `expect` gives
    ({id: [lo0, hi0, lo1, hi1(, lo2, hi2)]}, to 1e-9 of the scene's size; every id shown must
    be expected). Returns a summary line or None."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    where = "%s t=%g solids" % (label, time)
    _, d = fetch_all(reader, time)
    if d is None:
        problems.append("%s: no solids grid in the reader's output" % where)
        return None
    nc = d.GetNumberOfCells()
    if declared is not None and nc != declared:
        problems.append("%s: %d cells, the series declares %d" % (where, nc, declared))
    types = set(vtk_to_numpy(d.GetCellTypesArray()).tolist()) if nc else set()
    if not types <= {VTK_LINE, VTK_POLY_LINE, VTK_TRIANGLE} or len(types) > 1:
        problems.append("%s: cell types %s (triangles or segments expected)"
                        % (where, sorted(types)))
    if not _finite(d.GetPoints().GetData()):
        problems.append("%s: non-finite points" % where)
    got = solid_bounds(d)
    if expect:
        size = max(abs(v) for b in expect.values() for v in b) or 1.0
        for k, b in sorted(expect.items()):
            if k not in got:
                problems.append("%s: no cells of solid %d (have %s)" % (where, k, sorted(got)))
                continue
            g = got[k][:len(b)]
            if any(abs(x - y) > 1e-9 * size for x, y in zip(g, b)):
                problems.append("%s: solid %d bounds %s, the scene gives %s" % (where, k, g, b))
        extra = sorted(set(got) - set(expect))
        if extra:
            problems.append("%s: solids %s the scene does not have" % (where, extra))
    return "%-12s t=%-12.6g solids: %d cells, ids %s" % (label, time, nc, sorted(got))


def check_moved(label, reader, t0, t1, moved, problems):
    """Moving solids: each solid id's bounds at t1 are its bounds at t0 shifted by the given
    displacement ({id: [dx, dy(, dz)]}, to 1e-9 of the bounds' size). Returns a summary."""
    _, a = fetch_all(reader, t0)
    _, b = fetch_all(reader, t1)
    where = "%s t=%g..%g solids" % (label, t0, t1)
    if a is None or b is None:
        problems.append("%s: no solids grid in the reader's output" % where)
        return None
    ga, gb = solid_bounds(a), solid_bounds(b)
    for k, dx in sorted(moved.items()):
        if k not in ga or k not in gb:
            problems.append("%s: no cells of solid %d" % (where, k))
            continue
        size = max(abs(v) for v in ga[k]) or 1.0
        want = [ga[k][i] + dx[i // 2] for i in range(2 * len(dx))]
        if any(abs(x - y) > 1e-9 * size for x, y in zip(gb[k], want)):
            problems.append("%s: solid %d bounds %s at the end, %s expected (moved by %s)"
                            % (where, k, gb[k][:len(want)], want, dx))
    return "%-12s t=%g..%g solids moved: %s" % (label, t0, t1, sorted(moved))


def check_series(xdmf, steps, arrays, points, solids=None, moved=None):
    problems = []
    summary = []
    if not os.path.isfile(xdmf):
        return ["%s: no such file" % xdmf], summary
    # A missing snapshot makes Xdmf3 abort the process: find it first and say which.
    entries = series_entries(xdmf)
    missing = [e[2] for e in entries if not e[2] or not os.path.isfile(e[2])]
    if missing:
        return ["%s: snapshot file %s missing" % (xdmf, m) for m in missing], summary
    sol = series_solids(xdmf)
    if sol and not os.path.isfile(sol[0]):
        return ["%s: solids file %s missing" % (xdmf, sol[0])], summary
    if solids is not None and not sol:
        return ["%s: no solids grid in the series" % xdmf], summary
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
        if sol:
            line = check_solids(label, r, ts[-1], sol[1], solids, problems)
            if line:
                summary.append(line)
        if moved:
            line = check_moved(label, r, ts[0], ts[-1], moved, problems)
            if line:
                summary.append(line)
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
    ap.add_argument("--solid-bounds", action="append", default=None, metavar="ID:B",
                    help="expected bounds of solid ID's surface, ID:xmin,xmax,ymin,ymax"
                    "[,zmin,zmax] (repeat per solid; requires a solids grid)")
    ap.add_argument("--solid-moved", action="append", default=None, metavar="ID:D",
                    help="moving solids: solid ID's bounds at the last time step are those "
                    "at the first moved by D = dx,dy[,dz] (repeat per solid)")
    args = ap.parse_args(argv)
    moved = {}
    for item in args.solid_moved or []:
        try:
            k, b = item.split(":", 1)
            moved[int(k)] = [float(v) for v in b.split(",")]
        except ValueError:
            ap.error("--solid-moved: expected ID:dx,dy[,dz], got '%s'" % item)
    arrays = [a for a in args.arrays.split(",") if a]
    solids = None
    if args.solid_bounds is not None:
        solids = {}
        for item in args.solid_bounds:
            try:
                k, b = item.split(":", 1)
                solids[int(k)] = [float(v) for v in b.split(",")]
            except ValueError:
                ap.error("--solid-bounds: expected ID:xmin,xmax,..., got '%s'" % item)
    try:
        problems, summary = check_series(args.xdmf, args.steps, arrays, args.points, solids,
                                        moved)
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
