"""Registration accuracy and speed on random tabletop scenes rendered with the D435-like noise model.

For each of ``--scenes`` random scenes (a table and 3-5 cylinders, cuboids, spheres and cones, all
resting upright, footprints >= 3 cm apart), two cameras on opposite sides of the objects (45 deg
elevation, ~0.85 m away, azimuth and elevation jittered by up to 10 deg) are rendered with masks;
the views are then registered

  masks      with the rendered masks (labels = true names, so shapes come from the lexicon)
  automatic  without masks: RANSAC table, DBSCAN clusters, shape by best fit
  baseline   without masks, the paper's recipe as a reference: paper cleaning values
             (20 / 1.0 sigma, DBSCAN 0.15 m / 15), primitive read off the PCA bounding box of the
             cleaned cloud (no contact with the table, no least squares)

and compared with the truth (gelato.perception.compare): median centre error, median size error
(mean |extent difference|), median orientation error (symmetry-aware, non-spheres), shape-type accuracy,
recall, precision, median / max wall time per scene of registration from memory (``t_reg``, ``t_max``),
its median CPU time over all threads (``t_cpu``; less sensitive than wall time to other processes on a
shared machine), and the time of reading the folder from disk. Ratios are against the baseline
measured in the same run.
Goals (two views): centre <= 10 mm, size <= 15 mm, type >= 95 %, recall >= 90 %, time <= 1.5 s.

Run: python benchmarks/registration.py [--scenes 20] [--seed 0] [--calibration-error-mm 0]
     [--calibration-error-deg 0] [--no-icp]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import dataclass, field, replace

import numpy as np

from gelato.perception.alignment import AlignmentConfig
from gelato.perception.clouds import CleaningConfig
from gelato.perception.compare import ObjectMatch, compare_scenes
from gelato.perception.fitting import FittingConfig
from gelato.perception.pipeline import RegistrationConfig, register_views
from gelato.perception.render import RenderConfig, perturb_calibration, render_views
from gelato.perception.synthetic import camera_rig, random_tabletop_scene
from gelato.perception.views import View, load_views, save_views

GOALS = {"centre_mm": 10.0, "size_mm": 15.0, "type": 0.95, "recall": 0.90, "t_reg_s": 1.5}


@dataclass
class Tally:
    matches: list[ObjectMatch] = field(default_factory=list)
    truths: int = 0
    estimates: int = 0
    seconds: list[float] = field(default_factory=list)
    cpu_seconds: list[float] = field(default_factory=list)
    stages: dict[str, list[float]] = field(default_factory=dict)

    def row(self) -> dict[str, float]:
        m = self.matches
        orient = [x.orientation_error_deg for x in m if np.isfinite(x.orientation_error_deg)]
        return {
            "centre_mm": 1000 * float(np.median([x.center_error_m for x in m])) if m else float("nan"),
            "size_mm": 1000 * float(np.median([x.size_error_m for x in m])) if m else float("nan"),
            "orient_deg": float(np.median(orient)) if orient else float("nan"),
            "type": float(np.mean([x.shape_correct for x in m])) if m else 0.0,
            "recall": len(m) / max(self.truths, 1),
            "precision": len(m) / max(self.estimates, 1),
            "t_reg_s": float(np.median(self.seconds)),
            "t_max_s": float(np.max(self.seconds)),
            "t_cpu_s": float(np.median(self.cpu_seconds)),
        }


def _configs(icp: bool) -> dict[str, RegistrationConfig]:
    alignment = AlignmentConfig(enabled=icp)
    base = RegistrationConfig(alignment=alignment)
    paper = RegistrationConfig(
        use_masks=False,
        alignment=alignment,
        cleaning=CleaningConfig.paper(),
        fitting=FittingConfig(refine=False, support_gap_m=-1.0),
    )
    return {"masks": base, "automatic": replace(base, use_masks=False), "baseline": paper}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cameras", type=int, default=2)
    parser.add_argument("--calibration-error-mm", type=float, default=0.0)
    parser.add_argument("--calibration-error-deg", type=float, default=0.0)
    parser.add_argument("--no-icp", action="store_true", help="trust the calibration (no ICP)")
    parser.add_argument("--verbose", action="store_true", help="print every scene's errors")
    args = parser.parse_args()

    configs = _configs(icp=not args.no_icp)
    tallies = {name: Tally() for name in configs}
    io_seconds = []
    icp_mm = []
    warm = True
    for k in range(args.scenes):
        rng = np.random.default_rng([args.seed, k])
        scene = random_tabletop_scene(rng)
        cameras = camera_rig(
            scene, args.cameras, jitter_deg=10.0, rng=rng, azimuth_deg=float(rng.uniform(0, 360))
        )
        written = perturb_calibration(
            cameras, args.calibration_error_mm / 1000, args.calibration_error_deg, rng
        )
        views: list[View] = render_views(scene, written, RenderConfig(masks=True), rng, true_cameras=cameras)
        with tempfile.TemporaryDirectory() as folder:
            save_views(folder, views)
            t0 = time.perf_counter()
            views = load_views(folder)
            io_seconds.append(time.perf_counter() - t0)
        if warm:  # compile the kernels and load Open3D outside the timings
            register_views(views)
            warm = False
        for name, config in configs.items():
            t0, c0 = time.perf_counter(), time.process_time()
            result = register_views(views, config)
            seconds = time.perf_counter() - t0
            tallies[name].cpu_seconds.append(time.process_time() - c0)
            cmp = compare_scenes(scene, result.scene)
            tally = tallies[name]
            tally.matches += cmp.matches
            tally.truths += len(cmp.matches) + len(cmp.missed)
            tally.estimates += len(cmp.matches) + len(cmp.spurious)
            tally.seconds.append(seconds)
            for stage, t in result.timings.items():
                tally.stages.setdefault(stage, []).append(t)
            if name == "masks":
                icp_mm += [1000 * a.translation_m for a in result.alignment[1:]]
            if args.verbose:
                worst = max((m.center_error_m for m in cmp.matches), default=float("nan"))
                print(
                    f"scene {k:2d} {name:9s} recall {cmp.recall:.2f} worst centre {1000 * worst:5.1f} mm "
                    f"types {sum(m.shape_correct for m in cmp.matches)}/{len(cmp.matches)} "
                    f"missed {cmp.missed} "
                    f"spurious {cmp.spurious} {seconds:.2f} s"
                )

    rows = {name: t.row() for name, t in tallies.items()}
    keys = list(next(iter(rows.values())))
    print(
        f"\n{args.scenes} scenes, {args.cameras} views, calibration error {args.calibration_error_mm} mm / "
        f"{args.calibration_error_deg} deg, ICP {'off' if args.no_icp else 'on'}"
    )
    print(f"{'':10s}" + "".join(f"{k:>11s}" for k in keys))
    for name, row in rows.items():
        print(f"{name:10s}" + "".join(f"{row[k]:11.3f}" for k in keys))
    for name, tally in tallies.items():
        stages = ", ".join(f"{k} {np.median(v):.3f}" for k, v in tally.stages.items())
        print(f"{name:10s} median seconds per stage: {stages}")
    base = rows["baseline"]
    for name in ("masks", "automatic"):
        ratios = {
            k: rows[name][k] / base[k] if base[k] else float("nan")
            for k in ("centre_mm", "size_mm", "t_reg_s")
        }
        print(f"{name} / baseline: " + ", ".join(f"{k} {v:.2f}" for k, v in ratios.items()))
    print(
        f"reading a views folder: median {np.median(io_seconds):.3f} s; ICP correction applied "
        f"(masks run): median {np.median(icp_mm) if icp_mm else 0:.2f} mm"
    )
    for name in ("masks", "automatic"):
        row = rows[name]
        met = [
            row["centre_mm"] <= GOALS["centre_mm"],
            row["size_mm"] <= GOALS["size_mm"],
            row["type"] >= GOALS["type"],
            row["recall"] >= GOALS["recall"],
            row["t_reg_s"] <= GOALS["t_reg_s"],
        ]
        print(
            f"goals met ({name}): {sum(met)}/5 "
            + " ".join(
                f"{k}={'yes' if ok else 'NO'}"
                for k, ok in zip(("centre", "size", "type", "recall", "time"), met, strict=True)
            )
        )


if __name__ == "__main__":
    main()
