"""The peer benchmark's scenes (tools/peer_bench.py): volumes, transfer
functions (clvr's JSON form, in the data's own units), cameras and steps, and
how each volume becomes a clvr store plus the raw samples VTK reads."""
import json
import os
import shutil

MRICRON_DIR = "/usr/share/mricron/templates"  # Debian 12 package mricron-data (BSD-3-clause)

# The fire-like ramp of the accuracy sweep's Marschner-Lobb scene, over 0..255.
ML_TF = {"points": [[0, 0, 0, 0, 0], [70, 0.4, 0, 0, 0], [128, 1, 0.3, 0, 0.25], [190, 1, 0.75, 0.1, 0.6],
                    [255, 1, 1, 0.9, 0.9]], "unit_distance": 4.0}
# Colin27 (ch2better, uint8 0..130, 0.5 mm): faint skin and a translucent brain.
HEAD_TF = {"points": [[0, 0, 0, 0, 0], [50, 0, 0, 0, 0], [70, 0.8, 0.45, 0.35, 0.01], [95, 0.9, 0.7, 0.55, 0.04],
                      [115, 1.0, 0.95, 0.8, 0.15], [130, 1, 1, 1, 0.4]], "unit_distance": 2.0}
# INIA19 macaque T1 brain (float32 0..383, 0.5 mm): grey and white matter.
INIA_TF = {"points": [[0, 0, 0, 0, 0], [45, 0, 0, 0, 0], [70, 0.55, 0.35, 0.8, 0.01], [95, 0.9, 0.7, 0.5, 0.05],
                      [120, 1, 0.95, 0.85, 0.25], [383, 1, 1, 1, 1]], "unit_distance": 2.0}


def scene(name, source, tf, sizes, orbit=(30, 20, 3), clvr_steps=(4, 3, 2, 1, 0.5, 0.25), vtk_steps=(0.5, 0.25),
          tolerance=2e-4, halvings=6):
    return {"name": name, "source": source, "tf": tf, "sizes": list(sizes), "orbit": list(orbit), "fov": 30.0,
            "clvr_steps": list(clvr_steps), "vtk_steps": list(vtk_steps), "tolerance": tolerance,
            "halvings": halvings}


def full_scenes():
    return [
        scene("marschner-lobb", ("field", "marschner-lobb", 256), ML_TF, [256]),
        scene("colin27-head", ("debian", os.path.join(MRICRON_DIR, "ch2better.nii.gz")), HEAD_TF, [256, 512],
              orbit=(60, 15, 2.5)),
        scene("inia19-macaque", ("debian", os.path.join(MRICRON_DIR, "inia19-t1-brain.nii.gz")), INIA_TF, [256],
              orbit=(60, 25, 2.2)),
    ]


def quick_scenes():
    return [scene("marschner-lobb-32", ("field", "marschner-lobb", 32), ML_TF, [64], clvr_steps=(1, 0.5),
                  vtk_steps=(0.5,), tolerance=1e-3, halvings=4)]


def prepare_volume(sc, work, clvr, helper, run):
    """The scene's store (converted once, cached under `work`) and its level-0
    samples as raw in the store's dtype, with dims, spacing and origin."""
    name = sc["name"]
    store, raw, meta_path = (os.path.join(work, name + x) for x in (".clvr", ".raw", ".json"))
    if os.path.exists(meta_path) and os.path.exists(store) and os.path.exists(raw):
        with open(meta_path) as f:
            return json.load(f)
    kind = sc["source"][0]
    if kind == "field":
        _, field, n = sc["source"]
        src_raw = os.path.join(work, f"{field}-{n}.u8")
        run([helper, "field", field, str(n), src_raw])
        sidecar = src_raw + ".json"
        with open(sidecar, "w") as f:
            json.dump({"file": os.path.basename(src_raw), "dims": [n, n, n], "dtype": "uint8"}, f)
        source = sidecar
    else:
        source = sc["source"][1]
    if os.path.exists(store):  # left by an interrupted run: its raw or meta is missing
        shutil.rmtree(store)
    run([clvr, "convert", source, store])
    out, _ = run([helper, "volume", store, raw])
    meta = json.loads(out)
    meta.update({"store": store, "raw": raw})
    with open(meta_path, "w") as f:
        json.dump(meta, f)
    return meta
