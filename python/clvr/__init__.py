"""clvr from Python: out-of-core OpenCL volume rendering.

    import clvr, numpy as np
    img = clvr.render(np.load("ct.npy"), size=(512, 512), orbit=(30, 20), tf="bone")

render(volume, **settings) returns a float32 array (H, W, 4) of premultiplied
RGBA (rgb is the image over black). `volume` is a path to a store or any
input `clvr render` reads, a clvr.Volume, or a 3D NumPy array in C order
[z][y][x] of uint8, uint16, int16 or float32, rendered without a copy.
Keywords are the CLI's flags (size, orbit, tf, step, device_mem, ...); a
value is given as the CLI's text ("512x512") or as Python values ((512, 512),
numbers, True for a switch); tf may be a preset, a file (clvr's points or a
ParaView colour-map export, whose entry tf_name= picks) or a list of
[value, r, g, b, a] points, and window=(lo, hi) or window="auto" lays it over
a value range. Errors raise clvr.Error with the CLI's message.
"""

import json
import os

from ._clvr import Error, Progress, Volume, devices, version
from . import _clvr

__all__ = ["Error", "Progress", "Volume", "convert", "devices", "render", "version"]
__version__ = version()

_INPUT = set(_clvr.input_flag_names())


def _name(key):
    return key.replace("_", "-")


def _text(name, value):
    """The CLI's text for one keyword's value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        value = value.tolist()
    if name == "tf" and isinstance(value, (list, tuple)):
        return json.dumps({"points": [list(p) for p in value]})
    if name == "tf" and isinstance(value, dict):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return ("x" if name == "size" else ",").join(_text(name, v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _flags(settings):
    return [(_name(k), _text(_name(k), v)) for k, v in settings.items() if v is not None]


def _vec3(value):
    """Three floats from (x, y, z) or "x,y,z"."""
    parts = value.split(",") if isinstance(value, str) else list(value)
    if len(parts) != 3:
        raise Error(f"'{value}': expected three numbers X,Y,Z")
    return [float(p) for p in parts]


def _volume(volume, settings):
    """A clvr.Volume for `volume`, taking the input keywords out of `settings`."""
    if isinstance(volume, Volume):
        return volume
    if hasattr(volume, "__array_interface__") or hasattr(volume, "__array__"):
        import numpy as np

        array = volume if isinstance(volume, np.ndarray) else np.asarray(volume)
        spacing = _vec3(settings.pop("spacing", (1.0, 1.0, 1.0)))
        origin = _vec3(settings.pop("origin", (0.0, 0.0, 0.0)))
        for key in list(settings):
            if _name(key) in _INPUT:
                raise Error(f"--{_name(key)}: not an option for an array (it has its own shape and dtype)")
        return Volume.from_array(array, spacing, origin)
    inputs = {k: settings.pop(k) for k in list(settings) if _name(k) in _INPUT}
    # The host budget also decides whether a file is decoded into memory.
    inputs.update({k: v for k, v in settings.items() if _name(k) == "host-mem"})
    return Volume.open(os.fspath(volume), _flags(inputs))


def render(volume, *, progress=None, return_stats=False, **settings):
    """Renders one frame: a float32 array (H, W, 4) of premultiplied RGBA.

    progress: optional callable taking a clvr.Progress (stage, unit, done,
    total, frame, frames), called as blocks are rendered.
    return_stats: also return the render's statistics (as `clvr render
    --stats` writes them) as a dict.
    """
    vol = _volume(volume, settings)
    image, stats = _clvr.render(vol, _flags(settings), progress)
    return (image, json.loads(stats)) if return_stats else image


def convert(input, output, *, progress=None, **options):
    """Divides `input` into a bricked store `output` (with its pyramid), as
    `clvr convert` does; keywords are its flags (brick, ghost, mem, levels,
    dims, dtype, spacing, ...). Returns a dict of what it did."""
    return _clvr.convert(os.fspath(input), os.fspath(output), _flags(options), progress)
