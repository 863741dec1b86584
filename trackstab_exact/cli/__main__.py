import sys

from trackstab_exact.cli import main

sys.exit(main())
