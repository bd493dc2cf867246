"""H5MD writer/reader: layout, atomic rename, clear errors on foreign/truncated files."""
import h5py
import numpy as np
import pytest

from gelparticles.io import ResultFileError, ResultWriter, is_complete_result, read_result
from gelparticles.io.h5md import FORMAT_VERSION


def write(path, status="completed"):
    w = ResultWriter(path, {"velocity_nd": 0.3, "Vc": 3.42, "Fc": 7.75, "tau_c": 0.0073, "gel": "A10B4"},
                     scene_text='name = "x"')
    w.write_series("ground_force", np.arange(5), np.linspace(0, 1, 5), np.ones(5), "N")
    w.append_series("alpha", [0, 1], [0.0, 0.1], [1.0, 0.9], "1")
    w.append_series("alpha", [2], [0.2], [0.8], "1")
    w.set_summary({"n_peaks": 1})
    assert not path.exists()          # only the temporary file exists while writing
    w.close(status)
    return path


def test_roundtrip_and_h5md_layout(tmp_path):
    p = write(tmp_path / "r.h5")
    with h5py.File(p) as f:
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert "name" in f["h5md/author"].attrs and f["h5md/creator"].attrs["name"] == "gelparticles"
        assert f["observables/ground_force/value"].attrs["unit"] == "N"
        assert f.attrs["gelparticles_format"] == FORMAT_VERSION == 2
    r = read_result(p)
    assert r.status == "completed" and r.summary == {"n_peaks": 1}
    np.testing.assert_array_equal(r.observables["alpha"]["value"], [1.0, 0.9, 0.8])
    assert r.parameters["gel"] == "A10B4" and r.scene_text == 'name = "x"'
    assert is_complete_result(p)
    assert not list(tmp_path.glob(".*partial*"))


def test_not_completed_is_not_a_result(tmp_path):
    assert not is_complete_result(write(tmp_path / "i.h5", "interrupted"))


def test_foreign_truncated_and_other_format(tmp_path):
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f.create_group("h5md")
    with pytest.raises(ResultFileError, match="not a gelparticles result"):
        read_result(foreign)
    good = write(tmp_path / "g.h5")
    trunc = tmp_path / "t.h5"
    trunc.write_bytes(good.read_bytes()[:500])
    with pytest.raises(ResultFileError, match="not a readable HDF5"):
        read_result(trunc)
    with h5py.File(good, "a") as f:
        f.attrs["gelparticles_format"] = 99
    with pytest.raises(ResultFileError, match="format 99"):
        read_result(good)
    with pytest.raises(ResultFileError, match="no such file"):
        read_result(tmp_path / "missing.h5")
