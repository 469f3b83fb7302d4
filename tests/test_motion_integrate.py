"""The one door's stepped loop (glidecli/motion/integrate.py) against solve_ivp itself.

integrate() drives DOP853/RK45/RK23 step by step instead of through solve_ivp; its results
must be solve_ivp's bit for bit.  The reference: the same call with the method given as a
subclass of scipy's class (the same solver, which the door hands to solve_ivp, not to its own
loop).  Same library, same operations: compared exactly, every float.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import DOP853, RK45

from glidecli.motion.chapman import chapman_rhs, chapman_state
from glidecli.motion.integrate import IntegrationError, event, integrate


class ViaSolveIvp(DOP853):
    """DOP853 as solve_ivp runs it (the door steps only scipy's own classes)."""


class RK45ViaSolveIvp(RK45):
    pass


def oscillator(t, y, w):
    return [y[1], -w * w * y[0] - 0.1 * y[1]]


def oscillator_events():
    return [event("up", lambda t, y, w: y[0], direction=1),
            event("any", lambda t, y, w: y[1] - 0.2),
            event("late", lambda t, y, w: t - 30.0, terminal=True, direction=1)]


def same(a, b):
    """Every float of two Trajectories the same (and the same events, stop, evaluations)."""
    assert a.t.tobytes() == b.t.tobytes() and a.y.tobytes() == b.y.tobytes()
    assert a.y.shape == b.y.shape
    assert a.events.keys() == b.events.keys()
    for name in a.events:
        assert a.events[name][0].tobytes() == b.events[name][0].tobytes(), name
        assert a.events[name][1].tobytes() == b.events[name][1].tobytes(), name
    assert a.terminated_by == b.terminated_by
    assert a.evaluations == b.evaluations


@pytest.mark.parametrize("method,reference", [("DOP853", ViaSolveIvp),
                                              ("RK45", RK45ViaSolveIvp)])
@pytest.mark.parametrize("dense", [True, False])
def test_the_stepped_loop_is_solve_ivps_bit_for_bit(method, reference, dense):
    """Events in both directions and either, a terminal one, dense output or none: the
    samples, the events' times and states, the stop, the evaluation count and the dense
    output (between the steps) as solve_ivp gives them."""
    kwargs = dict(args=(3.0,), events=oscillator_events(), dense=dense, profile="tight")
    mine = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], method=method, **kwargs)
    theirs = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], method=reference, **kwargs)
    same(mine, theirs)
    assert mine.terminated_by == "late" and len(mine.events["up"][0]) >= 2
    if dense:
        u = np.linspace(0.0, mine.t_final, 301)
        assert mine(u).tobytes() == theirs(u).tobytes()
        assert mine(1.2345).tobytes() == theirs(1.2345).tobytes()


@pytest.mark.parametrize("span", [(0.0, 40.0), (0.0, -25.0)])
def test_the_dense_output_at_many_points_is_solve_ivps_bit_for_bit(span):
    """The stepped run's dense output evaluates DOP853's interpolants at many t in one pass:
    the floats of solve_ivp's OdeSolution, forwards and backwards in t, at unsorted and
    repeated points, on the step boundaries themselves (the step chosen as OdeSolution
    chooses it), at the ends, one point alone, and in calls that reach steps already built
    and new ones; a run resumed at a stop_if event (its pieces joined) as well."""
    kwargs = dict(args=(3.0,), dense=True, profile="tight")
    mine = integrate(oscillator, span, [1.0, 0.0], **kwargs)
    theirs = integrate(oscillator, span, [1.0, 0.0], method=ViaSolveIvp, **kwargs)
    same(mine, theirs)
    rng = np.random.default_rng(3)
    lo, hi = sorted(span)
    for points in (rng.uniform(lo, hi, 7), rng.uniform(lo, hi, 2000), mine.t, mine.t[::-3],
                   np.array([lo, hi, lo, 0.5 * (lo + hi)]), np.array([mine.t[5]])):
        assert mine(points).tobytes() == theirs(points).tobytes()
    assert mine(mine.t[7]).tobytes() == theirs(mine.t[7]).tobytes()
    bounce = [event("top", lambda t, y, w: y[1], terminal=True, direction=-1,
                    stop_if=lambda t, y, w: t > 20.0)]
    mine = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], events=bounce, **kwargs)
    theirs = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], events=bounce, method=ViaSolveIvp,
                       **kwargs)
    same(mine, theirs)
    points = rng.uniform(0.0, mine.t_final, 999)
    assert mine(points).tobytes() == theirs(points).tobytes()


