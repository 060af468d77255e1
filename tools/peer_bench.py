#!/usr/bin/python3
"""Peer benchmark: clvr against VTK's vtkFixedPointVolumeRayCastMapper and
vtkGPUVolumeRayCastMapper (Mesa llvmpipe under Xvfb) on the same volumes,
transfer functions, cameras and steps, every image scored against clvr's
converged reference of the same frame (VTK samples another lattice, so no
renderer is scored against another). Writes one CSV row per render and one
time-against-PSNR chart per frame, and prints the goal ratio: clvr's fastest
frame at >= 50 dB over VTK fixed-point's frame time at the same frame.

    tools/peer_bench.py [--clvr PATH] [--helper PATH] [--out DIR] [--work DIR]
                        [--quick] [--repeats N] [--no-install] [--only NAME] [--min-psnr DB]
                        [--clvr-args '...'] [--keep-images]

Scenes: Marschner-Lobb 256^3 (uint8) at 256x256, and two real volumes that
Debian's mricron-data ships (the Colin27 "ch2better" MRI head, 301x370x316
uint8, at 256x256 and 512x512; the INIA19 macaque brain template,
168x206x128 float32, at 256x256). --quick: Marschner-Lobb 32^3 at 64x64, one
repeat, for the ctest. Installs python3-vtk9, xvfb and mricron-data
with apt-get when missing (as root or through sudo) unless --no-install; exits
77 (ctest's skip) when VTK or Xvfb cannot be had.

Timing: VTK renders each frame repeats+1 times in one process (the median of
all but the first is its frame time). clvr: each `clvr render` is one process;
its wall time and the stats' time_s.total (the frame without process start
and device setup) are medians over `repeats` processes after a warm-up. When
`clvr render` has --frames, a turntable of repeats+1 frames in one process also
gives the median per-frame time in one process."""
import argparse
import csv
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)


def need_system_python():
    """numpy, matplotlib and vtk are Debian packages: rerun under /usr/bin/python3 if this one lacks them."""
    try:
        import numpy  # noqa: F401
        return False
    except ImportError:
        return os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath(
            "/usr/bin/python3")


if __name__ == "__main__" and need_system_python():
    os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)

import numpy as np  # noqa: E402

import peer_scenes  # noqa: E402
from plot_peer import goal_lines, plot_frame  # noqa: E402

