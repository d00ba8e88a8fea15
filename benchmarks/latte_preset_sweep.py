"""The one fitted constant of the LaTTe preset: ``distance_gain``, chosen on the *train* split.

For each candidate gain, the MSE (waypoints 1..39, 4-D) of the preset against LaTTe's ground truth on
the distance commands of the train split (parsed by the embedded parser). The preset's default is the
best of the candidates; the test split is never looked at here.

Run: python benchmarks/latte_preset_sweep.py DATASET_DIR [--limit 1000]
"""

from __future__ import annotations

import argparse
import logging
from dataclasses import replace
from pathlib import Path

import numpy as np

import gelato
from gelato.datasets import load_dataset
from gelato.errors import GelatoError
from gelato.evaluation import LattePreset, latte_metrics, reshape_latte
from gelato.sample import sample_from_dict

CANDIDATES = (0.02, 0.05, 0.1, 0.2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", type=Path)
    parser.add_argument("--limit", type=int, default=1000, help="distance samples of the train split")
    args = parser.parse_args()
    logging.getLogger("gelato.engine").setLevel(logging.ERROR)
    manifest, samples = load_dataset(args.data)
    cases = []
    for raw in samples.split("train"):
        if raw.get("meta", {}).get("change_type") != "dist":
            continue
        sample = sample_from_dict(raw)
        try:
            parsed = gelato.parse_instruction(sample.instruction, sample.scene)["constraints"]
        except GelatoError:
            continue
        cases.append((sample, parsed, raw))
        if len(cases) >= args.limit:
            break
    copy = np.mean(
        [latte_metrics(s.trajectory.waypoints, r["expected"]["trajectory"])["mse"] for s, _, r in cases]
    )
    print(f"{len(cases)} distance commands of the train split; copy-the-input MSE {copy:.5f}")
    for gain in CANDIDATES:
        preset = replace(LattePreset(), distance_gain=gain)
        mse = [
            latte_metrics(
                reshape_latte(s.trajectory.waypoints, s.scene, p, r["locality_radius"],
                              speed_shift=manifest["speed_shift"], preset=preset)[0],
                r["expected"]["trajectory"],
            )["mse"]
            for s, p, r in cases
        ]  # fmt: skip
        print(f"  distance_gain {gain:<5g} MSE {np.mean(mse):.5f}")


if __name__ == "__main__":
    main()
