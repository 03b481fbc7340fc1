"""Render one snapshot of an SPH series as spheres coloured by a field, to a PNG.

    xvfb-run -a pvpython paraview/render.py out/dam_break_3d.xdmf --step 20 \
        --field velocity --out frame.png [--size 1024x768] [--range MIN,MAX] [--no-solids]

--step is the simulation step of the snapshot (the number in its file name); a negative
value counts from the end (-1 = last snapshot). Vector fields are coloured by magnitude.
Particles are drawn with the Point Gaussian representation (sphere shader) with a radius of
half the particle spacing, estimated as (mass/density)^(1/dim) when those arrays exist and
from the bounding box and particle count otherwise. The colour range is --range MIN,MAX when
given, else the 2nd to 98th percentile of the shown values (of the fluid particles when the
snapshot flags wall particles), so that a few extreme values (a pressure spike at an impact)
do not squeeze every other colour into one end of the map; values outside the range take
the end colours. When the series has solids (the container's walls, obstacles, solids:
io/solids.h) they are drawn too, grey and translucent in 3D, as dark lines in 2D, and the
camera frames them with the particles; --no-solids leaves them out. Exits 1 on failure.
"""
import argparse
import os
import sys

# No __pycache__ in the source tree when importing the sibling scripts.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check  # noqa: E402  (series helpers)


def particle_spacing(data, dim):
    """A typical particle spacing (m) of the dataset."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pd = data.GetPointData()
    m, rho = pd.GetArray("mass"), pd.GetArray("density")
    if m is not None and rho is not None:
        mv, rv = vtk_to_numpy(m).astype(float), vtk_to_numpy(rho).astype(float)
        ok = (rv > 0) & (mv > 0) & np.isfinite(rv) & np.isfinite(mv)
        if ok.any():
            return float(np.median((mv[ok] / rv[ok]) ** (1.0 / dim)))
    b = data.GetBounds()
    ext = [b[1] - b[0], b[3] - b[2], b[5] - b[4]][:dim]
    vol = 1.0
    for e in ext:
        vol *= max(e, 1e-12)
    return (vol / max(data.GetNumberOfPoints(), 1)) ** (1.0 / dim)


def colour_range(data, arr, given):
    """(lo, hi) of the colour map: `given` ("MIN,MAX"), else the 2nd-98th percentiles of the
    values (magnitudes for vectors) of the fluid particles (boundary == 0) when flagged."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if given:
        try:
            lo, hi = (float(v) for v in given.split(","))
        except ValueError:
            raise check.CheckError("--range: expected MIN,MAX, got '%s'" % given)
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            raise check.CheckError("--range: MAX must be above MIN (got %s)" % given)
        return lo, hi
    v = vtk_to_numpy(arr).astype(float)
    if v.ndim > 1:
        v = np.sqrt((v * v).sum(axis=1))
    wall = data.GetPointData().GetArray("boundary")
    if wall is not None:
        fluid = vtk_to_numpy(wall) == 0
        if fluid.any():
            v = v[fluid]
    v = v[np.isfinite(v)]
    if v.size == 0:
        return 0.0, 1.0
    lo, hi = (float(x) for x in np.percentile(v, [2.0, 98.0]))
    if hi <= lo:
        lo, hi = float(v.min()), float(v.max())
    if hi <= lo:
        hi = lo + (abs(lo) * 1e-6 or 1.0)
    return lo, hi


def setup_view(size):
    from paraview import simple
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 1
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [0.32, 0.34, 0.43]
    return view


def place_camera(view, data, dim, bounds=None):
    """Fit the camera: straight on in 2D, an oblique three-quarter view in 3D (on `bounds`
    when given, else the data's)."""
    from paraview import simple
    b = bounds or data.GetBounds()
    c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    cam = simple.GetActiveCamera()
    cam.SetFocalPoint(*c)
    if dim == 2:
        cam.SetPosition(c[0], c[1], c[2] + 1.0)
        cam.SetViewUp(0, 1, 0)
    else:
        cam.SetPosition(c[0] + 1.0, c[1] - 1.6, c[2] + 0.9)
        cam.SetViewUp(0, 0, 1)
    view.ResetCamera(False)


