"""`python -m afford`: the command line (afford.cli)."""

from afford.cli import main

main()
