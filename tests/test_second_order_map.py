"""The measured map behind the second_order verdict, recomputed (600 integrations: slow)."""
from __future__ import annotations

import pytest

from glidecli.simulation.second_order import map_cell, map_cells

# documented in glidecli/data/SIMULATE.md: the second-order peak load's error [%] against the
# spherical integration at circular speed, gamma1 = -0.5 ... -45 deg
CIRCULAR = {0.0: (-1.7, -1.0, -0.2, -0.3, -0.8, -1.2, -1.3, -1.4, -1.3, -0.9),
            0.3: (-3.3, -1.1, -1.4, +2.7, +0.2, -1.5, -3.0, -5.0, -7.5, -9.8),
            1.0: (+16.0, +15.4, +9.8, +2.8, +0.7, -0.9, -2.8, -6.2, -12.1, -20.7)}


@pytest.mark.slow
def test_the_measured_map_bounds_the_verdict():
    cells = [map_cell(*c) for c in map_cells()]
    assert len(cells) == 600
    inside = [c for c in cells if c["inside"]]
    assert len(inside) == 217
    assert max(abs(c["rel_load"]) for c in inside) <= 0.07
    assert max(abs(c["rel_heat"]) for c in inside) <= 0.07
    ballistic = [c for c in inside if c["E"] == 0]
    assert max(abs(c["rel_load"]) for c in ballistic) <= 0.022
    assert max(abs(c["rel_heat"]) for c in ballistic) <= 0.035
    assert all(c["inside"] is not None for c in cells)
    for E, row in CIRCULAR.items():
        got = [100 * c["rel_load"] for c in cells
               if c["E"] == E and c["speed_ratio"] == 1.0 and c["beta"] == 1000.0]
        assert got == pytest.approx(row, abs=0.051), E
