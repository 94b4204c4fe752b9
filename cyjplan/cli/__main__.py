"""``python -m cyjplan.cli``: the ``cyjplan`` script."""

from . import main

main()
