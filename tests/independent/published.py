"""Where the example-robot-data collection (pip install example-robot-data) keeps its robots."""

import os
import sys


def robots_dir():
    """The collection's `robots/` directory; exits with a message when the package is not installed."""
    for base in sys.path:
        d = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data is not installed (pip install example-robot-data)")
