"""A vision student of a drawn world: refused before any work when it would distil on the val or test layouts,
or from a teacher trained on another family."""

import copy

import pytest
import yaml

from pafl.vision.pipeline import teacher_config
from tests.helpers import composed


def _teacher(tmp_path, world):
    run = copy.deepcopy(composed(f"world={world}"))
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    return tmp_path / "model_0.pt"


def test_a_student_never_distils_on_the_test_layouts(tmp_path):
    cfg = copy.deepcopy(composed("world=drawn_forest", "world.split=test"))
    with pytest.raises(ValueError, match=r"world.split='test': a student distils on the training layouts only"):
        teacher_config(cfg, _teacher(tmp_path, "drawn_forest"))


@pytest.mark.parametrize("teacher_world", ["drawn_rooms", "columns"])
def test_a_student_distils_from_a_teacher_of_its_family(tmp_path, teacher_world):
    cfg = copy.deepcopy(composed("world=drawn_forest"))
    with pytest.raises(ValueError, match=r"world.family: the teacher .* was trained on '(office_rooms|columns)', this "
                                         r"student distils on drawn 'columns_forest' layouts"):
        teacher_config(cfg, _teacher(tmp_path, teacher_world))


def test_a_student_of_the_same_family_passes(tmp_path):
    cfg = copy.deepcopy(composed("world=drawn_forest"))
    out = teacher_config(cfg, _teacher(tmp_path, "drawn_forest"))
    assert out["world"]["family"]["name"] == "columns_forest"
