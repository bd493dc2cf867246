"""JSON output of the CLI: one object, plain JSON numbers (ints for counts, floats otherwise)."""
from __future__ import annotations

import json
import math

import numpy as np


def plain(obj):
    """Recursively convert numpy scalars/arrays and tuples to plain JSON types (NaN/inf -> None)."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [plain(v) for v in obj.tolist()]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        return x if math.isfinite(x) else None
    return obj


def dumps(obj) -> str:
    return json.dumps(plain(obj), indent=2)
