"""The array types of the solver's signatures, named once (as AeroSandbox names its own): what
the numpydoc of each function says in words, its annotation says in these names.

- ``array_like`` (a float, a sequence of floats or an array, converted with ``np.asarray``):
  :data:`ArrayLike`;
- ``ndarray`` (of floats, what every vectorised formula returns): :data:`FloatArray`;
- ``float or ndarray`` (an input used in arithmetic as it comes): :data:`FloatOrArray`;
- ``ndarray of bool``: :data:`BoolArray`;
- ``float``: a Python float (or a numpy scalar: numpy's float64 is a float).

The modules import these names for their annotations only (``if TYPE_CHECKING``), so importing
the solver costs nothing more.
"""
from __future__ import annotations

from typing import TypeAlias

import numpy as np
import numpy.typing as npt

ArrayLike: TypeAlias = npt.ArrayLike
"""An input that may be a scalar, a sequence or an array (numpydoc: ``array_like``)."""

FloatArray: TypeAlias = npt.NDArray[np.float64]
"""An array of floats (numpydoc: ``ndarray``)."""

FloatOrArray: TypeAlias = float | FloatArray
"""A float or an array of floats, an input used in arithmetic as it comes (numpydoc: ``float or
ndarray``): not converted, so a list would not do."""

BoolArray: TypeAlias = npt.NDArray[np.bool_]
"""An array of booleans (numpydoc: ``ndarray of bool``), a mask or a verdict per element."""

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "FloatOrArray"]
