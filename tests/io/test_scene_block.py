"""The ``scene`` block of a case file: written relative to the case's folder in the
case's units, read back the same; a missing or changed file is a note, a damaged
block an error naming its field (which the case file turns into a warning)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from otm.core.files.scene_block import SceneBlockError, scene_from_dict, scene_to_dict
from otm.core.files.scene_files import file_sha256
from otm.core.model.scene import PointLayer, Scene, Underlay
from otm.core.model.scene_points import Frame
from otm.core.model.units import FOOT, US


def scene_in(folder: Path) -> Scene:
    (folder / "img").mkdir()
    image = folder / "img" / "diagram.png"
    image.write_bytes(b"\x89PNG not really")
    points = folder / "survey.txt"
    points.write_text("1 100 200 0 T0\n2 110 200 0 T1\n")
    underlay = Underlay(str(image), file_sha256(image), (0.03, 0.0, -3.0, 0.0, -0.03, 6.0),
                        ((1.0, 2.0), (401.0, 2.0)), 12.192, None, None,
                        ((10.0, 20.0), (500.0, 20.0)), 0.4, False)
    layer = PointLayer(str(points), "PNEZD", "ft", Frame(200 * FOOT, 100 * FOOT, 0.25),
                       sha256=file_sha256(points))
    return Scene(underlay, (layer,))


def test_round_trip_relative_to_the_case(tmp_path: Path) -> None:
    scene = scene_in(tmp_path)
    block = scene_to_dict(scene, tmp_path, US)
    assert block["underlay"]["path"] == "img/diagram.png"
    assert block["underlay"]["scale_distance"] == pytest.approx(40.0)  # ft
    assert block["points"][0]["frame"] == {"east": pytest.approx(200.0),
                                           "north": pytest.approx(100.0),
                                           "angle": pytest.approx(math.degrees(0.25))}
    read, notes = scene_from_dict(block, tmp_path, US)
    assert notes == []
    assert read.underlay.placement == pytest.approx(scene.underlay.placement, abs=1e-12)
    assert read.underlay.scale_distance == pytest.approx(scene.underlay.scale_distance)
    assert (read.underlay.path, read.underlay.axis_points, read.underlay.opacity,
            read.underlay.visible) == (scene.underlay.path, scene.underlay.axis_points, 0.4,
                                       False)
    assert read.layers[0].frame.east == pytest.approx(scene.layers[0].frame.east)
    assert read.layers[0].path == scene.layers[0].path
    assert [p.description for p in read.layers[0].points] == ["T0", "T1"]


def test_missing_and_changed_files_are_notes(tmp_path: Path) -> None:
    block = scene_to_dict(scene_in(tmp_path), tmp_path, US)
    (tmp_path / "img" / "diagram.png").unlink()
    (tmp_path / "survey.txt").write_text("1 100 200 0 T0\n")
    read, notes = scene_from_dict(block, tmp_path, US)
    assert read.underlay is not None  # kept, so that saving keeps it
    assert any("diagram.png is missing; the scene opens without it" in n for n in notes)
    assert any("survey.txt has changed since it was placed" in n for n in notes)


@pytest.mark.parametrize(("change", "message"), [
    (lambda b: b["underlay"].update(placement=[1, 2]), "underlay.placement"),
    (lambda b: b["points"][0].update(order="PDQ"), "points.0.order"),
    (lambda b: b["points"][0]["frame"].update(angle="north"), "points.0.frame.angle"),
    (lambda b: b.update(colour="red"), "colour: is not a field"),
])
def test_a_damaged_block_names_its_field(tmp_path: Path, change, message) -> None:
    block = scene_to_dict(scene_in(tmp_path), tmp_path, US)
    change(block)
    with pytest.raises(SceneBlockError, match=message):
        scene_from_dict(block, tmp_path, US)


def test_a_case_file_keeps_its_scene(tmp_path: Path) -> None:
    import json

    from otm.core.files.casefile import (
        CaseDocument,
        case_digest,
        read_document,
        read_example,
        save_document,
    )

    case = read_example()[0]
    scene = scene_in(tmp_path)
    (tmp_path / "cases").mkdir()
    path = tmp_path / "cases" / "case.otm"
    save_document(CaseDocument(case, scene=scene), path)
    data = json.loads(path.read_text())
    assert data["scene"]["underlay"]["path"] == "../img/diagram.png"
    assert data["scene"]["points"][0]["path"] == "../survey.txt"
    read, notes = read_document(path)
    assert notes == []
    assert read.case == case
    assert case_digest(read.case) == case_digest(case)  # not an input
    assert read.scene.underlay.path == str(tmp_path / "img" / "diagram.png")
    # A missing underlay opens with a note, and saving keeps it in the block.
    Path(scene.underlay.path).unlink()
    read, notes = read_document(path)
    assert any("is missing; the scene opens without it" in n for n in notes)
    save_document(read, path)
    assert json.loads(path.read_text())["scene"]["underlay"]["path"] == "../img/diagram.png"
    # A damaged block is a warning; the case still opens.
    data["scene"]["underlay"]["opacity"] = "half"
    path.write_text(json.dumps(data))
    read, notes = read_document(path)
    assert read.scene.empty
    assert any(n.startswith("scene.underlay.opacity") for n in notes)
