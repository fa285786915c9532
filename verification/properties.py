"""The property file format (``robobk-properties/1``): see :mod:`petri.properties`.

It lives in the Petri-net library, which knows no robot, so the runtime's pre-run check of the
bundle (``robobk/config/bundle.py``) reads the same file as ``robobk verify`` without importing
the verification package; this module keeps its old import path.
"""

from petri.properties import *  # noqa: F401,F403
from petri.properties import __all__  # noqa: F401
