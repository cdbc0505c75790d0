#!/usr/bin/python3
"""Scores Contact-GraspNet-style grasps with sagat and prints (and plots) the ranking.

Contact-GraspNet predicts grasps as N x 4 x 4 poses of its hand frame in the camera frame, with
a score and an opening each. Given an .npz of such predictions (plain arrays "pred_grasps_cam",
"scores" and optionally "gripper_openings"), this script scores them; without one it makes
such arrays itself, standing in for the detector: sampled antipodal grasps of the object, seen
from the task's head camera in Contact-GraspNet's hand convention (the README's mapping
X_OG = X_OC . X_CH . X_HE, inverted).

  /usr/bin/python3 examples/score_contact_graspnet.py [predictions.npz] [--count 8]
      [--object blue_mug] [--task pour] [--library blue_mug] [--particles N] [--seed 1]
      [--threads 0] [--plot ranking.png]

Needs the built module on PYTHONPATH (build/python). The plot needs matplotlib; without it the
script prints the ranking only.
"""
import argparse

import numpy as np

import sagat

# Contact-GraspNet's hand frame H: z approach, x closing, origin 0.1034 m behind the grasp
# centre (README: x_E = -y_H, y_E = x_H, z_E = z_H).
TOOL_OFFSET = 0.1034
X_HE = np.array([[0.0, 1.0, 0.0, 0.0],
                 [-1.0, 0.0, 0.0, 0.0],
                 [0.0, 0.0, 1.0, TOOL_OFFSET],
                 [0.0, 0.0, 0.0, 1.0]])


def camera_in_object_frame(task):
    """X_OC: the task's head camera (optical frame) in the object frame."""
    return np.linalg.inv(task.X_WO) @ task.camera["X_WC"]


def detector_like_arrays(object, task, count, seed):
    """Contact-GraspNet-style predictions: poses X_CH in the camera frame, scores, openings."""
    sampled = sagat.sample_candidates(object, task, count=count, seed=seed)
    X_CO = np.linalg.inv(camera_in_object_frame(task))
    pred_grasps_cam = X_CO @ sampled.poses @ np.linalg.inv(X_HE)
    return pred_grasps_cam, sampled.scores, sampled.widths


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("npz", nargs="?", help="Contact-GraspNet predictions (.npz)")
    parser.add_argument("--object", default="blue_mug")
    parser.add_argument("--task", default="pour")
    parser.add_argument("--library", default="blue_mug")
    parser.add_argument("--count", type=int, default=8, help="grasps to make without an .npz")
    parser.add_argument("--particles", type=int, default=-1, help="liquid particles (-1: the task's)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--plot", default="ranking.png", help="where to save the plot")
    args = parser.parse_args()

    object = sagat.load_object(args.object)
    task = sagat.load_task(args.task)
    if args.npz:
        predictions = np.load(args.npz)
        poses = predictions["pred_grasps_cam"]
        scores = predictions["scores"] if "scores" in predictions else None
        widths = predictions["gripper_openings"] if "gripper_openings" in predictions else None
    else:
        poses, scores, widths = detector_like_arrays(object, task, args.count, args.seed)

    candidates = sagat.Candidates.from_arrays(
        poses, widths, scores, convention="contact_graspnet",
        detector_frame=camera_in_object_frame(task))
    result = sagat.score(object, task, args.library, candidates, seed=args.seed,
                         threads=args.threads, particles=args.particles)

    by_id = {row["id"]: row for row in result["evaluations"]}
    print(f"{len(candidates)} grasps of {result['object']} for {result['task']}, "
          f"delta {result['delta']:.4g}")
    print(f"  {'rank':>4} {'grasp':<8} {'detector':>8} {'C':>8} {'accepted':>8} "
          f"{'success':>7}  status")
    for rank, grasp_id in enumerate(result["ranking"], 1):
        row = by_id[grasp_id]
        print(f"  {rank:>4} {grasp_id:<8} {row['score']:>8.3f} {row['confidence']:>8.4f} "
              f"{'yes' if row['accepted'] else 'no':>8} "
              f"{'yes' if row['success']['ok'] else 'no':>7}  {row['status']}")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (no matplotlib: no plot)")
        return
    rows = [by_id[i] for i in result["ranking"]]
    colours = ["tab:green" if r["success"]["ok"] else "tab:red" for r in rows]
    figure, axes = plt.subplots(figsize=(max(4, 0.6 * len(rows)), 3))
    axes.bar([r["id"] for r in rows], [r["confidence"] for r in rows], color=colours)
    axes.axhline(result["delta"], color="black", linestyle="--", label="delta")
    axes.set_ylabel("confidence C")
    axes.set_title(f"{result['object']}, {result['task']}: green succeeds by the ground truth")
    axes.tick_params(axis="x", rotation=60)
    axes.legend()
    figure.tight_layout()
    figure.savefig(args.plot)
    print(f"  plot {args.plot}")


if __name__ == "__main__":
    main()
