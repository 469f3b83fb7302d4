"""The array types of the solver's signatures, named once (as AeroSandbox names its own): what
the numpydoc of each function says in words, its annotation says in these names.

- ``array_like`` (a float, a sequence of floats or an array, converted with ``np.asarray``):
  :data:`ArrayLike`;
- ``ndarray`` (of floats, what every vectorised formula returns): :data:`FloatArray`;
- ``float or ndarray`` (an input used in arithmetic as it comes): :data:`FloatOrArray`;
- ``sequence of float`` (a state): :data:`Vector`;
- ``ndarray of bool``: :data:`BoolArray`;
- ``float``: a Python float (or a numpy scalar: numpy's float64 is a float).

The solver's modules import these names for their annotations only (``if TYPE_CHECKING``);
:data:`Real`, a type variable, is also a base of run-time generics
(:class:`glidecli.motion.equations.Elementary`).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import TypeAlias, TypeVar

import numpy as np
import numpy.typing as npt

ArrayLike: TypeAlias = npt.ArrayLike
"""An input that may be a scalar, a sequence or an array (numpydoc: ``array_like``)."""

FloatArray: TypeAlias = npt.NDArray[np.float64]
"""An array of floats (numpydoc: ``ndarray``)."""

FloatOrArray: TypeAlias = float | FloatArray
"""A float or an array of floats, an input used in arithmetic as it comes (numpydoc: ``float or
ndarray``): not converted, so a list would not do."""

Vector: TypeAlias = Sequence[float] | FloatArray
"""A state or any vector of floats: a sequence of floats or an array (what an integrator passes
a right-hand side; numpydoc: ``sequence of float``, or ``sequence of float or ndarray`` where
an array of several states, one per column, is also accepted)."""

Real = TypeVar("Real", float, FloatArray)
"""A formula's numbers, the same kind in and out: floats (one state, Python's math) or arrays
(numpy's ufuncs).  Numpydoc: ``float or ndarray`` for an argument and its result alike."""

BoolArray: TypeAlias = npt.NDArray[np.bool_]
"""An array of booleans (numpydoc: ``ndarray of bool``), a mask or a verdict per element."""

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "FloatOrArray", "Real", "Vector"]
