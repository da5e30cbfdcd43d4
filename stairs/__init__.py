"""stairs: stair-descent trajectory planning for toe-foot bipeds (Bhardwaj et al., RoAI 2020).

Subpackages: ``stairs.robot`` (robot models), ``stairs.planning`` (the planner), ``stairs.ik``
(leg IK solvers), ``stairs.service`` (CLI, zenoh service, outputs). The base exception and the
error codes are here, in :mod:`stairs.exceptions`. Importing this package loads nothing heavy.
"""

from importlib import metadata

from stairs.exceptions import ERROR_CODES, StairsError

__all__ = ["ERROR_CODES", "StairsError", "__version__"]

try:
    __version__ = metadata.version("stairs-descent")
except metadata.PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
