"""The equations of motion integrated numerically: one door (:func:`integrate`), named events,
and :class:`IntegrationError` for every run that did not reach what it was asked for.

Imports only numpy here (scipy.integrate inside :func:`integrate`), and nothing of glidecli but
:mod:`glidecli.solver` and :mod:`glidecli.units`.
"""
from .equations import exponential_rhs, zero_lift_rhs
from .integrate import PROFILES, Event, IntegrationError, Trajectory, event, integrate

__all__ = ["PROFILES", "Event", "IntegrationError", "Trajectory", "event", "integrate",
           "exponential_rhs", "zero_lift_rhs"]
