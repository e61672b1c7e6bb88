"""pafl-generalise: a shipped drawn-world teacher and a fixed-map Table I row flown on unseen test layouts; the rows,
their intervals and the test seed range in every table; bad manifests named."""

import json

import pytest
import yaml

from pafl.cli import generalise as cli


def test_rows_carry_success_interval_and_the_test_seeds(tmp_path):
    manifest = tmp_path / "generalise.yaml"
    manifest.write_text(yaml.safe_dump({"rooms": {"world": "drawn_rooms", "fixed_map": "office",
                                                  "policies": {"teacher_pa": "assets/generalise/rooms/teacher_pa"}}}))
    out = tmp_path / "out"
    cli.main(["--manifest", str(manifest), "--layouts", "2", "--no-classical", "--out", str(out)])
    rows = json.loads((out / "generalise.json").read_text())
    names = [r["policy"] for r in rows]
    assert "teacher_pa" in names and "teacher_pa_fixed_map" in names and "student_pa_fixed_map" in names
    for r in rows:
        assert r["family"] == "rooms" and r["layouts"] == 2 and r["flights"] == 4
        assert r["seeds"] == "seeds 200000-200001"
        assert 0.0 <= r["success_lo"] <= r["success_rate"] <= r["success_hi"] <= 1.0
        assert (r["time_mean_s"] is None) == (r["success_rate"] == 0.0)
    md = (out / "generalise.md").read_text()
    assert "rooms: 2 test layouts (seeds 200000-200001)" in md and (out / "generalise.png").is_file()


def test_bad_manifest_and_families(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"forest": {"world": "drawn_forest", "layouts": 3}}))
    with pytest.raises(SystemExit):
        cli.main(["--manifest", str(bad), "--out", str(tmp_path / "o")])
    with pytest.raises(ValueError, match="forest: give"):
        cli.read_manifest(bad)
    good = tmp_path / "good.yaml"
    good.write_text(yaml.safe_dump({"forest": {"world": "drawn_forest"}}))
    with pytest.raises(SystemExit):
        cli.main(["--manifest", str(good), "--families", "meadow", "--out", str(tmp_path / "o")])


def test_more_layouts_than_the_split_holds_is_refused():
    from pafl.cli.common import compose
    from pafl.eval.generalise import heldout_bank

    with pytest.raises(ValueError, match=r"--layouts 500: the test split holds 128 layouts"):
        heldout_bank(compose(["world=drawn_forest"])["world"], count=500)


def test_a_policy_flies_the_test_layouts_on_the_paths_it_learnt_on():
    """A drawn-world run routed around its structure flies the family's test layouts with paths around the walls
    only; a run of the family's default and a fixed-map run keep the family's section."""
    from pafl.cli.common import compose
    from pafl.eval.generalise import policy_world

    family = compose(["world=drawn_rooms"])["world"]
    routed = policy_world(family, compose(["world=drawn_rooms", "world.route_around=structure"]))
    assert routed == {**family, "route_around": "structure"} and family["route_around"] == "all"
    assert policy_world(family, compose(["world=drawn_rooms"])) == family
    assert policy_world(family, compose(["world=office"])) == family
