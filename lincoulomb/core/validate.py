"""Argument checks shared by every parameter object: each failure is a `ParameterError` naming the argument."""

import math

from .errors import ParameterError

__all__ = ["finite", "check_positive", "positive_tuple"]


def finite(field, value):
    """``value`` as a finite float, or `ParameterError` naming ``field``."""
    try:
        value = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(field, f"must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ParameterError(field, f"must be finite, got {value!r}")
    return value


def check_positive(field, value):
    """``value`` as a positive, finite float, or `ParameterError` naming ``field``."""
    value = finite(field, value)
    if value <= 0.0:
        raise ParameterError(field, f"must be positive and finite, got {value!r}")
    return value


def positive_tuple(field, values, count):
    """``count`` positive, finite floats as a tuple, or `ParameterError` naming ``field``."""
    try:
        values = tuple(values)
    except TypeError:
        raise ParameterError(field, f"must be a sequence of {count} numbers, got {values!r}") from None
    if len(values) != count:
        raise ParameterError(field, f"must have {count} values, got {len(values)}")
    return tuple(check_positive(field, v) for v in values)
