"""04 — Several separate instructions: how each agent fared, and the figure of all of them."""

from __future__ import annotations

import sys
from pathlib import Path

import gelato
from gelato.demo import demo_sample
from gelato.viz import plot_agents

out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
sample = demo_sample()
instructions = ["get closer to the red bowl", "keep away from the wine glass", "go faster near the book"]
result = gelato.reshape(sample.trajectory, sample.scene, instructions)

print(f"success={result.success}, chosen agent={result.agent}, rounds={result.rounds}")
for agent in result.to_dict()["agents"]:
    print(f"  {agent['name']:<20} success={agent['success']} rounds={agent['rounds']}")
for step in result.to_dict().get("refinements", []):
    print("  refinement:", step["reason"])
last = {a.agent: a.trajectory for a in result.attempts if a.round == result.rounds}
print(
    "figure:", plot_agents(result.original, last, sample.scene, out_dir / "agents.png", chosen=result.agent)
)
