"""The experiment schema rejects malformed files before anything runs, naming the key."""

from __future__ import annotations

import copy
import functools
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.scenarios.conftest import CONFIGS, standing_document
from wbc.config import ExperimentConfig, load_config, parse_config
from wbc.exceptions import ConfigError
from wbc.model import RobotModel
from wbc.scenarios import Experiment, build_model, check_names

icub = functools.cache(RobotModel.icub)


def test_every_bundled_config_is_valid_and_names_resolve():
    for path in CONFIGS.values():
        config = load_config(path)
        assert isinstance(config, ExperimentConfig)
        check_names(config, build_model(config, path.parent), str(path))


@pytest.mark.parametrize("change, key, expected", [
    ({"duration": -1.0}, "duration", "greater than 0"),
    ({"duration": "long"}, "duration", "valid number"),
    ({"dt": math.nan}, "dt", "finite"),
    ({"dt": 2.0, "duration": 1.0}, "(top level)", "must not exceed"),
    ({"colour": "red"}, "colour", "Extra inputs"),
    ({"tasks": [{"name": "posture", "type": "joint", "kp": -1.0}]}, "tasks[0].kp", "greater than"),
    ({"tasks": [{"name": "posture", "type": "joint", "kp": "10"}]}, "tasks[0].kp", "valid number"),
    ({"tasks": [{"name": "p", "type": "teleport"}]}, "tasks[0]", "does not match"),
    ({"tasks": [{"type": "joint"}]}, "tasks[0].name", "Field required"),
    ({"tasks": [{"name": "a", "type": "frame", "frame": "chest", "target": {"position": [1, 2]}}]},
     "tasks[0].target.position", "at least 3"),
    ({"environment": {"objects": [{"name": "box", "joint": "free",
                                   "geometry": {"kind": "box", "size": [0.1, 0.1, 0.1]}}]}},
     "environment.objects[0]", "needs a positive 'mass'"),
    ({"environment": {"objects": [{"name": "box", "joint": "free", "mass": -0.1,
                                   "geometry": {"kind": "box", "size": [0.1, 0.1, 0.1]}}]}},
     "environment.objects[0].mass", "greater than 0"),
    ({"environment": {"objects": [{"name": "ball", "geometry": {"kind": "sphere"}}]}},
     "environment.objects[0].geometry", "needs 'radius'"),
    ({"events": [{"name": "e", "when": {"tim": 1.0}, "do": [{"activate": "posture"}]}]},
     "events[0].when", "one of the keys"),
    ({"events": [{"name": "e", "when": {"time": 1.0}, "do": []}]}, "events[0].do", "at least 1"),
    ({"events": [{"name": "e", "when": {"time": 1.0}, "do": [{"weight": "posture", "value": -1}]}]},
     "events[0].do[0].value", "greater than or equal"),
    ({"events": [{"name": "e", "when": {"time": 1.0}, "do": [{"level": "posture", "value": -1}]}]},
     "events[0].do[0].value", "greater than or equal"),
    ({"controller": {"strategy": "lexicographic"}}, "controller.strategy", "'weighted'"),
    ({"controller": {"position_limits": {"l_knee": [0.1, -0.1]}}}, "controller", "below upper"),
])
def test_malformed_values_name_their_key(change, key, expected):
    with pytest.raises(ConfigError) as error:
        parse_config(standing_document(**change), "standing.yaml")
    message = str(error.value)
    assert f"standing.yaml: {key}:" in message and expected in message, message


@pytest.mark.parametrize("change, key, name", [
    ({"robot": {"joints": {"l_kneee": 0.1}}}, "robot.joints", "l_kneee"),
    ({"tasks": [{"name": "hand", "type": "frame", "frame": "l_hand_plam"}]}, "tasks[0].frame",
     "l_hand_plam"),
    ({"tasks": [{"name": "p", "type": "joint", "joints": ["torso_pitch"], "target": {"l_knee": 1}}]},
     "tasks[0].target", "l_knee"),
    ({"controller": {"backend": "gurobi", "contacts": [{"frames": ["lf1"]}]}}, "controller.backend",
     "gurobi"),
    ({"events": [{"name": "e", "when": {"task_error": "psture", "below": 0.1},
                  "do": [{"activate": "posture"}]}]}, "events[0].when.task_error", "psture"),
    ({"events": [{"name": "e", "when": {"flag": "never_set"}, "do": [{"activate": "posture"}]}]},
     "events[0].when.flag", "never_set"),
    ({"events": [{"name": "e", "when": {"time": 0.1}, "do": [{"open": ["seat"]}]}]},
     "events[0].do[0].open", "seat"),
    ({"events": [{"name": "e", "when": {"time": 0.1}, "do": [{"level": "spine", "value": 2}]}]},
     "events[0].do[0].level", "spine"),
    ({"outputs": {"plots": ["torque"]}}, "outputs.plots", "torque"),
    ({"outputs": {"metrics": ["sitting"]}}, "outputs.metrics", "sitting"),
    ({"expect": {"pelvis_drop": {"max": 0.1}}}, "expect", "pelvis_drop"),
    ({"events": [{"name": "e", "when": {"time": 0.1}, "after": "ghost",
                  "do": [{"activate": "posture"}]}]}, "events[0].after", "ghost"),
])
def test_unknown_names_are_reported_with_their_key(tmp_path, change, key, name):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(standing_document(**change)))
    with pytest.raises(ConfigError) as error:
        Experiment.from_file(path)
    message = str(error.value)
    assert f"{path}: {key}: unknown" in message and repr(name) in message, message