SKIP = 77  # ctest SKIP_RETURN_CODE: VTK or Xvfb is not there


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def run(cmd, **kw):
    """Runs `cmd`, returning (stdout, wall seconds); a failure stops the benchmark with its stderr."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"peer_bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr.strip()}")
    return p.stdout, wall


def apt_install(packages):
    """apt-get install, as root or through sudo; False where neither works."""
    prefix = [] if os.geteuid() == 0 else (["sudo", "-n"] if shutil.which("sudo") else None)
    if prefix is None:
        return False
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    log(f"peer_bench: installing {' '.join(packages)} with apt-get")
    t0 = time.perf_counter()
    ok = subprocess.run(prefix + ["apt-get", "install", "-y", "--no-install-recommends"] + packages, env=env,
                        stdout=subprocess.DEVNULL).returncode == 0
    if not ok:
        subprocess.run(prefix + ["apt-get", "update", "-qq"], env=env)
        ok = subprocess.run(prefix + ["apt-get", "install", "-y", "--no-install-recommends"] + packages,
                            env=env, stdout=subprocess.DEVNULL).returncode == 0
    log(f"peer_bench: apt-get install took {time.perf_counter() - t0:.1f} s")
    return ok


def have_vtk():
    return subprocess.run(["/usr/bin/python3", "-c", "import vtk"], capture_output=True).returncode == 0


def ensure_tools(install, need_data):
    """VTK, Xvfb and, for the real volumes, mricron-data."""
    missing = []
    if not have_vtk():
        missing.append("python3-vtk9")
    if not shutil.which("Xvfb"):
        missing.append("xvfb")
    if need_data and not os.path.exists(peer_scenes.MRICRON_DIR):
        missing.append("mricron-data")
    if missing and install:
        apt_install(missing)
    if not have_vtk() or not shutil.which("Xvfb"):
        log("peer_bench: VTK (python3-vtk9) or Xvfb (xvfb) is not installed: skipped")
        sys.exit(SKIP)
    if need_data and not os.path.exists(peer_scenes.MRICRON_DIR):
        raise SystemExit(f"peer_bench: {peer_scenes.MRICRON_DIR} is missing: apt-get install mricron-data")


class Xvfb:
    """A virtual X server for VTK's OpenGL (Mesa llvmpipe) for the whole run; -displayfd
    tells which display it took, so parallel runs never race for a number."""

    def __enter__(self):
        r, w = os.pipe()
        self.proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24", "-nolisten",
                                      "tcp"], pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(w)
        with os.fdopen(r) as f:
            number = f.readline().strip()
        if not number:
            self.proc.kill()
            raise SystemExit("peer_bench: Xvfb did not start")
        return ":" + number

    def __exit__(self, *exc):
        self.proc.terminate()
        self.proc.wait()


def clvr_has_frames(clvr):
    out, _ = run([clvr, "render", "--help"])
    return "--frames" in out


def read_rgb(path, width, height):
    a = np.fromfile(path, dtype=np.float32)
    if a.size != width * height * 3:
        raise SystemExit(f"peer_bench: {path}: {a.size} floats, expected {width * height * 3}")
    return a.reshape(height, width, 3)


def psnr(img, ref):
    """PSNR over the RGB of every pixel (peak 1): 20 log10(1 / RMSE)."""
    rmse = float(np.sqrt(np.mean((img.astype(np.float64) - ref.astype(np.float64)) ** 2)))
    return float("inf") if rmse == 0 else 20.0 * np.log10(1.0 / rmse), rmse


def quantize(img):
    """What an 8-bit output holds: round(clamp(x, 0, 1) * 255) / 255."""
    return np.round(np.clip(img, 0.0, 1.0) * 255.0) / 255.0


class Frame:
    """One scene at one image size: its converged reference and every renderer's rows."""

    def __init__(self, args, scene, vol, size):
        self.args, self.scene, self.vol, self.size = args, scene, vol, size
        self.name = f"{scene['name']}-{size}"
        self.dir = os.path.join(args.work, self.name)
        os.makedirs(self.dir, exist_ok=True)
        self.tf_path = os.path.join(self.dir, "tf.json")
        with open(self.tf_path, "w") as f:
            json.dump(scene["tf"], f)
        self.cam = ["--size", f"{size}x{size}", "--orbit", ",".join(str(x) for x in scene["orbit"]), "--fov",
                    str(scene["fov"])]
        self.rows = []

    def reference(self):
        path = os.path.join(self.dir, "reference.raw")
        meta_path = path + ".json"
        key = json.dumps([self.scene["tf"], self.cam, self.scene["tolerance"], self.vol["store"]])
        if os.path.exists(meta_path):
            with open(meta_path) as f:
                meta = json.load(f)
            if meta.get("key") == key:
                self.ref_meta = meta
                self.ref = read_rgb(path, self.size, self.size)
                return
        log(f"{self.name}: converged reference ...")
        out, _ = run([self.args.helper, "reference", self.vol["store"], path, "--tf", self.tf_path] + self.cam +
                     ["--tolerance", str(self.scene["tolerance"]), "--max-halvings", str(self.scene["halvings"])])
        meta = json.loads(out)
        meta["key"] = key
        with open(meta_path, "w") as f:
            json.dump(meta, f)
        self.ref_meta = meta
        self.ref = read_rgb(path, self.size, self.size)
        log(f"{self.name}: reference at step {meta['step']:.4g} ({meta['halvings']} halvings, last change "
            f"{meta['last_change']:.2g}, {'converged' if meta['converged'] else 'NOT converged'}) "
            f"in {meta['seconds']:.1f} s")

    def add(self, renderer, method, step_voxels, frame_s, frame_min_s, process_s, img, note=""):
        p, rmse = psnr(img, self.ref)
        p8, _ = psnr(quantize(img), self.ref)
        row = {"frame": self.name, "scene": self.scene["name"], "size": self.size, "renderer": renderer,
               "method": method, "step_voxels": step_voxels, "frame_s": frame_s, "frame_min_s": frame_min_s,
               "process_s": process_s, "psnr_db": p, "psnr8_db": p8, "rmse": rmse,
               "ref_step_voxels": self.ref_meta["step"] / min(self.vol["spacing"]),
               "ref_converged": self.ref_meta["converged"], "note": note}
        self.rows.append(row)
        log(f"  {renderer:22s} {method:14s} step {step_voxels:<5g} frame {frame_s:8.4f} s"
            f"{'' if process_s is None else f'  process {process_s:7.3f} s'}  PSNR {p:6.2f} dB (8-bit {p8:6.2f})")
        if self.args.keep_images:
            save_png(os.path.join(self.dir, f"{renderer.replace(' ', '_')}-{method}-{step_voxels:g}.png"), img,
                     self.ref)

    def clvr(self, classify, step_voxels, has_frames):
        a = self.args
        step = step_voxels * min(self.vol["spacing"])
        exr, stats = os.path.join(self.dir, "clvr.exr"), os.path.join(self.dir, "clvr-stats.json")
        cmd = [a.clvr, "render", self.vol["store"], "-o", exr, "--stats", stats, "--tf", self.tf_path,
               "--step", repr(step), "--classify", classify] + self.cam + a.clvr_args
        walls, totals = [], []
        for r in range(a.repeats + 1):  # the first process warms the kernel caches
            _, wall = run(cmd)
            with open(stats) as f:
                total = json.load(f)["time_s"]["total"]
            if r > 0 or a.repeats == 0:
                walls.append(wall)
                totals.append(total)
        raw = os.path.join(self.dir, "clvr.raw")
        run([a.helper, "image", exr, raw])
        img = read_rgb(raw, self.size, self.size)
        frame_s, frame_min, note = statistics.median(totals), min(totals), "time_s.total of one process"
        if has_frames and a.repeats > 0:
            frames = a.repeats + 1
            run(cmd[:3] + ["-o", os.path.join(self.dir, "seq.exr"), "--frames", str(frames)] + cmd[5:])
            with open(stats) as f:
                per = [fr["time_s"]["total"] for fr in json.load(f)["frames"]][1:]
            frame_s, frame_min = statistics.median(per), min(per)
            note = f"median of frames 2..{frames} of a {frames}-frame turntable in one process"
            for k in range(frames):
                p = os.path.join(self.dir, f"seq_{k:04d}.exr")
                if os.path.exists(p):
                    os.remove(p)
        self.add("clvr", classify, step_voxels, frame_s, frame_min, statistics.median(walls), img, note)

    def vtk(self, configs):
        a = self.args
        out_dir = os.path.join(self.dir, "vtk")
        os.makedirs(out_dir, exist_ok=True)
        job = {"volume": self.vol["raw"], "dims": self.vol["dims"], "dtype": self.vol["dtype"],
               "spacing": self.vol["spacing"], "origin": self.vol["origin"], "tf": self.scene["tf"],
               "orbit": self.scene["orbit"], "fov": self.scene["fov"], "size": [self.size, self.size],
               "configs": configs, "repeats": a.repeats, "out_dir": out_dir}
        job_path = os.path.join(out_dir, "job.json")
        with open(job_path, "w") as f:
            json.dump(job, f)
        run(["/usr/bin/python3", os.path.join(HERE, "peer_vtk.py"), job_path], env=dict(os.environ, DISPLAY=a.display))
        with open(os.path.join(out_dir, "results.json")) as f:
            res = json.load(f)
        for r in res["results"]:
            img = read_rgb(os.path.join(out_dir, r["image"]), self.size, self.size)
            note = f"VTK {res['vtk_version']}, median of {a.repeats} renders after the first ({r['first_s']:.3f} s)"
            if r["gl_renderer"]:
                note += f", {r['gl_renderer']}"
            if r["threads"]:
                note += f", {r['threads']} threads"
            self.add(r["renderer"], "8-bit", r["step_voxels"], r["median_s"], r["min_s"], None, img, note)


