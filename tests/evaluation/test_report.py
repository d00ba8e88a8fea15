"""report.md, results.csv and the figures from a small run (CSV cells read back to the same rates)."""

from __future__ import annotations

import csv
from pathlib import Path

from gelato.datasets import load_dataset
from gelato.evaluation import DatasetResult, EvalSettings, evaluate_samples, write_report
from gelato.evaluation.aggregate import method_rows, rate


def test_report_files_and_sections(ds2_dir: Path, latte_dir: Path, tmp_path: Path) -> None:
    results = []
    for folder, methods in (
        (ds2_dir, ("parser", "gelato", "agents", "point-based", "extract", "copy")),
        (latte_dir, ("parser", "latte", "latte-no-radius", "copy")),
    ):
        manifest, samples = load_dataset(folder)
        settings = EvalSettings(methods=methods, kind=manifest["kind"], speed_shift=manifest["speed_shift"])
        run = evaluate_samples(list(samples)[:2], settings, workers=1)
        results.append(DatasetResult(folder.name, manifest, "all", settings, run))
    paths = write_report(tmp_path, results, command="gelato eval ds2 latte --out r")
    report = paths["report"].read_text(encoding="utf-8")
    for heading in (
        "## Headline: success rate", "## Headline: LaTTe metrics", "### Agents: one iteration",
        "### Best single agent", "### Geometry-aware vs point-based", "### Parser: exact match",
        "### LaTTe metrics", "#### xyz vs speed", "#### MSE by change type", "gelato eval ds2 latte",
    ):  # fmt: skip
        assert heading in report, heading
    for name in ("ds2-agent1", "ds2-agent2", "ds2-geo", "latte-latte"):
        assert paths[name].stat().st_size > 1000 and paths[name].read_bytes()[:4] == b"\x89PNG"
    with paths["csv"].open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == sum(len(r.run.rows) for r in results)
    assert {"dataset", "method", "success", "mse", "parse_exact", "elapsed_s"} <= set(rows[0])
    for res in results:
        for method in res.settings.methods:
            mine = [r for r in rows if r["dataset"] == res.name]
            assert rate(method_rows(mine, method)) == rate(method_rows(res.run.rows, method))
