"""``python -m undulate``: the command line."""

from undulate.cli import main

main()
