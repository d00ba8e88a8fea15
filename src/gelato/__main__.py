"""`python -m gelato`: the command line, as the `gelato` script runs it."""

from gelato.cli.main import main

if __name__ == "__main__":
    main()
