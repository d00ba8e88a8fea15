"""01 — Reshape a path from one sentence and read the observer's numbers."""

from __future__ import annotations

import gelato
from gelato.demo import demo_sample

sample = demo_sample()  # the dinner table of `gelato demo`
result = gelato.reshape(sample.trajectory, sample.scene, "stay a bit farther from the vase")

print("success:", result.success, "| agent:", result.agent, "| rounds:", result.rounds)
for check in result.to_dict()["checks"]:
    print(
        f"  constraint {check['constraint']}: {check['measure']}: "
        f"{check['before']:.3f} -> {check['after']:.3f} ({'pass' if check['passed'] else 'FAIL'})"
    )
clearance = result.to_dict()["safety"]["min_clearance"]
print(f"min clearance to any object: {clearance:.3f} m")
