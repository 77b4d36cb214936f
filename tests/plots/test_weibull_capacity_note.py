"""The Weibull figure says when V_m lies beyond the deck's capacity (and only then)."""
import numpy as np

from app.plots.seakeeping import weibull_data
from tests.plots.test_seakeeping_plot_data import weibull_cell


def test_weibull_figure_notes_a_vm_beyond_the_deck_capacity():
    maxima = (3.0 * np.random.default_rng(5).weibull(1.4, 120)).tolist()
    cell = weibull_cell(maxima)  # V_m 12.3 m^3
    beyond = weibull_data({**cell, "deck_capacity_m3": 10.0, "vm_exceeds_deck_capacity": True}, maxima)
    assert any("exceeds the deck's capacity of 10.0 m^3" in n for n in beyond.notes)
    for extra in ({"deck_capacity_m3": 100.0, "vm_exceeds_deck_capacity": False}, {}):
        within = weibull_data({**cell, **extra}, maxima)
        assert not any("capacity" in n for n in within.notes)
