import sys

from quatdyn.cli import main

sys.exit(main())