def show_solids(solids, view, dim):
    """The solids' surfaces: grey translucent triangles in 3D, dark lines in 2D."""
    from paraview import simple
    disp = simple.Show(check.local_source(solids), view)
    disp.SetRepresentationType("Surface")
    simple.ColorBy(disp, None)
    if dim == 2:
        disp.AmbientColor = disp.DiffuseColor = [0.08, 0.08, 0.1]
        disp.LineWidth = 2.0
    else:
        disp.AmbientColor = disp.DiffuseColor = [0.75, 0.75, 0.78]
        disp.Opacity = 0.3
    return disp


def union_bounds(a, b):
    return [min(a[i], b[i]) if i % 2 == 0 else max(a[i], b[i]) for i in range(6)]


def save_view(view, path, size):
    """Writes the view to a PNG at path (its directory made); fails if nothing was written."""
    from paraview import simple
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    simple.SaveScreenshot(path, view, ImageResolution=size)
    if not os.path.isfile(path):
        raise check.CheckError("%s was not written" % path)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("xdmf")
    ap.add_argument("--step", type=int, default=-1)
    ap.add_argument("--field", default="velocity")
    ap.add_argument("--out", required=True)
    ap.add_argument("--size", default="1024x768")
    ap.add_argument("--range", default="",
                    help="colour range MIN,MAX (default: the 2nd-98th percentiles)")
    ap.add_argument("--no-solids", action="store_true",
                    help="do not draw the solids' surfaces (drawn when the series has them)")
    args = ap.parse_args(argv)
    size = [int(v) for v in args.size.lower().split("x")]

    from paraview import simple
    step, time, h5, reader, data = check.load_step(args.xdmf, args.step)
    solids = check.fetch_all(reader, time)[1]
    pd = data.GetPointData()
    arr = pd.GetArray(args.field)
    if arr is None:
        names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
        raise check.CheckError("%s: no point array '%s' (have: %s)"
                               % (args.xdmf, args.field, ", ".join(names)))
    attrs = check.snapshot_attrs(h5) if h5 and os.path.isfile(h5) else {}
    b = data.GetBounds()
    dim = int(attrs.get("dimension", 2 if b[5] - b[4] == 0 else 3))

    view = setup_view(size)
    view.ViewTime = time
    # A series with solids gives the particles and the solids as two blocks: each is shown
    # from its own copy, so the particles' representation never applies to the solids.
    disp = simple.Show(check.particles_source(reader, time, data), view)
    if solids is not None and not args.no_solids:
        show_solids(solids, view, dim)
    disp.SetRepresentationType("Point Gaussian")
    disp.ShaderPreset = "Sphere"
    disp.GaussianRadius = 0.5 * particle_spacing(data, dim)
    if arr.GetNumberOfComponents() > 1:
        simple.ColorBy(disp, ("POINTS", args.field, "Magnitude"))
    else:
        simple.ColorBy(disp, ("POINTS", args.field))
    lut = simple.GetColorTransferFunction(args.field)
    lo, hi = colour_range(data, arr, args.range)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(lo, hi)
    try:
        lut.AutomaticRescaleRangeMode = "Never"  # keep the range when the time changes
    except AttributeError:
        pass
    disp.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    unit = ""
    try:
        import h5py
        with h5py.File(h5, "r") as f:
            u = f["particles"][args.field].attrs.get("unit")
            unit = u.decode() if isinstance(u, bytes) else (u or "")
    except Exception:
        pass
    bar.Title = args.field + (" [%s]" % unit if unit else "")
    bar.ComponentTitle = "magnitude" if arr.GetNumberOfComponents() > 1 else ""
    text = simple.Text(Text="%s  step %d  t = %.6g s  N = %d"
                       % (os.path.basename(args.xdmf), step, time, data.GetNumberOfPoints()))
    tdisp = simple.Show(text, view)
    tdisp.WindowLocation = "Upper Left Corner"
    tdisp.Justification = "Left"
    tdisp.FontSize = 14
    place_camera(view, data, dim, union_bounds(data.GetBounds(), solids.GetBounds())
                 if solids is not None and not args.no_solids else None)
    save_view(view, args.out, size)
    print("wrote %s (step %d, t = %g s, %d particles, field %s, colours %g to %g)"
          % (args.out, step, time, data.GetNumberOfPoints(), args.field, lo, hi))
    simple.Delete(view)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (check.CheckError, OSError, ValueError) as e:
        print("render.py: %s" % e, file=sys.stderr)
        sys.exit(1)
