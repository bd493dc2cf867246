"""H5MD 1.1 result files.

Layout (all values SI, a ``unit`` attribute on every ``value``; time 0 at first contact):

    /                       attrs: gelparticles_format (int), status, status_message
    /h5md                   attrs: version = [1, 1]; groups author (name), creator (name, version)
    /observables/<name>/    step (int64, (n,)), time (float64, (n,)) [s], value ((n, ...)) [unit]
    /particles/ball/...     optional trajectories (H5MD particles group, with box)
    /parameters/            attrs: the resolved parameters and the scales Vc, Fc, tau_c, and the
                            provenance (provenance_package_version, provenance_git_commit,
                            provenance_points, provenance_seed; gelparticles.provenance);
                            datasets scene_toml (the scene file's text), scene_json (the scene as
                            run, --set overrides applied), summary_json (the run summary)

The writer works on a temporary name next to the target (``.NAME.partial-PID-RAND``) and renames it
onto the target when closed, whatever the status; a process killed mid-write leaves only the
temporary file, which no reader mistakes for a result.
"""
from __future__ import annotations

import json
import os
import secrets
from pathlib import Path
from typing import Any

import h5py

from ..errors import ResultFileError  # noqa: F401  (raised here, defined light)
import numpy as np

from .._version import __version__

FORMAT_VERSION = 2
STATUSES = ("running", "completed", "ended_in_contact", "interrupted", "stopped_by_guard", "failed")


def _attr_value(v: Any):
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    return v


class ResultWriter:
    """Write one result file atomically.

    Use as a context manager or call ``close(status, message)``. Observables can be written whole
    (``write_series``) or grown in place (``append_series``) so that an interrupted run keeps what
    it recorded.
    """

    def __init__(self, path: str | Path, parameters: dict[str, Any] | None = None,
                 scene_text: str = "", scene_json: str = ""):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.tmp_path = self.path.with_name(
            f".{self.path.name}.partial-{os.getpid()}-{secrets.token_hex(4)}")
        self.file = h5py.File(self.tmp_path, "w")
        f = self.file
        f.attrs["gelparticles_format"] = FORMAT_VERSION
        f.attrs["status"] = "running"
        f.attrs["status_message"] = ""
        h = f.create_group("h5md")
        h.attrs["version"] = np.array([1, 1], dtype=np.int32)
        h.create_group("author").attrs["name"] = os.environ.get("USER", "gelparticles user")
        c = h.create_group("creator")
        c.attrs["name"] = "gelparticles"
        c.attrs["version"] = __version__
        p = f.create_group("parameters")
        for k, v in (parameters or {}).items():
            p.attrs[k] = _attr_value(v)
        p.create_dataset("scene_toml", data=scene_text)
        if scene_json:
            p.create_dataset("scene_json", data=scene_json)
        f.create_group("observables")
        self.closed = False

    def write_series(self, name: str, step, time, value, unit: str, group: str = "observables"):
        g = self.file.require_group(group).create_group(name)
        g.create_dataset("step", data=np.asarray(step, dtype=np.int64))
        g.create_dataset("time", data=np.asarray(time, dtype=np.float64)).attrs["unit"] = "s"
        g.create_dataset("value", data=np.asarray(value)).attrs["unit"] = unit
        return g

    def append_series(self, name: str, step, time, value, unit: str, group: str = "observables"):
        """Append samples (step (n,), time (n,), value (n, ...)) to a growable time series."""
        value = np.asarray(value)
        step = np.atleast_1d(np.asarray(step, dtype=np.int64))
        time = np.atleast_1d(np.asarray(time, dtype=np.float64))
        grp = self.file.require_group(group)
        if name not in grp:
            g = grp.create_group(name)
            g.create_dataset("step", shape=(0,), maxshape=(None,), dtype=np.int64, chunks=True)
            g.create_dataset("time", shape=(0,), maxshape=(None,), dtype=np.float64,
                             chunks=True).attrs["unit"] = "s"
            g.create_dataset("value", shape=(0,) + value.shape[1:], maxshape=(None,) + value.shape[1:],
                             dtype=value.dtype, chunks=True).attrs["unit"] = unit
        g = grp[name]
        n0, n = g["step"].shape[0], len(step)
        for key, data in (("step", step), ("time", time), ("value", value)):
            g[key].resize(n0 + n, axis=0)
            g[key][n0:] = data
        return g

    def set_summary(self, summary: dict):
        p = self.file["parameters"]
        if "summary_json" in p:
            del p["summary_json"]
        p.create_dataset("summary_json", data=json.dumps(summary))

    def flush(self):
        self.file.flush()

    def close(self, status: str = "completed", message: str = "") -> Path:
        """Set the status, close, and rename onto the target path. Returns the final path."""
        if self.closed:
            return self.path
        if status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {status!r}")
        self.file.attrs["status"] = status
        self.file.attrs["status_message"] = message
        self.file.close()
        os.replace(self.tmp_path, self.path)
        self.closed = True
        return self.path

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close("completed")
        elif issubclass(exc_type, KeyboardInterrupt):
            from ..signals import message
            self.close("interrupted", message(exc))
        else:
            self.close("failed", f"{exc_type.__name__}: {exc}")
        return False


