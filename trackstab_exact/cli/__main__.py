import sys

from trackstab_exact.cli import main

if __name__ == "__main__":  # guarded: dask's worker processes start by spawn and re-import __main__
    sys.exit(main())
