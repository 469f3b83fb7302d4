"""The measured map behind the second_order verdict, recomputed (600 verdicts, the cells
that carry an assertion integrated: slow)."""
from __future__ import annotations

import pytest

from glidecli.simulation.second_order import map_case, map_cell, map_cells, predict_second_order

# documented in glidecli/data/SIMULATE.md: the second-order peak load's error [%] against the
# spherical integration at circular speed, gamma1 = -0.5 ... -45 deg
CIRCULAR = {0.0: (-1.7, -1.0, -0.2, -0.3, -0.8, -1.2, -1.3, -1.4, -1.3, -0.9),
            0.3: (-3.3, -1.1, -1.4, +2.7, +0.2, -1.5, -3.0, -5.0, -7.5, -9.8),
            1.0: (+16.0, +15.4, +9.8, +2.8, +0.7, -0.9, -2.8, -6.2, -12.1, -20.7)}


def _circular(cell):
    ratio, _, E, beta = cell
    return ratio == 1.0 and beta == 1000.0 and E in CIRCULAR


@pytest.mark.slow
def test_the_measured_map_bounds_the_verdict():
    """The verdict of every cell (the theory alone), and the spherical integration of the
    cells an assertion reads: those inside (the 7% promise and its zero-lift bounds) and the
    circular-speed rows SIMULATE.md quotes.  A cell outside the domain promises nothing, so
    its integration (map_cell's) is not run: 227 of the 600 cells are integrated, with the
    same assertions as when all were."""
    cells = map_cells()
    assert len(cells) == 600
    theory = {c: predict_second_order(map_case(*c)) for c in cells}
    verdicts = {c: so.inside for c, so in theory.items()}
    assert all(v is not None for v in verdicts.values())
    measured = {c: map_cell(*c, prediction=theory[c]) for c in cells
                if verdicts[c] or _circular(c)}
    inside = [m for c, m in measured.items() if verdicts[c]]
    assert len(inside) == sum(map(bool, verdicts.values())) == 217
    assert max(abs(c["rel_load"]) for c in inside) <= 0.07
    assert max(abs(c["rel_heat"]) for c in inside) <= 0.07
    ballistic = [c for c in inside if c["E"] == 0]
    assert max(abs(c["rel_load"]) for c in ballistic) <= 0.022
    assert max(abs(c["rel_heat"]) for c in ballistic) <= 0.035
    for E, row in CIRCULAR.items():
        got = [100 * m["rel_load"] for c, m in measured.items()
               if c[2] == E and _circular(c)]
        assert got == pytest.approx(row, abs=0.051), E
