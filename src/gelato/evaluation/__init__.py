"""Evaluation: run gelato and its baselines over a dataset, measure, and write the report.

::

    from gelato.datasets import load_dataset
    from gelato.evaluation import EvalSettings, evaluate_samples, default_methods, write_report, DatasetResult
    manifest, samples = load_dataset("data/ds1")
    settings = EvalSettings(methods=default_methods(manifest["kind"]), kind=manifest["kind"])
    run = evaluate_samples(list(samples), settings, workers=2)
    write_report("report/", [DatasetResult("ds1", manifest, "all", settings, run)])

Metrics (:mod:`.metrics`, with the dynamic programmes in :mod:`.kernels`), the methods and baselines
(:mod:`.methods`, :mod:`.extract`, :mod:`.latte_preset`), the parser's field match
(:mod:`.parser_match`), the diagnosis of infeasible samples (:mod:`.diagnosis`), the runner
(:mod:`.runner`) and the report (:mod:`.report`). See ``docs/evaluation.md``.
"""

from gelato.evaluation.cases import EvalSettings, SampleCase
from gelato.evaluation.extract import ExtractConfig, extract_baseline, match_feature
from gelato.evaluation.kernels import discrete_frechet, dtw_cumulative
from gelato.evaluation.latte_preset import LATTE_VARIANTS, LattePreset, latte_engine_config, reshape_latte
from gelato.evaluation.methods import DEFAULT_METHODS, METHODS, default_methods
from gelato.evaluation.metrics import LATTE_METRICS, deviation, latte_metrics, speed_zone_share
from gelato.evaluation.parser_match import MATCH_FIELDS, match_constraints
from gelato.evaluation.report import DatasetResult, write_report
from gelato.evaluation.runner import EvalRun, check_methods, evaluate_one, evaluate_samples

__all__ = [
    "DEFAULT_METHODS",
    "LATTE_METRICS",
    "LATTE_VARIANTS",
    "MATCH_FIELDS",
    "METHODS",
    "DatasetResult",
    "EvalRun",
    "EvalSettings",
    "ExtractConfig",
    "LattePreset",
    "SampleCase",
    "check_methods",
    "default_methods",
    "deviation",
    "discrete_frechet",
    "dtw_cumulative",
    "evaluate_one",
    "evaluate_samples",
    "extract_baseline",
    "latte_engine_config",
    "latte_metrics",
    "match_constraints",
    "match_feature",
    "reshape_latte",
    "speed_zone_share",
    "write_report",
]
