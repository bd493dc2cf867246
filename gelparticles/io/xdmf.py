"""XDMF sidecar for the particle trajectory of a result file (ParaView opens FILE.xdmf directly).

One temporal collection of Polyvertex grids; each grid reads its positions (and J, velocity) as a
HyperSlab of ``particles/ball/<name>/value`` in the H5MD file.
"""
from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import h5py


def _slab(h5name: str, path: str, frame: int, shape: tuple, precision: int) -> str:
    nf, n = shape[0], shape[1]
    comps = shape[2] if len(shape) == 3 else None
    dims = f"{n} {comps}" if comps else f"{n}"
    full = f"{nf} {n} {comps}" if comps else f"{nf} {n}"
    if comps:
        sel = f"{frame} 0 0 1 1 1 1 {n} {comps}"
        seldims = "3 3"
    else:
        sel = f"{frame} 0 1 1 1 {n}"
        seldims = "3 2"
    return (f'<DataItem ItemType="HyperSlab" Dimensions="{dims}" Type="HyperSlab">'
            f'<DataItem Dimensions="{seldims}" Format="XML">{sel}</DataItem>'
            f'<DataItem Dimensions="{full}" NumberType="Float" Precision="{precision}" Format="HDF">'
            f'{h5name}:{path}</DataItem></DataItem>')


def write_xdmf(h5_path: str | Path, xdmf_path: str | Path | None = None) -> Path:
    """Write the XDMF sidecar of ``h5_path`` (default: same name with .xdmf). Raises ValueError if
    the file holds no trajectory."""
    h5_path = Path(h5_path)
    xdmf_path = Path(xdmf_path) if xdmf_path else h5_path.with_suffix(".xdmf")
    with h5py.File(h5_path, "r") as f:
        if "particles/ball/position/value" not in f:
            raise ValueError(f"{h5_path}: no trajectory (set run.save_every > 0 in the scene)")
        pos = f["particles/ball/position"]
        times = pos["time"][()]
        shape = pos["value"].shape
        prec = pos["value"].dtype.itemsize
        extras = []
        for name, kind in (("J", "Scalar"), ("velocity", "Vector")):
            p = f"particles/ball/{name}/value"
            if p in f:
                extras.append((name, kind, p, f[p].shape, f[p].dtype.itemsize))
    rel = os.path.relpath(h5_path, xdmf_path.parent)
    lines = ['<?xml version="1.0" ?>', '<Xdmf Version="3.0">', "<Domain>",
             '<Grid Name="ball" GridType="Collection" CollectionType="Temporal">']
    for k, t in enumerate(times):
        lines.append(f'<Grid Name="frame{k}" GridType="Uniform"><Time Value="{float(t):.9g}"/>')
        lines.append(f'<Topology TopologyType="Polyvertex" NumberOfElements="{shape[1]}"/>')
        lines.append('<Geometry GeometryType="XYZ">' + _slab(rel, "/particles/ball/position/value", k, shape, prec)
                     + "</Geometry>")
        for name, kind, p, shp, pr in extras:
            lines.append(f'<Attribute Name={quoteattr(name)} AttributeType="{kind}" Center="Node">'
                         + _slab(rel, "/" + p, k, shp, pr) + "</Attribute>")
        lines.append("</Grid>")
    lines += ["</Grid>", "</Domain>", "</Xdmf>"]
    tmp = xdmf_path.with_name(f".{xdmf_path.name}.partial-{os.getpid()}")
    tmp.write_text("\n".join(lines) + "\n")
    os.replace(tmp, xdmf_path)
    return xdmf_path
