"""ParaView / OVITO output of a run: VTK XML PolyData, written and read by the ``vtk`` wheel (Kitware's own
library, the one ParaView is built on: its files are what ParaView expects, and it reads them back for the tests).

``write_vtk(RUN)`` (``lmpsed export RUN --vtk``) writes into ``RUN/vtk/``:

- ``particles_<step>.vtp``: one file per frame of the run's dump (or the initial and final state of a run without
  dumps), a vertex per particle with point data for every dumped quantity: ``velocity`` (vector), ``speed``,
  ``type`` and ``kind`` (0 fluid, 1 boundary, 2 grain, 3 grain surface, 4 inlet buffer), ``id``, ``radius``
  (grains at their size: use ParaView's Point Gaussian representation scaled by ``radius``), ``density`` and
  ``pressure`` (Tait, SPH particles) where the density was dumped;
- ``particles.pvd``: the collection with the frames' times in s (open this one in ParaView);
- ``boundaries.vtp``: the walls (force-law planes, prisms, cylinders, spheres; the boxes of fixed wall
  particles), inlet buffers and sinks as surfaces (lines in 2D), with cell data ``kind`` (0 force-law wall,
  1 inlet, 2 sink, 3 box of wall particles) and ``index``.

2D runs are written in the z = 0 plane.
"""
from __future__ import annotations

import math
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .builder import BOUNDARY, FLUID

KINDS = {"fluid": 0, "boundary": 1, "grain": 2, "grain_surface": 3, "inflow_buffer": 4}
BOUNDARY_KINDS = {"wall": 0, "inflow": 1, "outflow": 2, "particle_wall": 3}


def _vtk():
    try:
        from vtkmodules import vtkCommonCore, vtkCommonDataModel, vtkIOXML
        from vtkmodules.util import numpy_support
    except ImportError as exc:   # the vtk wheel is a dependency: a broken install, say so
        raise RuntimeError(f"the VTK output needs the 'vtk' package (pip install vtk): {exc}") from None
    return vtkCommonCore, vtkCommonDataModel, vtkIOXML, numpy_support


def particle_kind(system, types) -> np.ndarray:
    """Each atom's kind code (KINDS) from its LAMMPS type."""
    types = np.asarray(types)
    kind = np.full(len(types), KINDS["grain"], np.int32)
    kind[types == FLUID] = KINDS["fluid"]
    kind[types == BOUNDARY] = KINDS["boundary"]
    if system.surface_type:
        kind[types == system.surface_type] = KINDS["grain_surface"]
    if system.inflow_type:
        kind[types == system.inflow_type] = KINDS["inflow_buffer"]
    return kind


def particles_polydata(frame, system):
    """A vtkPolyData of one frame: a vertex per particle, point data for every quantity of the frame."""
    vcore, dm, _, ns = _vtk()
    pts = vcore.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(frame.data["x"], dtype=float), deep=True))
    n = len(frame.data["x"])
    verts = dm.vtkCellArray()
    conn = np.arange(n, dtype=np.int64)
    offsets = np.arange(n + 1, dtype=np.int64)
    verts.SetData(ns.numpy_to_vtkIdTypeArray(offsets, deep=True), ns.numpy_to_vtkIdTypeArray(conn, deep=True))
    poly = dm.vtkPolyData()
    poly.SetPoints(pts)
    poly.SetVerts(verts)
    data = dict(frame.data)
    data.pop("x")
    data["kind"] = particle_kind(system, data["type"])
    if "velocity" in data:
        data["speed"] = np.linalg.norm(data["velocity"], axis=1)
    for name, values in data.items():
        arr = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        arr.SetName(name)
        poly.GetPointData().AddArray(arr)
    if "velocity" in data:
        poly.GetPointData().SetActiveVectors("velocity")
    return poly


def _write(poly, path: Path) -> None:
    _, _, io, _ = _vtk()
    w = io.vtkXMLPolyDataWriter()
    w.SetFileName(str(path))
    w.SetInputData(poly)
    w.SetDataModeToAppended()
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise RuntimeError(f"VTK could not write {path}")


def read_vtp(path) -> dict:
    """A .vtp file's points and point data as numpy arrays (``points`` (n, 3), then one entry per array)."""
    _, _, io, ns = _vtk()
    r = io.vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    poly = r.GetOutput()
    out = {"points": ns.vtk_to_numpy(poly.GetPoints().GetData()) if poly.GetPoints() else np.zeros((0, 3))}
    pd = poly.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        out[pd.GetArrayName(i)] = ns.vtk_to_numpy(pd.GetArray(i))
    cd = poly.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        out[f"cell/{cd.GetArrayName(i)}"] = ns.vtk_to_numpy(cd.GetArray(i))
    out["n_cells"] = poly.GetNumberOfCells()
    return out


