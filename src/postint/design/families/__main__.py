"""``python -m postint.design.families``: derive the families, write generated/design/families.json and .md."""

import sys

from postint.design.families.output import main

sys.exit(main())
