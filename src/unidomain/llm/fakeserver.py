"""Moved to `unidomain.testing.fakeserver`; this name stays an alias for existing imports
(and `python -m unidomain.llm.fakeserver` still serves)."""

import sys

from unidomain.testing import fakeserver as _moved

if __name__ == "__main__":
    _moved.main()
else:
    sys.modules[__name__] = _moved
