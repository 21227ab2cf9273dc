"""`python -m unidomain` runs the CLI."""

from unidomain.cli import main

main()
