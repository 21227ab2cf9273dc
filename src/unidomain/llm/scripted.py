"""Moved to `unidomain.testing.scripted`; this name stays an alias for existing imports."""

import sys

from unidomain.testing import scripted as _moved

sys.modules[__name__] = _moved