def test_a_misspelt_joint_gets_a_suggestion(tmp_path):
    path = tmp_path / "typo.yaml"
    path.write_text(yaml.safe_dump(standing_document(robot={"joints": {"l_kne": 0.1}})))
    with pytest.raises(ConfigError, match="did you mean 'l_knee'"):
        Experiment.from_file(path)


def test_unreadable_and_non_mapping_files_are_config_errors(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "missing.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="must be a mapping"):
        load_config(tmp_path / "list.yaml")
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(tmp_path / "broken.yaml")


def test_overrides_apply_before_validation(tmp_path):
    config = load_config(CONFIGS["standing"], {"controller.backend": "quadprog", "duration": 0.5})
    assert config.controller.backend == "quadprog" and config.duration == 0.5
    with pytest.raises(ConfigError, match="duration"):
        load_config(CONFIGS["standing"], {"duration": 0.0})


def test_overrides_reach_list_elements_by_name_or_index(tmp_path):
    document = yaml.safe_load(CONFIGS["standing"].read_text())
    document["environment"] = {"objects": [
        {"name": "table", "geometry": {"kind": "box", "size": [0.3, 0.6, 0.5]}},
        {"name": "box", "joint": "free", "mass": 0.1,
         "geometry": {"kind": "box", "size": [0.1, 0.1, 0.1]}}]}
    path = tmp_path / "box.yaml"
    path.write_text(yaml.safe_dump(document))
    config = load_config(path, {"environment.objects.box.mass": 2.5, "tasks.0.kp": 20.0,
                                "environment.objects.box.pose.position": [-0.45, 0.03, 0.6]})
    box = config.environment.objects[1]
    assert box.mass == 2.5 and box.pose.position == [-0.45, 0.03, 0.6]
    assert config.tasks[0].kp == 20.0
    with pytest.raises(ConfigError, match="no element 'bx' in the list .*names: table, box"):
        load_config(path, {"environment.objects.bx.mass": 1.0})
    with pytest.raises(ConfigError, match="would replace a list element"):
        load_config(path, {"environment.objects.box": {}})


# --- property tests: any malformed value is a ConfigError naming the key, never a traceback ---

def _leaf_paths(node, prefix=()):
    """Paths to every scalar of a parsed YAML document."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _leaf_paths(value, (*prefix, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from _leaf_paths(value, (*prefix, index))
    else:
        yield prefix


DOCUMENTS = {name: yaml.safe_load(path.read_text()) for name, path in CONFIGS.items()}
BAD_VALUES = st.one_of(
    st.just(math.nan), st.just(math.inf), st.just(-1.0e9), st.just(-1), st.text(max_size=5),
    st.none(), st.just([]), st.just({"unexpected": 1}), st.booleans(),
)


def _key_text(path) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


def _set(document, path, value):
    node = document
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_malformed_leaf_values_fail_validation_naming_the_key(data):
    name = data.draw(st.sampled_from(sorted(DOCUMENTS)))
    document = copy.deepcopy(DOCUMENTS[name])
    path = data.draw(st.sampled_from(list(_leaf_paths(document))))
    value = data.draw(BAD_VALUES)
    _set(document, path, value)
    try:
        config = parse_config(document, f"{name}.yaml")
    except ConfigError as error:
        message = str(error)
        # the complaint names the key changed, or the mapping that holds it (a union member)
        parents = [_key_text(path[:i]) for i in range(len(path), 0, -1)]
        assert any(f"{name}.yaml: {p}" in message for p in parents) or "(top level)" in message, (
            path, value, message)
        return
    # a value the schema accepts (free text, a boolean flag) is then a name that resolves or
    # one check_names rejects with a ConfigError: never an exception of another type
    try:
        check_names(config, icub(), f"{name}.yaml")
    except ConfigError as error:
        assert f"{name}.yaml: " in str(error)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_missing_required_keys_are_reported(data):
    document = copy.deepcopy(DOCUMENTS["walking"])
    key = data.draw(st.sampled_from(["name", "duration"]))
    del document[key]
    with pytest.raises(ConfigError, match=f"walking.yaml: {key}: Field required"):
        parse_config(document, "walking.yaml")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(joint=st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=12))
def test_random_joint_names_never_reach_the_simulator(joint):
    model = icub()
    document = standing_document(robot={"joints": {joint: 0.1}})
    config = parse_config(document, "standing.yaml")
    if joint in model.joint_names:
        return
    with pytest.raises(ConfigError, match=r"robot\.joints: unknown joint"):
        check_names(config, model, "standing.yaml")
