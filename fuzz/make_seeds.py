#!/usr/bin/python3
"""Writes the derived seed files of fuzz/seeds/ (the others are shipped files, listed in
fuzz/CMakeLists.txt): a policy and a cut-down library from the shipped library, detector
arrays, a small results file and two meshes. Run once, after tools/setup.sh, from the root:
  /usr/bin/python3 fuzz/make_seeds.py
"""
import json
import os
import subprocess

import numpy as np

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
seeds = os.path.join(root, "fuzz", "seeds")


def out(folder, name):
    path = os.path.join(seeds, folder)
    os.makedirs(path, exist_ok=True)
    return os.path.join(path, name)


library = json.load(open(os.path.join(root, "scenarios", "libraries", "blue_mug.json")))
tasks = library["content"]["tasks"]
for name, task in tasks.items():
    json.dump(task["policy"], open(out("policy_json", name + ".json"), "w"), indent=1)
# one task, a few of each list: small enough to mutate quickly (the fuzzer signs it again)
pour = dict(tasks["pour"])
for key in ("successes", "ranked_grasps", "replays"):
    pour[key] = pour[key][: 1 if key == "successes" else 2]
for s in pour["successes"]:
    s["states"] = s["states"][: 2 * s["state_dimension"]]
small = {"format": library["format"], "checksum": "", "content": {"tasks": {"pour": pour}}}
json.dump(small, open(out("library_json", "pour.json"), "w"), separators=(",", ":"))

poses = np.array([np.eye(4), [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]])
np.savez(out("candidates_npz", "two.npz"), pred_grasps_cam=poses, scores=np.array([0.9, 0.5]),
         gripper_openings=np.array([0.04, 0.06]), contact_pts=np.zeros((2, 3)))
R0 = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0]])
rows = [np.concatenate([[0.8, 0.05, 0.02, 0.03], R0.ravel(), [0.1, 0.2, 0.3], [7]])]
np.save(out("candidates_npy", "one.npy"), np.array(rows))

# a results file of a real batch: one job, two candidates
jobs = out("results_jsonl", "jobs.tmp")
open(jobs, "w").write(json.dumps(
    {"id": "cup-pour", "object": "cup", "task": "pour", "library": "../../../scenarios/"
     "libraries/blue_mug.json", "candidates": {"sample": 2, "seed": 1}, "seed": 1}) + "\n")
results = out("results_jsonl", "cup_pour.jsonl")
if os.path.exists(results):
    os.remove(results)
subprocess.run([os.path.join(root, "build", "tools", "sagat"), "batch", "--jobs", jobs, "--out",
                results], check=True, stdout=subprocess.DEVNULL)
os.remove(jobs)

open(out("mesh_obj", "tetrahedron.obj"), "w").write(
    "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
open(out("mesh_stl", "triangle.stl"), "w").write(
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.05 0 0\n"
    "vertex 0 0.05 0\nendloop\nendfacet\nendsolid t\n")
print("seeds written to", seeds)
