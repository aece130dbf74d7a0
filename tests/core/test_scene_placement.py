"""The underlay's placement (pixels to the case frame) and the scene's edits of
the case: pure functions, checked against points worked out by hand."""

from __future__ import annotations

import math

import pytest

from otm.core.files.casefile import read_example
from otm.core.model.scene import apply, framed, invert, scale_map, world_file_map
from otm.core.model.scene_edit import (
    add_template,
    inside_outline,
    move_template,
    set_rest,
    template_positions,
    turn_template,
)


def test_scale_then_frame() -> None:
    plan = scale_map((0, 0), (100, 0), 5.0)  # 0.05 m a pixel, rows down
    assert apply(plan, 0, 100) == pytest.approx((0, -5))
    # origin at pixel (10, 10), x axis towards pixel (10, -90): straight up the image
    m = framed(plan, (10, 10), (10, -90))
    assert apply(m, 10, 10) == pytest.approx((0, 0))
    assert apply(m, 10, -10) == pytest.approx((1, 0))  # 20 px up: 1 m along x
    assert apply(m, 0, 10) == pytest.approx((0, 0.5))  # 10 px left of the axis: y +
    u, v = apply(invert(m), 1.0, 0.5)
    assert (u, v) == pytest.approx((0, -10))


def test_world_file_uses_pixel_centres() -> None:
    m = world_file_map((0.5, 0.0, 0.0, -0.5, 100.25, 199.75), 1.0)
    assert apply(m, 0.5, 0.5) == pytest.approx((100.25, 199.75))  # the first pixel's centre
    assert apply(m, 0, 0) == pytest.approx((100.0, 200.0))


@pytest.mark.parametrize(("p1", "p2", "d"), [((0, 0), (0, 0), 1.0), ((0, 0), (1, 0), 0.0)])
def test_bad_scale(p1, p2, d) -> None:
    with pytest.raises(ValueError, match=r"same pixel|greater than 0"):
        scale_map(p1, p2, d)


def test_scene_edits_switch_to_xy_and_keep_positions() -> None:
    case = read_example()[0]
    before = template_positions(case)
    moved = move_template(case, 3, 20.0, -1.0)
    assert moved.path_input == "xy"
    after = template_positions(moved)
    assert after[3] == (20.0, -1.0)
    assert after[4] == pytest.approx(before[4])
    added = add_template(moved, after[-1][0] + 5, after[-1][1])
    assert len(added.templates) == len(case.templates) + 1
    assert added.templates[-1].yaw == case.templates[-1].yaw
    turned = turn_template(case, 1, math.radians(170))
    assert math.degrees(turned.templates[1].yaw) == pytest.approx(-190)
    assert set_rest(case, 1.0, 2.0).rest.x == 1.0
    assert inside_outline(1.0, 0.2, 0, 0, 0, 4, 2)
    assert not inside_outline(0.2, 1.2, 0, 0, 0, 4, 2)
