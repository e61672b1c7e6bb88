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


SMALL = ("world.splits.train=[0,2]", "world.splits.val=[100000,2]", "world.splits.test=[200000,1]")
TOY = ("student.collect.num_envs=8", "student.collect.steps=30", "student.hidden_dims=[32,32]", "encoder.latent_dim=16",
       "encoder.channels=[4,8,8]", "encoder.decoder_hidden=[32,64]", "encoder.train.epochs=1",
       "encoder.train.batch_size=64", "distill.rounds=1", "distill.steps_per_round=10", "distill.epochs=2",
       "distill.batch_size=64", "distill.validate_runs=3")


def test_a_drawn_student_validates_and_is_evaluated_on_the_validation_layouts(tmp_path):
    """The shipped rooms teacher distilled at toy budgets on 2 training layouts: DAgger's validation flies every case
    of the first validation layouts that hold ``validate_runs`` flights, the final check every validation case."""
    from pafl.vision.pipeline import run_pipeline

    cfg = composed("experiment=drawn_student", *SMALL, *TOY)
    res = run_pipeline(cfg, tmp_path / "run", progress=False)
    rounds = [h for h in res["distill"]["history"] if "kept_round" not in h]
    assert [h["validation_runs"] for h in rounds] == [4, 4]  # 3 flights asked: both cases of 2 layouts
    teacher, student = res["eval"]
    assert (teacher["policy"], student["policy"]) == ("teacher", "student")
    assert teacher["layouts"] == 2 and teacher["seeds"] == "seeds 100000-100001" and teacher["flights"] == 4
    assert teacher["success_rate"] >= 0.75  # the shipped teacher (94 % on the 100 validation layouts)
    assert res["bar"][0]["world"] == "office_rooms" and res["bar"][0]["teacher_success"] == teacher["success_rate"]
    table = (tmp_path / "run" / "table.md").read_text()
    assert "2 validation layouts (seeds 100000-100001)" in table and "test layouts" not in table


def test_a_student_takes_the_teachers_observation(tmp_path):
    """A drawn-world teacher labels from the observation it learnt on (perceive): the student's env observes so."""
    run = copy.deepcopy(composed("experiment=drawn_teacher", "world=drawn_rooms"))
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    cfg = copy.deepcopy(composed("experiment=drawn_student", "env.observation.name=state"))
    out = teacher_config(cfg, tmp_path / "model_0.pt")
    assert out["env"]["observation"] == run["env"]["observation"] and out["env"]["observation"]["name"] == "perceive"


def test_a_student_flies_through_its_teachers_action_layer(tmp_path):
    """A hard-wired yaw teacher's labels are commands for env.action=yaw_to_velocity: its student flies that layer."""
    run = copy.deepcopy(composed("experiment=drawn_teacher", "world=drawn_rooms", "env.action.name=yaw_to_velocity"))
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    cfg = copy.deepcopy(composed("experiment=drawn_student"))
    assert cfg["env"]["action"]["name"] == "ctbr"
    assert teacher_config(cfg, tmp_path / "model_0.pt")["env"]["action"]["name"] == "yaw_to_velocity"


def test_a_student_may_distil_on_fewer_training_layouts_than_its_teacher(tmp_path):
    run = copy.deepcopy(composed("experiment=drawn_teacher", "world=drawn_rooms"))
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    cfg = copy.deepcopy(composed("experiment=drawn_student", "world.splits.train=[0,64]"))
    teacher_config(cfg, tmp_path / "model_0.pt")  # the family's settings match; the seeds need not
    other = copy.deepcopy(composed("experiment=drawn_student", "world.family.rooms=4"))
    with pytest.raises(ValueError, match=r"trained with other world.family than this experiment's \(its: \{"):
        teacher_config(other, tmp_path / "model_0.pt")
    # guiding paths planned around other obstacles give the teacher other γ(t): refused, naming the key
    routed = copy.deepcopy(composed("experiment=drawn_student", "world.route_around=structure"))
    with pytest.raises(ValueError, match=r"other world.route_around than this experiment's \(its: 'all'; this "
                                         r"experiment's: 'structure'\)"):
        teacher_config(routed, tmp_path / "model_0.pt")
    # a teacher saved before world.route_around existed planned around everything: its default
    del run["world"]["route_around"]
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    teacher_config(cfg, tmp_path / "model_0.pt")


@pytest.mark.parametrize("world", [("world=drawn_rooms",), ("world=columns",)])
def test_a_student_is_told_the_route_only_of_a_floor_plan(world):
    """student.inputs with route: refused where the guiding path was planned around every obstacle (a fixed map, a
    drawn bank's default), taken on a bank routed around its structure."""
    from pafl.vision.pipeline import check_route_input

    route = "student=mlp", "student.inputs=[velocity,rotation,next_target,route]"
    with pytest.raises(ValueError, match=r"student.inputs: 'route' tells the student the guiding path.*"
                                         r"world.route_around=structure"):
        check_route_input(copy.deepcopy(composed(*world, *route)))
    if world == ("world=drawn_rooms",):
        check_route_input(copy.deepcopy(composed(*world, *route, "world.route_around=structure")))
