"""Synthetic datasets (DS.1 / DS.2 / DS.3 over household primitives, a LaTTe regeneration) and their reader.

::

    from gelato.datasets import generate_dataset, load_dataset
    generate_dataset("ds1", n=1000, seed=0, out_dir="data/ds1")
    manifest, samples = load_dataset("data/ds1")     # also a folder of OVITA-format JSON samples
    for sample in samples.split("test"):
        ...

Formats: ``shared/contracts.md`` and ``docs/datasets.md``.
"""

from gelato.datasets.generate import FORMAT, GENERATORS, KINDS, generate_dataset, make_generator
from gelato.datasets.io import LoadedDataset, Samples, load_dataset
from gelato.datasets.splits import SPLITS, assign_splits, split_counts

__all__ = [
    "FORMAT",
    "GENERATORS",
    "KINDS",
    "SPLITS",
    "LoadedDataset",
    "Samples",
    "assign_splits",
    "generate_dataset",
    "load_dataset",
    "make_generator",
    "split_counts",
]
