"""One owner per default: each node's declared parameters, its core config and its YAML file agree."""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path

import pytest
import yaml

from marine_bringup.scenario import parse_scenario
from marine_sim.config import SimConfig
from marine_sim.plant import PAPER_INITIAL_POSE
from ship_controller.controller import ControllerConfig
from thrust_allocator.config import AllocatorConfig

ROOT = Path(__file__).resolve().parent.parent


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def _node_specs(node: str):
    if node == "marine_sim":
        from marine_sim.sim_node import SPECS
    elif node == "ship_controller":
        from ship_controller.controller_node import SPECS
    else:
        from thrust_allocator.allocator_node import SPECS
    return {s.name: s for s in SPECS}


CASES = [("marine_sim", SimConfig()), ("ship_controller", ControllerConfig()), ("thrust_allocator", AllocatorConfig())]


@pytest.mark.parametrize(("node", "config"), CASES, ids=[c[0] for c in CASES])
def test_declared_parameters_take_their_defaults_from_the_core_config(node, config):
    specs = _node_specs(node)
    defaults = {k: _plain(v) for k, v in asdict(config).items()}
    assert set(specs) == set(defaults)
    for name, spec in specs.items():
        assert spec.default == defaults[name], name
        assert spec.check(spec.default) == defaults[name], name  # the default passes its own check


@pytest.mark.parametrize(("node", "config"), CASES, ids=[c[0] for c in CASES])
def test_the_yaml_file_names_every_parameter_with_the_default(node, config):
    data = yaml.safe_load((ROOT / "src" / node / "config" / f"{node}.yaml").read_text())
    values = data["/**"]["ros__parameters"]
    defaults = {k: _plain(v) for k, v in asdict(config).items()}
    assert set(values) == set(defaults)
    for name, value in values.items():
        if isinstance(value, list):
            assert value == pytest.approx(defaults[name]), name
        else:
            assert value == defaults[name], name


def test_the_paper_initial_pose_has_one_owner():
    assert SimConfig().initial_pose == PAPER_INITIAL_POSE == (0.0, 0.0, math.pi / 3.0)
    scenario = parse_scenario({"duration": 1.0})
    assert scenario.overrides["marine_sim"]["initial_pose"] == list(PAPER_INITIAL_POSE)


@pytest.mark.parametrize("node", [c[0] for c in CASES])
def test_the_names_a_scenario_may_set_are_the_names_the_node_declares(node):
    from marine_bringup.scenario import check_node_parameters, node_parameter_names

    assert node_parameter_names(node) == set(_node_specs(node)) | {"executor", "use_sim_time"}
    check_node_parameters(node, ["executor", "use_sim_time"], "test")  # declared by every node: accepted
