"""``python -m rhtn`` is the ``rhtn`` command."""

import sys

from rhtn.cli import main

sys.exit(main())
