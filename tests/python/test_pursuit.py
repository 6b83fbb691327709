"""Min-max pursuit from Python: link times against the closed-form transfer of the relative
state (thesis 5.5), the tree rule against its definition recomputed here, the existence check."""
import numpy as np
import pytest

import mast


def test_link_time_is_the_transfer_of_the_relative_state_under_the_bound_difference():
    rng = np.random.default_rng(11)
    for _ in range(200):
        z, zdot = rng.uniform(-5, 5, 2)
        bp = rng.uniform(0, 2)
        bi = bp + rng.uniform(0.1, 2)
        link = mast.pursuit_link_time(z, zdot, bi, bp)
        exact = mast.time_optimal_transfer(z, zdot, 0.0, 0.0, bi - bp)
        assert link["worst_case_time_s"] == exact["duration_s"]
        assert link["first_arc_s"] == exact["first_arc_s"]


def test_tree_rule_is_the_largest_link_time():
    parent = [-1, 0, 0, 1, 3]
    bound = [0.5, 1.0, 1.2, 1.6, 2.5]
    position = [0.0, 1.0, -2.0, 3.0, 0.5]
    velocity = [0.2, 0.0, 1.0, -1.0, 0.3]
    b = mast.tree_time_bound(parent, bound, position, velocity)
    times = {}
    for i, p in enumerate(parent):
        if p < 0:
            continue
        times[i] = mast.pursuit_link_time(position[i] - position[p], velocity[i] - velocity[p],
                                          bound[i], bound[p])["worst_case_time_s"]
    assert b["upper_bound_s"] == pytest.approx(max(times.values()), rel=1e-15)
    assert b["critical_follower"] == max(times, key=times.get)
    assert {l["follower"]: l["worst_case_time_s"] for l in b["links"]} == pytest.approx(times)
    assert b["certified_lower_bound_s"] <= b["upper_bound_s"]


def test_invalid_links_and_trees_raise_value_error():
    with pytest.raises(ValueError, match="1"):
        mast.pursuit_link_time(1.0, 0.0, 1.0, 1.5)  # follower not faster than its parent
    with pytest.raises(ValueError):
        mast.tree_time_bound([-1, 0], [1.0, 0.5], [0, 1], [0, 0])
    with pytest.raises(ValueError, match="position_m"):
        mast.tree_time_bound([-1, 0], [1.0, 2.0], [0], [0, 0])


def test_existence_condition_names_the_failure():
    ok = mast.pursuit_existence(1.0, 0.5, 5.0, 2.0, 1.0)
    assert ok["holds"] and ok["range_margin_m"] == 4.0
    assert ok["min_accel_bound_follower_mps2"] == pytest.approx(1.0 + 0.25 / 8)
    out = mast.pursuit_existence(6.0, 0.0, 5.0, 2.0, 1.0)
    assert not out["holds"] and out["status"] == "outside_range" and out["message"]
