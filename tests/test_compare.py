"""compare and export --csv read what the run wrote."""
import pytest
import csv
import json
import subprocess
import sys

import numpy as np

from conftest import CLI
from gelparticles.result import Result


def cli(*args, cwd):
    return subprocess.run([*CLI, *args], capture_output=True, text=True,
                          cwd=cwd)


@pytest.mark.slow
def test_compare_and_csv(tmp_path):
    for name, res in (("a", 3), ("b", 4)):
        assert cli("run", "hertz", "--set", f"lattice.resolution={res}", "--out", f"{name}.h5", "--json",
                   cwd=tmp_path).returncode == 0
    same = json.loads(cli("compare", "a.h5", "a.h5", "--json", cwd=tmp_path).stdout)
    # a run against itself: no distance, equal peaks
    assert same["l2_smoothed"] == 0.0 and same["peak_force_ratio"] == 1.0 and same["a"] == same["b"]
    p = cli("compare", "a.h5", "b.h5", "--json", "--plot", "cmp/o.png", cwd=tmp_path)
    d = json.loads(p.stdout)
    assert d["l2_smoothed"] > 0.01 and d["a"]["resolution"] == 3 and d["b"]["resolution"] == 4
    assert (tmp_path / "cmp" / "o.png").stat().st_size > 1000
    # the CSV's F(t) is the file's, column for column
    p = cli("export", "a.h5", "--csv", "--json", cwd=tmp_path)
    out = json.loads(p.stdout)
    rows = list(csv.DictReader(open(tmp_path / out["csv"])))
    r = Result.load(tmp_path / "a.h5")
    assert len(rows) == len(r.t) == out["rows"]
    np.testing.assert_allclose([float(x["force_N"]) for x in rows], r.force, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose([float(x["time_nd"]) for x in rows], r.s, rtol=1e-8, atol=1e-12)


@pytest.mark.slow
def test_sweep_prints_rows_and_plots(tmp_path):
    p = cli("sweep", "hertz", "--velocity-ratio", "0.05,0.1", "--set", "lattice.resolution=3", "--workers", "1",
            "--out", "sw", "--plot", "sw/fm.png", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].split()[:2] == ["V/Vc", "class"] and sum(ln.strip().startswith("0.") for ln in lines) == 2
    assert (tmp_path / "sw" / "fm.png").stat().st_size > 1000