def write_pvd(path: Path, entries) -> None:
    """A ParaView collection: ``entries`` = [(time in s, file name relative to the .pvd)]."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    lines += [f'    <DataSet timestep="{t:.10g}" group="" part="0" file={quoteattr(str(f))}/>' for t, f in entries]
    lines += ["  </Collection>", "</VTKFile>", ""]
    Path(path).write_text("\n".join(lines))


def read_pvd(path) -> list[tuple[float, str]]:
    import xml.etree.ElementTree as ET

    return [(float(d.get("timestep")), d.get("file")) for d in ET.parse(path).getroot().iter("DataSet")]


# --- surfaces of the walls and open boundaries ------------------------------------------------------------------

def _v3(v, fill=0.0) -> np.ndarray:
    v = [float(c) for c in v]
    return np.array(v + [fill] * (3 - len(v)))


def region_surface(region, box_lo, box_hi, dim: int) -> tuple[list, list]:
    """Points and cells (lists of point indices: polygons in 3D, polylines in 2D) of a case-file region, bounded by
    the box; a union gives its members'."""
    lo_b, hi_b = _v3(box_lo), _v3(box_hi)
    if dim == 2:
        lo_b[2] = hi_b[2] = 0.0
    st = region.style
    if st == "union":
        pts, cells = [], []
        for r in region.regions:
            p, c = region_surface(r, box_lo, box_hi, dim)
            cells += [[i + len(pts) for i in cell] for cell in c]
            pts += p
        return pts, cells
    if st in ("block", "prism"):
        lo, hi = _v3(region.lo), _v3(region.hi)
        if st == "block":   # only the part in the box (a prism is drawn whole: clipping would change its faces)
            lo, hi = np.maximum(lo, lo_b), np.minimum(hi, hi_b)
            if np.any(hi[:dim] < lo[:dim]):
                return [], []
        xy, xz, yz = (list(region.tilt) + [0, 0, 0])[:3] if st == "prism" else (0.0, 0.0, 0.0)
        ln = hi - lo

        def corner(i, j, k):
            return [lo[0] + i * ln[0] + j * xy + k * xz, lo[1] + j * ln[1] + k * yz, lo[2] + k * ln[2]]
        if dim == 2:
            return [corner(0, 0, 0)[:2] + [0.0], corner(1, 0, 0)[:2] + [0.0], corner(1, 1, 0)[:2] + [0.0],
                    corner(0, 1, 0)[:2] + [0.0]], [[0, 1, 2, 3, 0]]
        pts = [corner(i, j, k) for k in (0, 1) for j in (0, 1) for i in (0, 1)]
        faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
        return pts, faces
    if st == "plane":
        p0, nrm = _v3(region.point), _v3(region.normal)
        nrm = nrm / np.linalg.norm(nrm)
        return _plane_in_box(p0, nrm, lo_b, hi_b, dim)
    if st in ("sphere", "cylinder"):
        return _round(region, lo_b, hi_b, dim)
    raise ValueError(f"region style {st!r} has no surface")


