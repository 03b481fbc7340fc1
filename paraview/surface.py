"""Render the free surface of one SPH snapshot: ParaView's SPH interpolator, then a contour.

    xvfb-run -a pvpython paraview/surface.py out/dam_break_3d.xdmf --step 20 --out surf.png

3D: "SPH Volume Interpolator" (SPHVolumeInterpolator, Bounded Volume source) onto a grid
covering the particles padded by one kernel support; the interpolated density is contoured
at half the rest density and drawn as a shaded surface. 2D: "SPH Plane Interpolator"
(Bounded Plane) in the z = 0 plane, drawn coloured by the interpolated density with the
contour line on top.

The interpolator weights every particle by mass/density (MassArray "mass", DensityArray
"density"), so the interpolated "density" is sum_j m_j W, which falls from rho_0 inside the
fluid to 0 outside; with --contour shepard the Shepard sum sum_j (m_j/rho_j) W is contoured at
0.5 instead.

Kernel and smoothing length, in order of preference:
  1. the snapshot's root attributes "smoothing_length" (m), "kernel_support" (m, the radius
     where the density kernel vanishes) and "kernel_density" (name);
  2. the scene text stored in the snapshot: kernel.h (or kernel.h_factor * fluid.spacing)
     and kernel.density;
  3. a guess: h = 2 (m/rho)^(1/dim) and poly6.
The library's support radius is h for poly6, spiky, viscosity and Lucy, and 2h for the cubic
spline and Wendland C2. ParaView's kernels have support CutoffFactor * SpatialStep
(cubic 2, Wendland 2); the script picks SPHCubicKernel for the cubic spline and
SPHWendlandQuinticKernel (Wendland C2) otherwise, with SpatialStep = support / 2, so the
interpolation reaches exactly as far as the simulation's density kernel.
Rest density: root attribute "rest_density", else fluid.rest_density of the scene text, else
(or when that is 0) the median particle density.
Exits 1 on failure, including an empty contour.
"""
import argparse
import os
import sys

# No __pycache__ in the source tree when importing the sibling scripts.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check  # noqa: E402
import render  # noqa: E402


def scene_values(text):
    """(h, h_factor, spacing, kernel, rest_density) from the scene YAML; None where absent."""
    out = dict(h=None, h_factor=None, spacing=None, kernel=None, rest_density=None)
    if not text:
        return out
    try:
        import yaml
        doc = yaml.safe_load(text) or {}
    except Exception:
        return out
    if not isinstance(doc, dict):
        return out
    kernel = doc.get("kernel") if isinstance(doc.get("kernel"), dict) else {}
    fluid = doc.get("fluid") if isinstance(doc.get("fluid"), dict) else {}

    def num(d, k):
        v = d.get(k)
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None
    out["h"] = num(kernel, "h")
    out["h_factor"] = num(kernel, "h_factor")
    out["spacing"] = num(fluid, "spacing")
    out["rest_density"] = num(fluid, "rest_density")
    if isinstance(kernel.get("density"), str):
        out["kernel"] = kernel["density"]
    return out


def choose_kernel(attrs, data, dim, kernel_override=None, h_override=None):
    """(vtk kernel proxy name, SpatialStep, support, h, kernel name, where h came from)."""
    sc = scene_values(attrs.get("scene_text", ""))
    kname = kernel_override or attrs.get("kernel_density") or sc["kernel"] or "poly6"
    h, source = None, None
    if h_override:
        h, source = h_override, "--h"
    elif isinstance(attrs.get("smoothing_length"), (int, float)) and attrs["smoothing_length"] > 0:
        h, source = float(attrs["smoothing_length"]), "snapshot attribute smoothing_length"
    elif sc["h"] and sc["h"] > 0:
        h, source = sc["h"], "scene kernel.h"
    elif sc["h_factor"] and sc["spacing"]:
        h, source = sc["h_factor"] * sc["spacing"], "scene kernel.h_factor * fluid.spacing"
    else:
        h, source = 2.0 * render.particle_spacing(data, dim), "guess 2 (m/rho)^(1/dim)"
    wide = kname.lower().startswith(("cubic", "wendland"))
    support = h * (2.0 if wide else 1.0)
    ks = attrs.get("kernel_support")
    if not h_override and isinstance(ks, (int, float)) and ks > 0:
        support = float(ks)
    vtk_kernel = "SPHCubicKernel" if kname.lower().startswith("cubic") else "SPHWendlandQuinticKernel"
    return vtk_kernel, support / 2.0, support, h, kname, source