def save_png(path, img, ref):
    """The image beside 8x its difference from the reference, for looking at alignment."""
    import matplotlib.image
    diff = np.clip(np.abs(img - ref) * 8.0, 0.0, 1.0)
    matplotlib.image.imsave(path, np.clip(np.concatenate([img, ref, diff], axis=1), 0.0, 1.0))


def write_csv(path, rows):
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else ("" if v is None else v)) for k, v in r.items()})


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--clvr", default=os.path.join(REPO, "build", "src", "clvr"), help="the clvr binary to measure")
    p.add_argument("--clvr-args", default="", help="extra arguments for every clvr render (e.g. '--kernel X')")
    p.add_argument("--helper", default=os.path.join(REPO, "build", "tools", "converged_frame"),
                   help="tools/converged_frame (built with the clvr tools)")
    p.add_argument("--out", default=os.path.join(REPO, "docs"), help="where the CSV and charts go")
    p.add_argument("--work", default=os.path.join(REPO, "build", "peer_bench"), help="cache of volumes and images")
    p.add_argument("--quick", action="store_true", help="Marschner-Lobb 32^3 at 64x64, one repeat (the ctest)")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--no-install", action="store_true", help="never apt-get install (skip, exit 77, instead)")
    p.add_argument("--only", default="", help="run only the frames whose name contains this")
    p.add_argument("--min-psnr", type=float, default=0.0, help="fail when an image scores below this (dB): "
                   "the sign of a camera, transfer function or lattice that does not match")
    p.add_argument("--keep-images", action="store_true", help="write each image, the reference and 8x their "
                   "difference side by side as a PNG in the work folder")
    a = p.parse_args()
    a.clvr_args = a.clvr_args.split()
    if a.quick:
        a.repeats = min(a.repeats, 1)
    for exe in (a.clvr, a.helper):
        if not os.access(exe, os.X_OK):
            raise SystemExit(f"peer_bench: {exe} is not an executable (build clvr and converged_frame first)")
    return a