def test_event_values_give_the_events_of_their_functions():
    """``event_values`` (all events from one computation) stands for the events' functions:
    the same run as without it; with values that differ, a different one (it is used)."""
    def values(t, y, w):
        return [y[0], y[1] - 0.2, t - 30.0]

    kwargs = dict(args=(3.0,), events=oscillator_events(), dense=True, profile="tight")
    shared = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], event_values=values, **kwargs)
    same(shared, integrate(oscillator, (0.0, 40.0), [1.0, 0.0], method=ViaSolveIvp, **kwargs))
    blind = integrate(oscillator, (0.0, 40.0), [1.0, 0.0],
                      event_values=lambda t, y, w: [y[0], y[1] - 0.2, -1.0], **kwargs)
    assert shared.t_final == 30.0 and blind.t_final == 40.0 and blind.terminated_by is None


def _spied(monkeypatch, module):
    """([(args, kwargs)] of each call of ``module.integrate``, the door itself): the door
    recorded where ``module`` calls it."""
    calls = []

    def spy(*a, **kw):
        calls.append((a, kw))
        return integrate(*a, **kw)

    monkeypatch.setattr(module, "integrate", spy)
    return calls, integrate


def test_chapman_solve_shares_its_event_values_exactly(monkeypatch):
    """second_order.solve() gives event_values: its run (events, stop, samples) is the run of
    its events' own functions, evaluated one by one as solve_ivp does."""
    from glidecli.simulation import second_order as so

    calls, real = _spied(monkeypatch, so)
    k = math.sqrt((6371000.0 + 120000.0) / 7200.0)
    traj = so.solve(0.98, 1.2e-6, math.radians(-3.0), k, 0.3, ceiling=1.1e-6, ground=50.0,
                    slow=0.05, profile="full")
    (rhs, span, y0), kw = calls[0]
    assert rhs is chapman_rhs and kw["event_values"] is not None
    alone = real(rhs, span, y0, **dict(kw, event_values=None, method=ViaSolveIvp))
    same(traj, alone)
    assert traj.occurred("peak") and traj.terminated_by is not None
    # and at the run's own points the shared values are the functions', bit for bit
    for u, y in zip(traj.t, traj.y.T):
        shared = kw["event_values"](u, y, *kw["args"])
        assert shared == [ev.function(u, y, *kw["args"]) for ev in kw["events"]]


@pytest.mark.parametrize("model", ["flat", "spherical"])
def test_simulate_run_shares_its_event_values_exactly(monkeypatch, model):
    """run_model() gives event_values (ground, ceiling, apogee, slow, peak, heating from one
    evaluation of the equations): its run is the run of its events' own functions, evaluated
    one by one as solve_ivp does, and at the run's points the shared values are theirs."""
    from glidecli.simulation import run
    from glidecli.simulation.case import parse_case

    case = parse_case(
        "atmosphere: {model: us1976}\n"
        "vehicle: {ballistic_coefficient: 300, lift_to_drag: 0.3, nose_radius: 0.5}\n"
        "entry: {altitude: 85000, speed: 7400, flight_path_angle_deg: -3}\n"
        "stop: {altitude: 20000, speed: 600, time: 3000}\n", "<shared events>")
    calls, real = _spied(monkeypatch, run)
    mine = run.run_model(case, model, samples=2)
    (rhs, span, y0), kw = calls[0]
    assert kw["event_values"] is not None and len(kw["events"]) == 6
    traj = real(rhs, span, y0, **kw)
    alone = real(rhs, span, y0, **dict(kw, event_values=None, method=ViaSolveIvp))
    same(traj, alone)
    assert traj.occurred("peak") and traj.occurred("heating") and mine.terminated_by
    for t, y in zip(traj.t, traj.y.T):
        shared = kw["event_values"](t, y, *kw["args"])
        assert shared == [ev.function(t, y, *kw["args"]) for ev in kw["events"]]


def test_float_right_hand_sides_are_numpys_bit_for_bit():
    """chapman_rhs/chapman_state take u and the state as Python floats: the same numbers as
    numpy's scalars give (IEEE operations), and numpy's inf where a float would divide by 0."""
    rng = np.random.default_rng(7)
    for _ in range(300):
        u = np.float64(rng.uniform(0.01, 1.5))
        y = np.array([10 ** rng.uniform(-8, -1), rng.uniform(-1, 1) * 1e-2, 0.0, 0.0, 0.0])
        k, E = rng.uniform(20, 40), rng.uniform(0, 2)
        Z, dZ = y[0], y[1]              # numpy's scalars, the old arithmetic
        s = (dZ - Z / u) / k
        c = 0.0 if s <= -1.0 or s >= 1.0 else math.sqrt((1.0 - s) * (1.0 + s))
        d2 = ((dZ - Z / u) + (1.0 - u * u) * c ** 4 / (u * Z) - k * E * c * c * c) / u
        got = chapman_rhs(u, y, k, E)
        assert got[1] == (((dZ - Z / u) + (1.0 - u * u) * (c * c) * (c * c) / (u * Z)
                           - k * E * (c * c) * c) / u)
        assert math.isclose(got[1], d2, rel_tol=1e-12, abs_tol=1e-300)
        assert got[2] == -c / (u * Z) and chapman_state(u, y, k, E)[3] == s
    with np.errstate(divide="ignore", invalid="ignore"):      # u = 0: numpy's inf, no raise
        at_zero = chapman_rhs(np.float64(0.0), np.array([1e-3, 0.1, 0, 0, 0]), 30.0, 0.0)
        state = chapman_state(np.float64(0.0), np.array([1e-3, 0.1, 0, 0, 0]), 30.0, 0.0)
    assert math.isnan(at_zero[2]) and state[3] == -math.inf     # as numpy computed them