class ResultFile:
    """A result file read into memory: ``status``, ``parameters`` (dict), ``scene_text``,
    ``summary`` (dict), ``observables`` {name: {"step", "time", "value", "unit"}}."""

    def __init__(self, path, status, message, parameters, scene_text, summary, observables, fmt,
                 trajectory=None):
        self.path = Path(path)
        self.status = status
        self.status_message = message
        self.parameters = parameters
        self.scene_text = scene_text
        self.summary = summary
        self.observables = observables
        self.format = fmt
        self.trajectory = trajectory

    def series(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        o = self.observables[name]
        return o["time"], o["value"]


def read_result(path: str | Path) -> ResultFile:
    """Open a result file; raise ResultFileError (one line) for missing, truncated, foreign or
    other-format files."""
    path = Path(path)
    if not path.exists():
        raise ResultFileError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise ResultFileError(f"{path}: not a readable HDF5 file (truncated or not HDF5)") from None
    with f:
        try:
            if "gelparticles_format" not in f.attrs:
                raise ResultFileError(f"{path}: not a gelparticles result file "
                                      "(no gelparticles_format attribute)")
            fmt = int(f.attrs["gelparticles_format"])
            if fmt != FORMAT_VERSION:
                raise ResultFileError(f"{path}: result format {fmt}, this gelparticles reads "
                                      f"format {FORMAT_VERSION}")
            params = {k: (v.item() if hasattr(v, "item") else v) for k, v in f["parameters"].attrs.items()}
            params = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in params.items()}
            scene_text = f["parameters/scene_toml"][()]
            scene_text = scene_text.decode() if isinstance(scene_text, bytes) else str(scene_text)
            scene_json = ""
            if "scene_json" in f["parameters"]:
                raw = f["parameters/scene_json"][()]
                scene_json = raw.decode() if isinstance(raw, bytes) else str(raw)
            summary = {}
            if "summary_json" in f["parameters"]:
                raw = f["parameters/summary_json"][()]
                summary = json.loads(raw.decode() if isinstance(raw, bytes) else raw)
            obs = {}
            for name, g in f["observables"].items():
                obs[name] = {"step": g["step"][()], "time": g["time"][()], "value": g["value"][()],
                             "unit": g["value"].attrs.get("unit", "")}
            traj = None
            if "particles/ball/position" in f:
                g = f["particles/ball"]
                traj = {"step": g["position/step"][()], "time": g["position/time"][()],
                        "position": g["position/value"][()]}
                for k in ("velocity", "J"):
                    if k in g:
                        traj[k] = g[f"{k}/value"][()]
            status = f.attrs["status"]
            message = f.attrs.get("status_message", "")
            status = status.decode() if isinstance(status, bytes) else str(status)
            message = message.decode() if isinstance(message, bytes) else str(message)
        except ResultFileError:
            raise
        except (KeyError, OSError, ValueError) as err:
            raise ResultFileError(f"{path}: damaged result file ({err})") from None
    rf = ResultFile(path, status, message, params, scene_text, summary, obs, fmt, traj)
    rf.scene_json = scene_json
    return rf


def is_complete_result(path: str | Path) -> bool:
    """True if ``path`` is a readable result file with status ``completed``."""
    try:
        return read_result(path).status == "completed"
    except ResultFileError:
        return False
