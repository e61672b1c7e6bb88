"""pafl-paths: guiding paths and their classical plans under several path.* settings, side by side."""

import json

import pytest

from pafl.cli.paths import main, markdown_table, path_rows, setting_overrides


def test_setting_overrides_parse_and_name_a_bad_field():
    assert setting_overrides("") == []
    assert setting_overrides("samples=1200, seed=1") == ["path.samples=1200", "path.seed=1"]
    assert setting_overrides("path.clearance=0.35") == ["path.clearance=0.35"]
    with pytest.raises(ValueError, match=r"--set 'samples'.*'samples'"):
        setting_overrides("samples")


def test_rows_per_setting_and_case_with_the_faster_route_found():
    """Columns case 2: the default PRM route bends round a column into a zig-zag; 1200 samples find a straighter
    route whose collision-free plan is faster (measured 0.999 s vs 0.945 s); the straight-line PMM bound is the
    same for both, and every plan is slower than it."""
    rows = path_rows(["world=columns", "quad=planner"], ["", "samples=1200"], cases=[2], progress=False)
    assert [(r["setting"], r["case"]) for r in rows] == [("", 2), ("samples=1200", 2)]
    default, dense = rows
    assert default["pmm_bound_s"] == dense["pmm_bound_s"]
    assert dense["length_m"] < default["length_m"] and dense["plan_time_s"] < default["plan_time_s"]
    assert all(r["plan_time_s"] > r["pmm_bound_s"] for r in rows)
    table = markdown_table(rows)
    assert f"**{dense['plan_time_s']:.3f} s**" in table and f"**{default['plan_time_s']:.3f} s**" not in table


def test_main_prints_json_lines_and_writes_them(tmp_path, capsys):
    out = tmp_path / "paths.jsonl"
    main(["world=columns", "--cases", "0", "--no-plan", "--out", str(out)])
    printed = capsys.readouterr().out
    (row,) = [json.loads(line) for line in out.read_text().splitlines()]
    assert row["world"] == "columns" and row["case"] == 0 and "plan_time_s" not in row
    assert json.dumps(row) in printed and "| (config) |" in printed


def test_a_bad_setting_is_one_line_on_stderr(capsys):
    with pytest.raises(SystemExit) as e:
        main(["world=columns", "--no-plan", "--set", "samplez=3"])
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "samplez" in err[0]


def test_doorways_mode_rows_and_table(tmp_path, capsys):
    """--doorways on a one-door map: one row per route with the bound and where it crosses the doorway, above the
    straight-line bound, and the bound on the flights as evaluated; the table marks the fastest route."""
    import yaml

    from tests.worlds.test_rooms import _corridor

    spec = _corridor()
    spec["rooms"].append({"name": "n", "min": [-10, 9, 0], "max": [10, 10, 3]})  # a room no route reaches
    f = tmp_path / "corridor.yaml"
    f.write_text(yaml.safe_dump(spec))
    out = tmp_path / "bounds.jsonl"
    main(["world=office", f"world.file={f}", "--doorways", "--out", str(out)])
    (row,) = [json.loads(line) for line in out.read_text().splitlines()]
    assert row["route"] == ["door"] and row["case"] == 0 and row["bound_s"] > row["straight_bound_s"]
    assert row["crossings_xy"] == [[0.0, 2.15]]
    assert row["flown_bound_s"] < row["bound_s"]  # the goal within waypoint_radius, the start in its spread cube
    assert (f"| 0 | {row['straight_bound_s']:.3f} | **door {row['bound_s']:.3f}** | {row['flown_bound_s']:.3f} |"
            in capsys.readouterr().out)


def test_doorways_mode_on_a_world_without_rooms_is_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        main(["world=columns", "--doorways"])
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no rooms and doorways" in err[0]
