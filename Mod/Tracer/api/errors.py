"""Tracer's exceptions, as raised by the C++ core and by the Python layer.

InvalidInputError and DegenerateGeometryError are ValueErrors; UnsupportedError is a
NotImplementedError; all are TracerErrors.
"""

from .._core import (  # noqa: F401
    TracerError,
    InvalidInputError,
    DegenerateGeometryError,
    NotConvergedError,
    CancelledError,
    UnsupportedError,
    GeometryKernelError,
)