def run_scenes(a, scenes, has_frames):
    """Every frame of `scenes`: reference, clvr's steps and classifications, VTK's mappers, chart."""
    frames = []
    for sc in scenes:
        sizes = [s for s in sc["sizes"] if a.only in f"{sc['name']}-{s}"]
        if not sizes:
            continue
        vol = peer_scenes.prepare_volume(sc, a.work, a.clvr, a.helper, run)
        for size in sizes:
            fr = Frame(a, sc, vol, size)
            fr.reference()
            for classify in ("post", "preintegrated"):
                for st in sc["clvr_steps"]:
                    fr.clvr(classify, st, has_frames)
            fr.vtk([[kind, st] for kind in ("fixed-point", "gpu") for st in sc["vtk_steps"]])
            frames.append(fr)
            plot_frame(fr.rows, os.path.join(a.out, f"peer_{fr.name}.png"))
    return frames


def main():
    # A terminated run still stops its Xvfb (the context manager's exit).
    signal.signal(signal.SIGTERM, lambda *_: sys.exit("peer_bench: terminated"))
    a = parse_args()
    scenes = peer_scenes.quick_scenes() if a.quick else peer_scenes.full_scenes()
    ensure_tools(not a.no_install, any(s["source"][0] == "debian" for s in scenes))
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    has_frames = clvr_has_frames(a.clvr)
    log(f"peer_bench: clvr {a.clvr}{' (with --frames)' if has_frames else ''}, {a.repeats} repeats")
    with Xvfb() as a.display:
        frames = run_scenes(a, scenes, has_frames)
    rows = [r for fr in frames for r in fr.rows]
    if not rows:
        raise SystemExit("peer_bench: no frame matches --only")
    csv_path = os.path.join(a.out, "peer_bench_quick.csv" if a.quick else "peer_bench.csv")
    write_csv(csv_path, rows)
    for line in goal_lines(rows):
        print(line)
    log(f"peer_bench: wrote {csv_path} and {len(frames)} charts")
    low = [r for r in rows if r["psnr_db"] < a.min_psnr]
    for r in low:
        log(f"peer_bench: {r['frame']} {r['renderer']} {r['method']} step {r['step_voxels']:g}: "
            f"{r['psnr_db']:.2f} dB, below --min-psnr {a.min_psnr:g}")
    return 1 if low else 0


if __name__ == "__main__":
    sys.exit(main())
