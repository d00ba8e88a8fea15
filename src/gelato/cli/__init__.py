"""The ``gelato`` command line: one module per command, registered in :mod:`gelato.cli.main`."""