def _plane_in_box(p0, nrm, lo, hi, dim):
    """The polygon (3D) or segment (2D) where a plane cuts the box."""
    corners = np.array([[lo[0] if i == 0 else hi[0], lo[1] if j == 0 else hi[1], lo[2] if k == 0 else hi[2]]
                        for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    d = (corners - p0) @ nrm
    cut = []
    for a, b in edges:
        if d[a] == 0:
            cut.append(corners[a])
        if d[a] * d[b] < 0:
            s = d[a] / (d[a] - d[b])
            cut.append(corners[a] + s * (corners[b] - corners[a]))
    if not cut:
        return [], []
    cut = np.unique(np.round(np.array(cut), 12), axis=0)
    if dim == 2:
        cut = cut[np.abs(cut[:, 2]) < 1e-12] if len(cut) > 2 else cut
        cut = cut[np.lexsort(cut.T[::-1])]
        return [list(cut[0]), list(cut[-1])], [[0, 1]]
    c = cut.mean(axis=0)
    u = cut[0] - c
    u /= np.linalg.norm(u)
    w = np.cross(nrm, u)
    order = np.argsort(np.arctan2((cut - c) @ w, (cut - c) @ u))
    return [list(p) for p in cut[order]], [list(range(len(cut)))]


def _round(region, lo, hi, dim, n: int = 48):
    """A circle (2D), a sphere or a capped-off cylinder (3D) as polygons."""
    r = float(region.radius)
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    if dim == 2:
        c = _v3(region.center)
        pts = [[c[0] + r * math.cos(a), c[1] + r * math.sin(a), 0.0] for a in t]
        return pts, [list(range(n)) + [0]]
    if region.style == "sphere":
        c = _v3(region.center)
        rings = np.linspace(0, math.pi, n // 2 + 1)
        pts = [[c[0] + r * math.sin(p) * math.cos(a), c[1] + r * math.sin(p) * math.sin(a), c[2] + r * math.cos(p)]
               for p in rings for a in t]
        cells = [[i * n + j, i * n + (j + 1) % n, (i + 1) * n + (j + 1) % n, (i + 1) * n + j]
                 for i in range(len(rings) - 1) for j in range(n)]
        return pts, cells
    ax = "xyz".index(region.axis)
    others = [k for k in range(3) if k != ax]
    c2 = [float(v) for v in region.center]
    pts = []
    for zz in (lo[ax], hi[ax]):
        for a in t:
            p = [0.0, 0.0, 0.0]
            p[ax] = zz
            p[others[0]], p[others[1]] = c2[0] + r * math.cos(a), c2[1] + r * math.sin(a)
            pts.append(p)
    cells = [[j, (j + 1) % n, n + (j + 1) % n, n + j] for j in range(n)]
    return pts, cells


def boundaries_polydata(system):
    """The walls, inlet buffers and sinks of a system as one vtkPolyData (cell data ``kind`` and ``index``)."""
    vcore, dm, _, ns = _vtk()
    dim = system.dimension
    pieces = [("wall", w.index, w.region) for w in system.walls]
    from .scenario import Region

    for i, w in enumerate(system.particle_walls, start=1):     # boxes of fixed particles (also in the dumps)
        pieces.append(("particle_wall", i, Region(style="block", lo=w["lo"], hi=w["hi"])))
    for f in system.inflows:
        pieces.append(("inflow", f["index"], Region(style="block", lo=f["lo"], hi=f["hi"])))
    for f in system.outflows:
        reg = f["region"]
        pieces.append(("outflow", f["index"], reg if isinstance(reg, Region) else Region.model_validate(reg)))
    pts, cells, kinds, index = [], [], [], []
    for kind, idx, reg in pieces:
        p, c = region_surface(reg, system.box_lo, system.box_hi, dim)
        cells += [[i + len(pts) for i in cell] for cell in c]
        kinds += [BOUNDARY_KINDS[kind]] * len(c)
        index += [idx] * len(c)
        pts += p
    poly = dm.vtkPolyData()
    points = vcore.vtkPoints()
    if pts:
        points.SetData(ns.numpy_to_vtk(np.asarray(pts, float), deep=True))
    poly.SetPoints(points)
    arr = dm.vtkCellArray()
    for cell in cells:
        arr.InsertNextCell(len(cell), cell)
    if dim == 2:
        poly.SetLines(arr)
    else:
        poly.SetPolys(arr)
    for name, values in (("kind", kinds), ("index", index)):
        a = ns.numpy_to_vtk(np.asarray(values, np.int32), deep=True)
        a.SetName(name)
        poly.GetCellData().AddArray(a)
    return poly


def write_vtk(run_dir, out=None, every: int = 1, times=None) -> list[Path]:
    """Write the run's particle frames, their ``.pvd`` collection and its boundaries (see the module) into
    ``out`` (default ``RUN/vtk``); the paths written."""
    from .builder import load_system
    from .dumps import frames

    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir / "vtk"
    out.mkdir(parents=True, exist_ok=True)
    system = load_system(run_dir)
    written, entries = [], []
    for frame in frames(run_dir, every=every, times=times):
        if system.dimension == 2:
            frame.data["x"] = frame.data["x"].copy()
            frame.data["x"][:, 2] = 0.0
            if "velocity" in frame.data:
                frame.data["velocity"] = frame.data["velocity"].copy()
                frame.data["velocity"][:, 2] = 0.0
        name = f"particles_{frame.step:09d}.vtp"
        _write(particles_polydata(frame, system), out / name)
        entries.append((frame.time, name))
        written.append(out / name)
    if not entries:
        raise ValueError(f"{run_dir}: no particle frame to export (no dump and no system)")
    write_pvd(out / "particles.pvd", entries)
    _write(boundaries_polydata(system), out / "boundaries.vtp")
    return [out / "particles.pvd", out / "boundaries.vtp"] + written
