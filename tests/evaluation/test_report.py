"""report.md, results.csv and the figures from a small run (CSV cells read back to the same rates)."""

from __future__ import annotations

import csv
from pathlib import Path

from gelato.datasets import load_dataset
from gelato.evaluation import DatasetResult, EvalSettings, evaluate_samples, write_report
from gelato.evaluation.aggregate import feasible_rows, infeasible_rows, method_rows, rate
from gelato.evaluation.sections import NOT_APPLICABLE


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


def test_feasible_success_and_diagnosis(ds2_mixed_dir: Path, tmp_path: Path) -> None:
    manifest, samples = load_dataset(ds2_mixed_dir)
    items = [s for s in samples if s["id"] in ("ds2-000000", "ds2-000003")]
    settings = EvalSettings(methods=("parser", "gelato", "point-based", "extract", "copy"), kind="ds2")
    run = evaluate_samples(items, settings, workers=1)
    paths = write_report(tmp_path, [DatasetResult("ds2", manifest, "all", settings, run)], figures=False)
    report = paths["report"].read_text(encoding="utf-8")
    for heading in (
        "### Feasible and infeasible samples",
        "### Success on feasible samples and diagnosis of infeasible ones, by category",
        "### Success on feasible samples and diagnosis of infeasible ones, by number of commands",
        "gelato on feasible samples",
        "### Diagnosis of infeasible samples, by family",
        "### Success by category",  # the tables of all samples are still there
    ):
        assert heading in report, heading
    section = report.split("### Feasible and infeasible samples")[1].split("###")[0]
    copy_line = next(line for line in section.splitlines() if line.startswith("| copy |"))
    assert copy_line.split("|")[3].strip() == NOT_APPLICABLE  # copy cannot report conflicts
    with paths["csv"].open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert {"feasible", "expected_conflicts", "conflicts", "n_conflicts", "diagnosed"} <= set(rows[0])
    for method in ("gelato", "point-based"):
        mine = method_rows(rows, method)
        assert len(feasible_rows(mine)) == len(infeasible_rows(mine)) == 1
        bad = infeasible_rows(mine)[0]
        assert bad["success"] == "False" and bad["diagnosed"] in ("True", "False")
        assert bad["expected_conflicts"] == "0+1" and feasible_rows(mine)[0]["diagnosed"] == ""
        assert rate(infeasible_rows(mine), "diagnosed") == rate(
            infeasible_rows(method_rows(run.rows, method)), "diagnosed"
        )
    assert all(r["diagnosed"] == "" for r in method_rows(rows, "copy"))
