"""What every command shares: the one-line error, speed and list flags, scene loading, output-path checks."""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import sys
import re
from pathlib import Path

import numpy as np

from ..scene import Scene, read_scene_text
from ..shipped import resolve


EXIT_USAGE = 2


class CLIError(Exception):
    """A one-line user error (exit status 2)."""


def _parse_velocities(text: str, flag: str = "--velocity-ratio") -> list[float]:
    """``a,b,c`` or ``start:stop:count`` (count geometrically spaced values)."""
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
            if not (math.isfinite(a) and math.isfinite(b) and a > 0 and b > 0 and 1 <= n <= 10000):
                raise ValueError
            return [float(x) for x in np.geomspace(a, b, n)]
        vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise CLIError(f"{flag} {text!r}: expected a comma list of values > 0, or start:stop:count with a count of 1 to 10000") from None
    if not vals or any(not (math.isfinite(v) and v > 0) for v in vals):
        raise CLIError(f"{flag} {text!r}: every value must be finite and > 0")
    return vals


UNIT_MPS = "m/s"


def _speeds(args, scene: Scene | None) -> list[float] | None:
    """V/Vc values from ``--velocity-ratio`` (V/Vc) or ``--velocity`` (m/s, each value with its unit:
    ``3.0m/s``, ``1m/s,2m/s`` or ``1m/s:4m/s:5``); None if neither is given. A bare number given to
    --velocity is refused, never read as V/Vc."""
    vr, vm = getattr(args, "velocity_ratio", None), getattr(args, "velocity", None)
    if vr and vm:
        raise CLIError("give --velocity-ratio (V/Vc) or --velocity (m/s), not both")
    if vr:
        return _parse_velocities(vr, "--velocity-ratio")
    if not vm:
        return None
    tokens = [t.strip() for t in re.split(r"[,:]", vm) if t.strip()]
    n_range = vm.count(":") == 2
    for k, t in enumerate(tokens):
        if n_range and k == 2:
            continue   # the count of start:stop:count
        if not t.endswith(UNIT_MPS):
            raise CLIError(f"--velocity {vm!r}: give each speed with its unit ({t}{UNIT_MPS}), or use "
                           "--velocity-ratio for V/Vc")
    if scene is None:
        raise CLIError(f"--velocity {vm!r}: converting m/s to V/Vc needs the gel: give a SCENE, or use --velocity-ratio")
    vc = scene.scales.velocity
    vals = _parse_velocities(vm.replace(UNIT_MPS, ""), "--velocity")
    return [v / vc for v in vals]


def _load_scene(path, overrides) -> Scene:
    scene = Scene.from_toml(resolve(path), overrides or [])
    for note in scene.override_notes:      # an override that replaced a key of the scene: never silent
        print(f"gelparticles: note: {note}", file=sys.stderr)
    return scene


def _scene_text(arg) -> tuple[str, str]:
    """(text, path) of a scene argument: a file, or a shipped scene's name prefix."""
    path = resolve(arg)
    return read_scene_text(path), str(path)


DRY_RUN_UNITS = {"radius": "m", "youngs_modulus": "Pa", "density": "kg/m^3", "shear_modulus": "Pa",
                 "lame_lambda": "Pa", "velocity": "m/s", "Vc": "m/s", "Fc": "N", "tau_c": "s", "mass": "kg",
                 "dilatational_wave_speed": "m/s", "shear_wave_speed": "m/s", "lattice_spacing": "m",
                 "smoothing_nd": "tau_c", "ground_stiffness_resolved": "E", "dt_silling_askari": "s", "dt": "s",
                 "dt_critical": "s", "dt_nd": "tau_c", "horizon": "h", "memory_mb": "MB"}


def _with_unit(key: str, value) -> str:
    """A dry-run value to 4 significant digits with its unit."""
    if isinstance(value, float):
        text = f"{value:.4g}"
    elif isinstance(value, list):
        text = ", ".join(map(str, value))
    else:
        text = str(value)
    unit = DRY_RUN_UNITS.get(key)
    return f"{text} {unit}" if unit else text


def scene_hash(scene: Scene) -> str:
    """8 hex digits of the resolved scene (the file name of a run with overrides)."""
    return hashlib.sha256(json.dumps(scene.identity_dict(), sort_keys=True).encode()).hexdigest()[:8]


def writable_path(path, what: str) -> str:
    """Check, before any work, that a file can be written at ``path``: its nearest existing folder
    takes a probe file (written and removed at once). Nothing is made: a missing folder is made
    when the file is written, so a command refused by a later check leaves nothing behind. A
    CLIError naming the path and the reason if not. ``what`` names the option (``--out``, ``--plot``)."""
    p = Path(path)
    if p.is_dir():
        raise CLIError(f"{what} {path}: is a folder; give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    for up in [parent, *parent.parents]:
        if up.exists():
            if not up.is_dir():
                raise CLIError(f"{what} {path}: {up} is a file, not a folder")
            break
    else:
        up = Path(".")
    probe = up / f".gelparticles-probe-{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise CLIError(f"{what} {path}: cannot write in {up} ({err.strerror or err})") from None
    return str(p)


def _list(text, conv, key):
    if text is None:
        return [None]
    try:
        vals = [conv(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise CLIError(f"{key} {text!r}: expected a comma list") from None
    if not vals:
        raise CLIError(f"{key} {text!r}: empty list")
    return vals


def _speed_flags(p, what: str = ""):
    p.add_argument("--velocity-ratio", metavar="V/Vc", help="impact speeds as V/Vc: a,b,c or start:stop:count "
                                                           "(geometric)" + what)
    p.add_argument("--velocity", metavar="SPEED", help="impact speeds in m/s, each with its unit: 3.0m/s, "
                                                       "1m/s,2m/s or 1m/s:4m/s:5 (converted with the scene's Vc)")


def _units_flag(p):
    p.add_argument("--units", choices=["nd", "si"], default="nd",
                   help="plot units: nd (t/tau_c, F/(E R^2), the default) or si (ms, N)")


def _count(what: str):
    """An argparse type: a whole number >= 1 of ``what`` (processes, replicas)."""
    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number of {what} >= 1") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"{n}: must be >= 1")
        return n
    return parse


_workers = _count("processes")
_replicas = _count("replicas")


#: seconds ``check_scheduler`` waits for a Dask scheduler to answer
SCHEDULER_TIMEOUT_S = 10


def check_scheduler(address: str | None) -> None:
    """Before any run: the Dask extra is installed and a scheduler answers at ``address`` (a
    CLIError naming it and the reason if not). None: nothing to check."""
    if not address:
        return
    try:
        from dask.distributed import Client
    except ImportError:
        raise CLIError(f"--scheduler {address}: needs the optional Dask extra (pip install 'gelparticles[dask]')") from None
    try:
        Client(address, timeout=SCHEDULER_TIMEOUT_S).close()
    except Exception as err:      # noqa: BLE001 - any failure to connect is reported in one line
        why = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise CLIError(f"--scheduler {address}: no Dask scheduler answers there within {SCHEDULER_TIMEOUT_S} s ({why})") from None


def writable_folder(path, what: str) -> Path:
    """Check, before any work, that files can be written in the folder ``path`` (made only when the
    first file is written): a CLIError naming it and the reason if not."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise CLIError(f"{what} {path}: is a file, not a folder")
    writable_path(p / f".gelparticles-folder-probe-{os.getpid()}", what)
    return p

