"""The Python module against the CLI: a NumPy volume renders as the CLI
renders the same data saved as raw (within 1/255), a store renders from a
path, bad arguments raise the CLI's message, arrays are not copied, progress
reaches a callback, and the README's example runs.

Run by ctest (Python.Module) with PYTHONPATH at the build's python/ folder
and CLVR_BINARY naming the clvr executable."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image
import numpy as np
import pytest

import clvr

CLVR = os.environ.get("CLVR_BINARY", "clvr")
ROOT = Path(__file__).resolve().parents[2]
TOL = 1.0 / 255.0


def run_cli(*args):
    return subprocess.run([CLVR, *map(str, args)], capture_output=True, text=True)


def ramp_volume(dtype, shape=(40, 48, 64)):
    """A smooth blob, different along z, y and x, so a swapped axis shows."""
    z, y, x = np.meshgrid(*(np.linspace(-1, 1, n) for n in shape), indexing="ij")
    field = np.exp(-3 * ((x - 0.2) ** 2 + (y + 0.1) ** 2 * 2 + z**2 * 0.7))
    hi = {np.uint8: 255, np.uint16: 65535, np.int16: 32767, np.float32: 1.0}[dtype]
    return np.ascontiguousarray((field * hi).astype(dtype))


def cli_png(tmp_path, raw_args, view_args, name="cli.png"):
    out = tmp_path / name
    r = run_cli("render", *raw_args, *view_args, "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    return matplotlib.image.imread(out)[..., :3]


TF_POINTS = [[0, 0, 0, 0, 0], [20000, 0.2, 0.4, 1.0, 0.05], [65535, 1.0, 0.9, 0.3, 0.9]]


def test_array_renders_as_the_cli_renders_the_raw_file(tmp_path):
    vol = ramp_volume(np.uint16)
    vol.tofile(tmp_path / "v.raw")
    (tmp_path / "tf.json").write_text(json.dumps({"points": TF_POINTS}))
    img = clvr.render(vol, spacing=(1, 1, 2), size=(64, 48), orbit=(30, 20), tf=TF_POINTS, device_mem="4M")
    assert img.shape == (48, 64, 4) and img.dtype == np.float32
    cli = cli_png(tmp_path, [tmp_path / "v.raw", "--dims", "64,48,40", "--dtype", "uint16", "--spacing", "1,1,2"],
                  ["--size", "64x48", "--orbit", "30,20", "--tf", tmp_path / "tf.json", "--device-mem", "4M"])
    # Not a blank frame: a bright middle and empty corners.
    assert img[..., 3].max() > 0.5 and img[0, 0, 3] == 0
    assert np.abs(np.clip(img[..., :3], 0, 1) - cli).max() <= TOL


def test_float_array_with_the_cli_string_forms(tmp_path):
    vol = ramp_volume(np.float32, (33, 20, 27))
    vol.tofile(tmp_path / "f.raw")
    # Explicit points: presets span a float volume's brick ranges, which an
    # array has (as a store does) and a raw file read in place does not (0..1).
    points = [[0, 0, 0, 0, 0], [0.5, 1, 0.5, 0, 0.3], [1, 1, 1, 0.8, 0.9]]
    img = clvr.render(vol, spacing="0.5,0.5,0.5", origin=(1, 2, 3), size="40x30", orbit="10,60,2.5", tf=points)
    cli = cli_png(tmp_path, [tmp_path / "f.raw", "--dims", "27,20,33", "--dtype", "float32", "--spacing",
                             "0.5,0.5,0.5", "--origin", "1,2,3"], ["--size", "40x30", "--orbit", "10,60,2.5",
                                                                   "--tf", json.dumps(points)])
    assert img[..., 3].max() > 0.2
    assert np.abs(np.clip(img[..., :3], 0, 1) - cli).max() <= TOL


def test_colour_map_keywords_render_as_the_cli_flags(tmp_path):
    # tf_name= and window= go through the CLI's parser: a ParaView file's
    # entry laid over a window, and --window auto, as the CLI renders them.
    vol = ramp_volume(np.uint8, (24, 32, 40))
    vol.tofile(tmp_path / "v.raw")
    maps = [{"Name": "Other", "RGBPoints": [0, 1, 0, 0, 1, 0, 1, 0]},
            {"Name": "Blue to Red", "ColorSpace": "Diverging", "RGBPoints": [-1, 0.23, 0.3, 0.75, 1, 0.7, 0.02, 0.15],
             "Points": [-1, 0, 0.5, 0, 1, 0.6, 0.5, 0]}]
    (tmp_path / "maps.json").write_text(json.dumps(maps))
    raw = [tmp_path / "v.raw", "--dims", "40,32,24", "--dtype", "uint8"]
    view = dict(size=(40, 32), orbit=(30, 20))
    img = clvr.render(vol, tf=tmp_path / "maps.json", tf_name="Blue to Red", window=(20, 230), **view)
    cli = cli_png(tmp_path, raw, ["--size", "40x32", "--orbit", "30,20", "--tf", tmp_path / "maps.json",
                                  "--tf-name", "Blue to Red", "--window", "20,230"])
    assert img[..., 3].max() > 0.2
    assert np.abs(np.clip(img[..., :3], 0, 1) - cli).max() <= TOL
    auto = clvr.render(vol, tf="viridis", window="auto", **view)
    cli = cli_png(tmp_path, raw, ["--size", "40x32", "--orbit", "30,20", "--tf", "viridis", "--window", "auto"],
                  name="auto.png")
    assert np.abs(np.clip(auto[..., :3], 0, 1) - cli).max() <= TOL
    # auto is not the whole range: the image differs from --window 0,255.
    full = clvr.render(vol, tf="viridis", window=(0, 255), **view)
    assert np.abs(full - auto).max() > 0.05

@pytest.mark.parametrize("mode", ["mip", "minip", "average"])
def test_projection_modes_render_as_the_cli_renders_them(tmp_path, mode):
    vol = ramp_volume(np.uint8)
    vol.tofile(tmp_path / "v.raw")
    points = [[0, 0.1, 0.2, 0.8, 0.3], [128, 1, 0.6, 0.1, 0.7], [255, 1, 1, 1, 1]]
    img = clvr.render(vol, size=(48, 40), orbit=(30, 20), tf=points, mode=mode, device_mem="1M")
    cli = cli_png(tmp_path, [tmp_path / "v.raw", "--dims", "64,48,40", "--dtype", "uint8"],
                  ["--size", "48x40", "--orbit", "30,20", "--tf", json.dumps(points), "--mode", mode,
                   "--device-mem", "1M"])
    # A ray with samples gets the transfer function's colour at its value
    # (opaque where the value is 255), one without gets 0: the corners.
    assert img[..., 3].max() > 0.3 and img[0, 0, 3] == 0
    assert np.abs(np.clip(img[..., :3], 0, 1) - cli).max() <= TOL


def test_a_store_renders_from_a_path_with_progress(tmp_path):
    vol = ramp_volume(np.uint8)
    vol.tofile(tmp_path / "v.raw")
    events = []
    result = clvr.convert(tmp_path / "v.raw", tmp_path / "v.clvr", dims=(64, 48, 40), dtype="uint8", brick=16,
                          progress=lambda p: events.append((p.stage, p.unit, p.done, p.total)))
    assert result["bricks"] == 4 * 3 * 3 and result["levels"] >= 1
    stages = [e for e in events if e[0] == "convert"]
    assert stages[-1][2] == stages[-1][3] == vol.nbytes
    assert all(a[2] <= b[2] for a, b in zip(stages, stages[1:]))
    assert {e[1] for e in events} == {"bytes"} and any(e[0] == "pyramid" for e in events)

    blocks = []
    view = dict(size=(48, 40), orbit=(200, -30), tf="bone", device_mem="300K")
    # Uniform 16^3 blocks: several blocks to report, whatever the cost model picks.
    from_store = clvr.render(tmp_path / "v.clvr", progress=lambda p: blocks.append((p.done, p.total)),
                             partition="uniform:16", **view)
    from_array = clvr.render(vol, **view)
    assert from_store[..., 3].max() > 0.1
    assert np.abs(from_store - from_array).max() <= TOL
    assert blocks[-1][0] == blocks[-1][1] > 1
    cli = cli_png(tmp_path, [tmp_path / "v.clvr"], ["--size", "48x40", "--orbit", "200,-30", "--tf", "bone",
                                                    "--device-mem", "300K"])
    assert np.abs(np.clip(from_store[..., :3], 0, 1) - cli).max() <= TOL


def cli_error(*args):
    r = run_cli(*args)
    assert r.returncode != 0 and r.stderr.startswith("clvr: error: ") and r.stderr.count("\n") == 1, r.stderr
    return r.stderr[len("clvr: error: "):].rstrip("\n")


@pytest.mark.parametrize("kwargs,flags", [
    ({"size": "12by3"}, ["--size", "12by3"]),
    ({"size": (0, 10)}, ["--size", "0x10"]),
    ({"step": -1}, ["--step=-1"]),
    ({"storage": "disk"}, ["--storage", "disk"]),
    ({"device_mem": "12Q"}, ["--device-mem", "12Q"]),
    ({"tf": "nosuchpreset"}, ["--tf", "nosuchpreset"]),
    ({"orbit": (1, 2, 3, 4)}, ["--orbit", "1,2,3,4"]),
    ({"window": (5, 5)}, ["--window", "5,5"]),
    ({"tf": "grey", "tf_name": "Cool to Warm"}, ["--tf", "grey", "--tf-name", "Cool to Warm"]),

    ({"mode": "bogus"}, ["--mode", "bogus"]),
    ({"mode": "mip", "classify": "preintegrated"}, ["--mode", "mip", "--classify", "preintegrated"]),
])
def test_bad_arguments_raise_the_cli_message(tmp_path, kwargs, flags):
    expected = cli_error("render", "--demo", "-o", tmp_path / "x.png", *flags)
    with pytest.raises(clvr.Error) as e:
        clvr.render(np.zeros((8, 8, 8), np.uint8), **kwargs)
    assert str(e.value) == expected
    assert isinstance(e.value, RuntimeError)


def test_bad_inputs_raise_the_cli_message(tmp_path):
    expected = cli_error("render", tmp_path / "missing.nrrd", "-o", tmp_path / "x.png")
    with pytest.raises(clvr.Error, match=re.escape(expected)):
        clvr.render(tmp_path / "missing.nrrd")
    with pytest.raises(clvr.Error, match="not a render option"):
        clvr.render(np.zeros((8, 8, 8), np.uint8), sizes=(4, 4))
    with pytest.raises(clvr.Error, match="expected a 3D array"):
        clvr.render(np.zeros((4, 4), np.uint8))
    with pytest.raises(clvr.Error, match="dtype int32 is not one clvr renders in place"):
        clvr.render(np.zeros((4, 4, 4), np.int32))
    with pytest.raises(clvr.Error, match="not C-contiguous"):
        clvr.render(np.zeros((8, 8, 8), np.uint8)[:, :, ::2])
    with pytest.raises(clvr.Error, match="native byte order"):
        clvr.render(np.zeros((4, 4, 4), ">u2"))


def test_arrays_are_rendered_without_a_copy():
    vol = ramp_volume(np.int16)
    view = clvr.Volume.from_array(vol, (1, 1, 1), (0, 0, 0))
    assert view.data_address == vol.ctypes.data
    assert view.dims == [64, 48, 40]
    # The view keeps the array alive: the name can go.
    expected = clvr.render(vol, size=(32, 32))
    address = vol.ctypes.data
    del vol
    again = clvr.render(view, size=(32, 32))
    assert view.data_address == address
    assert np.array_equal(again, expected)


def test_a_callback_exception_reaches_the_caller():
    def stop(p):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):
        clvr.render(clvr.Volume.demo(), size=(16, 16), progress=stop)


def test_stats_and_devices():
    img, stats = clvr.render(clvr.Volume.demo(), size=(24, 24), return_stats=True)
    assert stats["blocks"]["total"] >= 1 and stats["samples"] > 0
    r = run_cli("devices")
    assert clvr.devices() == r.stdout.splitlines()


def test_readme_python_example_runs(tmp_path):
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## From Python"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg",
                            "PYTHONPATH": str(Path(clvr.__file__).resolve().parents[1])})
    assert r.returncode == 0, r.stderr
    png = matplotlib.image.imread(tmp_path / "demo.png")
    assert png[..., :3].max() > 0.3


def test_shading_and_iso_keywords_render_as_the_cli_flags(tmp_path):
    # shading=True, material=(...), mode="iso", iso=..., iso_color=(...) go
    # through the CLI's parser: the same image as --shading / --mode iso.
    vol = ramp_volume(np.uint8)
    vol.tofile(tmp_path / "v.raw")
    raw = [tmp_path / "v.raw", "--dims", "64,48,40", "--dtype", "uint8"]
    view = {"size": (48, 40), "orbit": (30, 20), "device_mem": "4M"}
    cli_view = ["--size", "48x40", "--orbit", "30,20", "--device-mem", "4M"]
    shaded = clvr.render(vol, shading=True, material=(0.2, 0.6, 0.3, 8), tf="fire", **view)
    cli = cli_png(tmp_path, raw, [*cli_view, "--shading", "--material", "0.2,0.6,0.3,8", "--tf", "fire"], "s.png")
    assert shaded[..., 3].max() > 0.2
    assert np.abs(np.clip(shaded[..., :3], 0, 1) - cli).max() <= TOL
    assert np.abs(shaded - clvr.render(vol, tf="fire", **view)).max() > 0.05  # the keyword took effect
    iso = clvr.render(vol, mode="iso", iso=120, iso_color=(1.0, 0.5, 0.2), **view)
    cli = cli_png(tmp_path, raw, [*cli_view, "--mode", "iso", "--iso", "120", "--iso-color", "1,0.5,0.2"], "i.png")
    assert set(np.unique(iso[..., 3])) <= {0.0, 1.0} and iso[..., 3].max() == 1.0
    assert np.abs(np.clip(iso[..., :3], 0, 1) - cli).max() <= TOL
    with pytest.raises(clvr.Error, match="--mode iso needs --iso VALUE"):
        clvr.render(vol, mode="iso", **view)
