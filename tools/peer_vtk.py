#!/usr/bin/python3
"""VTK's side of the peer benchmark (tools/peer_bench.py runs it under Xvfb):
renders one frame with vtkFixedPointVolumeRayCastMapper and/or
vtkGPUVolumeRayCastMapper in the camera, transfer function and step of clvr's
conventions (../shared/CONVENTIONS.md), times repeated renders in this one
process and writes each image as float32 RGB (from VTK's 8-bit frame buffer).

    peer_vtk.py JOB.json    (JOB: see peer_bench.py's vtk_job; writes JOB's out_dir/*.raw and results.json)

Needs python3-vtk9 and python3-numpy (Debian), hence /usr/bin/python3."""
import json
import math
import os
import statistics
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support

DTYPES = {"uint8": np.uint8, "uint16": np.uint16, "int16": np.int16, "float32": np.float32}


def image_data(job):
    """The volume as VTK image data: samples are points at origin + index * spacing, x fastest."""
    nx, ny, nz = job["dims"]
    a = np.fromfile(job["volume"], dtype=DTYPES[job["dtype"]])
    if a.size != nx * ny * nz:
        raise SystemExit(f"peer_vtk: {job['volume']}: {a.size} samples, expected {nx * ny * nz}")
    img = vtk.vtkImageData()
    img.SetDimensions(nx, ny, nz)
    img.SetSpacing(*job["spacing"])
    img.SetOrigin(*job["origin"])
    arr = numpy_support.numpy_to_vtk(a, deep=True)
    arr.SetName("values")
    img.GetPointData().SetScalars(arr)
    return img


def volume_property(tf):
    """clvr's piecewise-linear RGBA transfer function, clamped outside its points,
    its opacity per unit_distance world units (VTK's scalar opacity unit distance)."""
    color, opacity = vtk.vtkColorTransferFunction(), vtk.vtkPiecewiseFunction()
    for v, r, g, b, a in tf["points"]:
        color.AddRGBPoint(v, r, g, b)
        opacity.AddPoint(v, a)
    color.ClampingOn()
    opacity.ClampingOn()
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(tf["unit_distance"])
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    return prop


def mapper_for(kind, step):
    """A mapper that samples every pixel at `step` world units, whatever the frame rate."""
    if kind == "fixed-point":
        m = vtk.vtkFixedPointVolumeRayCastMapper()
        m.SetInteractiveSampleDistance(step)
        m.SetImageSampleDistance(1.0)
        m.SetMinimumImageSampleDistance(1.0)
        m.SetMaximumImageSampleDistance(1.0)
        m.SetLockSampleDistanceToInputSpacing(False)
    else:
        m = vtk.vtkGPUVolumeRayCastMapper()
        m.SetUseJittering(False)
        m.SetLockSampleDistanceToInputSpacing(False)
        m.SetImageSampleDistance(1.0)
    m.SetAutoAdjustSampleDistances(False)
    m.SetSampleDistance(step)
    m.SetBlendModeToComposite()
    return m


def camera(job, ren):
    """The orbit camera of CONVENTIONS.md: eye = c + DIST*R*(cos EL cos AZ, cos EL sin AZ, sin EL),
    up +Z, perspective with a vertical field of view."""
    lo = np.array(job["origin"], float)
    hi = lo + (np.array(job["dims"], float) - 1) * np.array(job["spacing"], float)
    c, radius = 0.5 * (lo + hi), 0.5 * np.linalg.norm(hi - lo)
    az, el, dist = (math.radians(job["orbit"][0]), math.radians(job["orbit"][1]), job["orbit"][2])
    eye = c + dist * radius * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    cam = ren.GetActiveCamera()
    cam.SetPosition(*eye)
    cam.SetFocalPoint(*c)
    cam.SetViewUp(0, 0, 1)
    cam.SetViewAngle(job["fov"])
    cam.UseHorizontalViewAngleOff()
    cam.ParallelProjectionOff()
    ren.ResetCameraClippingRange()


def grab(win, width, height):
    """The frame buffer's RGB as floats in [0, 1], rows top to bottom."""
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    out = w2i.GetOutput()
    a = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars())
    a = a.reshape(height, width, -1)[::-1, :, :3]
    return a.astype(np.float32) / np.float32(255.0)


def window(job):
    """One off-screen window and renderer for every config: opening a second X
    connection in one process sometimes fails under Xvfb ("bad X server connection")."""
    width, height = job["size"]
    ren = vtk.vtkRenderer()
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(True)
    win.SetMultiSamples(0)
    win.SetSize(width, height)
    win.AddRenderer(ren)
    return win, ren


def render_config(job, img, prop, win, ren, kind, step_voxels):
    step = step_voxels * min(job["spacing"])
    width, height = job["size"]
    mapper = mapper_for(kind, step)
    mapper.SetInputData(img)
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren.RemoveAllViewProps()
    ren.AddVolume(vol)
    camera(job, ren)
    times = []
    for _ in range(job["repeats"] + 1):
        vol.Modified()  # nothing is cached between frames: each render casts every ray again
        t0 = time.perf_counter()
        win.Render()
        times.append(time.perf_counter() - t0)
    rgb = grab(win, width, height)
    timed = times[1:] or times  # the first render also uploads the volume and builds tables
    name = f"vtk-{kind}-{step_voxels:g}"
    rgb.tofile(os.path.join(job["out_dir"], name + ".raw"))
    res = {"renderer": f"vtk {kind}", "step_voxels": step_voxels, "first_s": times[0],
           "median_s": statistics.median(timed), "min_s": min(timed), "image": name + ".raw",
           "gl_renderer": "", "threads": 0}
    if kind == "fixed-point":
        res["threads"] = mapper.GetNumberOfThreads()
    else:
        info = win.ReportCapabilities() or ""
        res["gl_renderer"] = next((ln.split(":", 1)[1].strip() for ln in info.splitlines()
                                   if ln.startswith("OpenGL renderer string")), "")
    ren.RemoveAllViewProps()
    mapper.ReleaseGraphicsResources(win)
    return res


def main():
    with open(sys.argv[1]) as f:
        job = json.load(f)
    img = image_data(job)
    prop = volume_property(job["tf"])
    win, ren = window(job)
    results = [render_config(job, img, prop, win, ren, kind, st) for kind, st in job["configs"]]
    win.Finalize()
    with open(os.path.join(job["out_dir"], "results.json"), "w") as f:
        json.dump({"vtk_version": vtk.vtkVersion.GetVTKVersion(), "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