def test_a_budget_ends_the_same_runs():
    """The budget counts the dense output's evaluations of every step (built or not), as
    solve_ivp's eager dense output made them: the run that fits and the run that does not are
    the same as through solve_ivp, and so is the count."""
    kwargs = dict(args=(3.0,), events=oscillator_events(), dense=True, profile="tight")
    full = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], **kwargs)
    fits = integrate(oscillator, (0.0, 40.0), [1.0, 0.0], budget=full.evaluations, **kwargs)
    assert fits.evaluations == full.evaluations
    for method in ("DOP853", ViaSolveIvp):
        with pytest.raises(IntegrationError, match=f"more than {full.evaluations - 1:,} eval"):
            integrate(oscillator, (0.0, 40.0), [1.0, 0.0], budget=full.evaluations - 1,
                      method=method, what="x", **kwargs)


def test_the_doors_checks_hold_on_the_stepped_loop():
    """Failure, a required event missed, no terminal event: each an
    IntegrationError naming what was integrated, as through solve_ivp."""
    def blow_up(t, y):
        return [y[0] * y[0]]

    for method in ("DOP853", ViaSolveIvp):
        with pytest.raises(IntegrationError, match="^x: the integrator failed: Required step"):
            integrate(blow_up, (0.0, 2.0), [1.0], what="x", method=method)
        with pytest.raises(IntegrationError, match="expected event 'never' did not occur"):
            integrate(oscillator, (0.0, 1.0), [1.0, 0.0], args=(3.0,), method=method,
                      events=[event("never", lambda t, y, w: y[0] - 5, required=True)])
        with pytest.raises(IntegrationError, match="no terminal event"):
            integrate(oscillator, (0.0, 1.0), [1.0, 0.0], args=(3.0,), method=method,
                      events=[event("low", lambda t, y, w: y[0] + 5, terminal=True)],
                      require_terminal=True)


def test_a_resumed_run_is_solve_ivps():
    """stop_if resumes a run at an apogee that does not end it: the pieces joined the same."""
    def ball(t, y):
        return [y[1], -1.0 - 0.05 * y[1] * abs(y[1]) + (3.0 if y[0] < 0 else 0.0)]

    apogee = event("apogee", lambda t, y: y[1], terminal=True, direction=-1,
                   stop_if=lambda t, y: y[0] > 100.0)
    kwargs = dict(events=[apogee], dense=True, profile="tight")
    mine = integrate(ball, (0.0, 60.0), [0.0, 6.0], **kwargs)
    theirs = integrate(ball, (0.0, 60.0), [0.0, 6.0], method=ViaSolveIvp, **kwargs)
    same(mine, theirs)
    assert len(mine.events["apogee"][0]) >= 2
    u = np.linspace(0.0, mine.t_final, 200)
    assert mine(u).tobytes() == theirs(u).tobytes()


def test_the_stepped_loop_runs_only_on_the_scipy_releases_it_reproduces(monkeypatch):
    """The loop replays scipy's solver state, so it drives only the releases it was checked
    against (STEPPED_SCIPY); with any other scipy, solve_ivp drives every method (the tests
    above then compare solve_ivp with itself: they prove the loop on the releases it runs on)."""
    import importlib

    import scipy

    door = importlib.import_module("glidecli.motion.integrate")

    low, high = door.STEPPED_SCIPY
    installed = door._scipy_release(scipy.__version__)
    assert (door._stepped_method("DOP853") is DOP853) == (low <= installed <= high)
    assert door._stepped_method("Radau") is None
    for version, stepped in [("1.15.0", True), ("1.17.1", True), ("1.16.0rc1", True),
                             ("1.14.1", False), ("1.18.0", False), ("2.0.0.dev0", False),
                             ("nightly", False), ("1", False)]:
        monkeypatch.setattr(scipy, "__version__", version)
        assert (door._stepped_method("DOP853") is DOP853) is stepped, version
        assert (door._stepped_method(RK45) is RK45) is stepped, version