def rest_density(attrs, data):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    v = attrs.get("rest_density")
    if isinstance(v, (int, float)) and v > 0:
        return float(v), "snapshot attribute rest_density"
    sc = scene_values(attrs.get("scene_text", ""))
    if sc["rest_density"] and sc["rest_density"] > 0:
        return sc["rest_density"], "scene fluid.rest_density"
    rho = data.GetPointData().GetArray("density")
    if rho is None:
        raise check.CheckError("no point array 'density' to interpolate")
    r = vtk_to_numpy(rho).astype(float)
    r = r[np.isfinite(r) & (r > 0)]
    if r.size == 0:
        raise check.CheckError("no positive finite density values")
    return float(np.median(r)), "median particle density"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("xdmf")
    ap.add_argument("--step", type=int, default=-1,
                    help="simulation step of the snapshot; negative counts from the end")
    ap.add_argument("--out", required=True)
    ap.add_argument("--size", default="1024x768")
    ap.add_argument("--contour", choices=["density", "shepard"], default="density")
    ap.add_argument("--level", type=float, help="contour value (default rho_0/2, or 0.5)")
    ap.add_argument("--cell", type=float, help="grid cell size, m (default: spacing/2)")
    ap.add_argument("--max-cells", type=float, default=4e6, help="cap on grid points")
    ap.add_argument("--kernel", help="override the density kernel name (poly6, cubic, ...)")
    ap.add_argument("--h", type=float, help="override the smoothing length, m")
    args = ap.parse_args(argv)
    size = [int(v) for v in args.size.lower().split("x")]

    from paraview import simple, servermanager
    step, time, h5, reader, data = check.load_step(args.xdmf, args.step)
    pd = data.GetPointData()
    for a in ("mass", "density"):
        if pd.GetArray(a) is None:
            raise check.CheckError("%s: point array '%s' missing (needed by the SPH "
                                   "interpolator)" % (args.xdmf, a))
    src = check.particles_source(reader, time, data)  # the particles without the solids
    attrs = check.snapshot_attrs(h5) if h5 and os.path.isfile(h5) else {}
    b = data.GetBounds()
    dim = int(attrs.get("dimension", 2 if b[5] - b[4] == 0 else 3))
    vtk_kernel, step_len, support, h, kname, hsrc = choose_kernel(
        attrs, data, dim, args.kernel, args.h)
    rho0, rsrc = rest_density(attrs, data)
    if args.contour == "density":
        array, level = "density", args.level if args.level is not None else 0.5 * rho0
    else:
        array, level = "Shepard Summation", args.level if args.level is not None else 0.5

    dx = render.particle_spacing(data, dim)
    cell = args.cell or 0.5 * dx
    lo = [b[0] - support, b[2] - support, b[4] - support]
    hi = [b[1] + support, b[3] + support, b[5] + support]
    ext = [hi[i] - lo[i] for i in range(dim)]
    npoints = 1.0
    for e in ext:
        npoints *= e / cell + 1
    if npoints > args.max_cells:
        cell *= (npoints / args.max_cells) ** (1.0 / dim)

    if dim == 3:
        interp = simple.SPHVolumeInterpolator(Input=src, Source="Bounded Volume")
        interp.Source.Origin = lo
        interp.Source.Scale = [hi[i] - lo[i] for i in range(3)]
        interp.Source.RefinementMode = "Use cell-size"
        interp.Source.CellSize = cell
    else:
        interp = simple.SPHPlaneInterpolator(Input=src, Source="Bounded Plane")
        interp.Source.BoundingBox = [lo[0], hi[0], lo[1], hi[1], -support, support]
        interp.Source.Center = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0]
        interp.Source.Normal = [0.0, 0.0, 1.0]
        interp.Source.RefinementMode = "Use cell-size"
        interp.Source.CellSize = cell
    interp.Kernel = vtk_kernel
    interp.Kernel.SpatialStep = step_len
    interp.Kernel.Dimension = dim
    interp.MassArray = "mass"
    interp.DensityArray = "density"
    interp.ComputeShepardSum = 1
    interp.UpdatePipeline(time)
    grid = servermanager.Fetch(interp)
    garr = grid.GetPointData().GetArray(array) if grid is not None else None
    if garr is None:
        raise check.CheckError("interpolator produced no '%s' array" % array)
    grange = garr.GetRange()

    contour = simple.Contour(Input=interp, ContourBy=["POINTS", array], Isosurfaces=[level])
    contour.ComputeNormals = 1
    contour.UpdatePipeline(time)
    surf = servermanager.Fetch(contour)
    if surf is None or surf.GetNumberOfCells() == 0:
        raise check.CheckError("contour of %s at %g is empty (interpolated range %g .. %g)"
                               % (array, level, grange[0], grange[1]))

    view = render.setup_view(size)
    view.ViewTime = time
    if dim == 3:
        sdisp = simple.Show(contour, view)
        sdisp.ColorArrayName = ["POINTS", ""]
        sdisp.DiffuseColor = [0.35, 0.62, 0.92]
        sdisp.AmbientColor = [0.35, 0.62, 0.92]
        sdisp.Specular = 0.4
        odisp = simple.Show(simple.Outline(Input=src), view)
        odisp.ColorArrayName = ["POINTS", ""]
        odisp.DiffuseColor = [0.9, 0.9, 0.9]
        odisp.AmbientColor = [0.9, 0.9, 0.9]
    else:
        gdisp = simple.Show(interp, view)
        simple.ColorBy(gdisp, ("POINTS", array))
        lut = simple.GetColorTransferFunction(array)
        lut.ApplyPreset("Blues", True)
        lut.RescaleTransferFunction(grange[0], grange[1] if grange[1] > grange[0] else grange[0] + 1)
        gdisp.SetScalarBarVisibility(view, True)
        cdisp = simple.Show(contour, view)
        cdisp.ColorArrayName = ["POINTS", ""]
        cdisp.DiffuseColor = [1.0, 0.45, 0.1]
        cdisp.AmbientColor = [1.0, 0.45, 0.1]
        cdisp.LineWidth = 3.0
    label = ("%s  step %d  t = %.6g s\n%s = %.6g  (rho0 %.6g: %s)\nkernel %s h = %.4g m (%s) -> "
             "%s step %.4g m, cell %.3g m"
             % (os.path.basename(args.xdmf), step, time, array, level, rho0, rsrc, kname, h,
                hsrc, vtk_kernel, step_len, cell))
    tdisp = simple.Show(simple.Text(Text=label), view)
    tdisp.WindowLocation = "Upper Left Corner"
    tdisp.Justification = "Left"
    tdisp.FontSize = 13
    render.place_camera(view, surf, dim)
    render.save_view(view, args.out, size)
    print("wrote %s (step %d, t = %g s): %s contour at %g, %d cells; %s h = %g m (%s); "
          "interpolated range %g .. %g"
          % (args.out, step, time, array, level, surf.GetNumberOfCells(), kname, h, hsrc,
             grange[0], grange[1]))
    simple.Delete(view)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (check.CheckError, OSError, ValueError) as e:
        print("surface.py: %s" % e, file=sys.stderr)
        sys.exit(1)
