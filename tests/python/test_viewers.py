"""The particle files as real viewers read them: OVITO (extended XYZ, and a headless PNG from its software
renderer), meshio (the XDMF sidecar over the HDF5 frames) and VTK's XDMF reader (the one ParaView uses).

None of them is a dependency of spam: they are installed with pip into a throwaway venv made from
/usr/bin/python3, cached at $SPAM_VIEWER_VENV (ctest sets BUILD/viewer-venv) so that only the first run pays
for the download (about 30 s here). OVITO is pinned below 3.16: from 3.16 on, even its software renderers
(Tachyon, OSPRay) need a Vulkan driver (Debian: libvulkan1 and mesa-vulkan-drivers, 35 MB), which these
tests do not assume. When pip cannot install a package (no network), the tests that need it skip, saying so.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np
import pytest

import spam

# what the venv holds; changing it rebuilds the venv
VIEWER_PACKAGES = ["ovito>=3.9,<3.16", "meshio", "h5py", "vtk"]
BASE_PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def _venv_dir():
    return Path(os.environ.get("SPAM_VIEWER_VENV") or Path(tempfile.gettempdir()) / "spam-viewer-venv")


@pytest.fixture(scope="module")
def viewer_python():
    """The venv's interpreter, made (once) with the viewer packages; skips naming what could not be installed."""
    venv = _venv_dir()
    marker = venv / "spam-viewer-packages.json"
    python = venv / "bin" / "python"
    if not (marker.is_file() and python.exists() and json.loads(marker.read_text()) == VIEWER_PACKAGES):
        shutil.rmtree(venv, ignore_errors=True)
        made = subprocess.run([BASE_PYTHON, "-m", "venv", str(venv)], capture_output=True, text=True)
        if made.returncode != 0:
            pytest.skip(f"cannot make a venv from {BASE_PYTHON} (Debian: python3-venv): {made.stderr.strip()[-300:]}")
        pip = subprocess.run([str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check"] + VIEWER_PACKAGES,
                             capture_output=True, text=True, timeout=900)
        if pip.returncode != 0:
            shutil.rmtree(venv, ignore_errors=True)
            pytest.skip(f"pip cannot install {' '.join(VIEWER_PACKAGES)} here: {pip.stderr.strip()[-400:]}")
        marker.write_text(json.dumps(VIEWER_PACKAGES))  # last: a venv without it is incomplete
    return python


def run_in_venv(python, code, cwd):
    """Run code with the venv's interpreter (no spam on its path); returns the JSON it prints last."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    proc = subprocess.run([str(python), "-c", textwrap.dedent(code)], capture_output=True, text=True, cwd=cwd, env=env, timeout=300)
    assert proc.returncode == 0, f"viewer script failed ({proc.returncode})\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def channel_run(tmp_path_factory):
    """The heat-flow channel (fluid and walls, periodic in x only), 20 steps, frames at 0, 10, 20 in both formats."""
    d = tmp_path_factory.mktemp("viewers")
    with spam.Simulation(scene="heatflow", ts_max_steps=20, output=str(d / "run.h5"), output_xyz=str(d / "run.xyz"), output_every=10) as sim:
        sim.solve()
        ids, types = sim.ids, sim.types
    order = np.argsort(ids)
    assert not list(d.glob("*.part"))
    return {"dir": d, "ids": ids[order], "types": types[order]}


def test_h5_layout(channel_run):
    h5py = pytest.importorskip("h5py")
    with h5py.File(channel_run["dir"] / "run.h5", "r") as f:
        lo, hi, L, per = f.attrs["box_lo"], f.attrs["box_hi"], f.attrs["box_length"], f.attrs["periodic"]
        assert int(f.attrs["dim"]) == 2 and list(per) == [1, 0] and list(L) == [24, 19] and list(lo) == [0, -2]
        assert f.attrs["scene"] == b"channel" and b"-spam_channel_width 24" in f.attrs["options"]
        fr = f["frame_000002"]
        x, image, xu = fr["position"][:], fr["image"][:], fr["position_unwrapped"][:]
        assert np.all((x[:, 0] >= lo[0]) & (x[:, 0] < hi[0])) and np.all(x[:, 2] == 0)
        assert np.all(image[:, 1] == 0) and np.array_equal(x[:, 1], xu[:, 1])  # y is not periodic
        assert np.abs(x[:, :2] + image * L - xu).max() < 1e-13
        assert np.array_equal(np.sort(fr["id"][:]), channel_run["ids"])
        walls = fr["type"][:] == 2
        assert np.all((fr["wall_group"][:] > 0) == walls) and set(np.unique(fr["wall_group"][walls])) == {1, 2}


def test_ovito_reads_xyz_and_renders(channel_run, viewer_python):
    d = channel_run["dir"]
    got = run_in_venv(viewer_python, """
        import json
        from ovito.io import import_file
        from ovito.vis import Viewport, TachyonRenderer
        pipeline = import_file("run.xyz")
        data = pipeline.compute(2)
        p = data.particles
        out = {"frames": pipeline.source.num_frames, "count": p.count,
               "types": {t.name: int((p.particle_types[...] == t.id).sum()) for t in p.particle_types.types},
               "ids": [int(i) for i in p.identifiers[...]], "cell": data.cell[...].tolist(), "pbc": list(data.cell.pbc),
               "step": int(data.attributes["step"])}
        pipeline.add_to_scene()
        vp = Viewport(type=Viewport.Type.Top)
        vp.zoom_all()
        try:
            vp.render_image(filename="run.png", size=(320, 240), renderer=TachyonRenderer(), background=(1, 1, 1))
            out["render"] = "ok"
        except RuntimeError as err:  # a newer OVITO than pinned, without a Vulkan driver
            out["render"] = str(err)
        print(json.dumps(out))
    """, d)
    n = len(channel_run["ids"])
    assert got["frames"] == 3 and got["count"] == n and got["step"] == 20
    assert got["ids"] == channel_run["ids"].tolist()  # in id order
    assert got["types"] == {"fluid": int((channel_run["types"] == 0).sum()), "wall": int((channel_run["types"] == 2).sum())}
    cell = np.array(got["cell"])
    assert np.allclose(cell[:, :3], np.diag([24.0, 19.0, 1.0])) and np.allclose(cell[:, 3], [0.0, -2.0, 0.0])
    assert got["pbc"] == [True, False, False]
    if got["render"] != "ok":
        pytest.skip(f"OVITO read the file but cannot render (Debian: libvulkan1 mesa-vulkan-drivers): {got['render'][:300]}")
    import matplotlib.image
    img = matplotlib.image.imread(str(d / "run.png"))[..., :3]
    assert img.shape[:2] == (240, 320)
    colours = np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    drawn = np.any(img < 0.95, axis=2).mean()  # the background is white
    assert drawn > 0.05 and len(colours) > 10, f"the rendered PNG looks blank: {drawn:.3f} of it drawn, {len(colours)} colours"


def test_meshio_reads_xdmf(channel_run, viewer_python):
    h5py = pytest.importorskip("h5py")
    d = channel_run["dir"]
    got = run_in_venv(viewer_python, """
        import json
        import meshio
        with meshio.xdmf.TimeSeriesReader("run.xmf") as r:
            points, cells = r.read_points_cells()
            frames = [r.read_data(k) for k in range(r.num_steps)]
        t, pd, _ = frames[2]
        print(json.dumps({"points": points.tolist(), "cells": [[c.type, len(c.data)] for c in cells], "steps": len(frames), "time": t,
                          "arrays": {k: [str(v.dtype), list(v.shape)] for k, v in pd.items()},
                          "id": pd["id"].tolist(), "type": pd["type"].tolist()}))
    """, d)
    with h5py.File(d / "run.h5", "r") as f:
        x0 = f["frame_000000/position"][:]
        fr = f["frame_000002"]
        ids, types, t = fr["id"][:], fr["type"][:], float(fr.attrs["time"])
    n = len(channel_run["ids"])
    assert got["steps"] == 3 and got["cells"] == [["vertex", n]] and np.array_equal(np.array(got["points"]), x0)
    assert got["time"] == t
    assert got["arrays"]["id"] == ["int64", [n]] and got["arrays"]["type"] == ["int32", [n]] and got["arrays"]["velocity"] == ["float64", [n, 3]]
    assert got["id"] == ids.tolist() and got["type"] == types.tolist()


def test_vtk_xdmf_reader(channel_run, viewer_python):
    """VTK's vtkXdmfReader is ParaView's XDMF reader: points, cells, typed arrays and the three times."""
    got = run_in_venv(viewer_python, """
        import json
        from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
        from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
        r = vtkXdmfReader()
        r.SetFileName("run.xmf")
        r.UpdateInformation()
        times = list(r.GetOutputInformation(0).Get(sddp.TIME_STEPS()) or [])
        r.Update()
        g = r.GetOutputDataObject(0)
        pd = g.GetPointData()
        print(json.dumps({"points": g.GetNumberOfPoints(), "cells": g.GetNumberOfCells(), "times": times,
                          "arrays": {pd.GetArrayName(i): pd.GetArray(i).GetDataTypeAsString() for i in range(pd.GetNumberOfArrays())}}))
    """, channel_run["dir"])
    n = len(channel_run["ids"])
    assert got["points"] == n and got["cells"] == n and len(got["times"]) == 3 and got["times"][0] == 0.0
    assert got["arrays"]["id"] in ("long", "long long", "vtkIdType") and got["arrays"]["type"] == "int" and got["arrays"]["velocity"] == "double"
