"""One owner per default: each node's declared parameters, its core config and its YAML file agree."""

from __future__ import annotations

import inspect
import math
from dataclasses import asdict
from pathlib import Path

import pytest
import yaml

from marine_bringup.scenarios.scenario import parse_scenario
from marine_common.ros.graph_nodes import LOOP_NODES, NODES
from marine_sim.config import PAPER_INITIAL_POSE, SimConfig

ROOT = Path(__file__).resolve().parent.parent


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def _node_specs(node: str):
    """The parameters the node declares, without the ``executor`` that every node declares."""
    return {name: spec for name, spec in NODES[node].specs().items() if name != "executor"}


CASES = [(name, node.load_config_class()()) for name, node in NODES.items()]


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
    data = yaml.safe_load((ROOT / "src" / NODES[node].package / NODES[node].params_file).read_text())
    values = data["/**"]["ros__parameters"]
    defaults = {k: _plain(v) for k, v in asdict(config).items()}
    assert set(values) == set(defaults)
    for name, value in values.items():
        if isinstance(value, list):
            assert value == pytest.approx(defaults[name]), name
        else:
            assert value == defaults[name], name


def _yaml_comments(text: str) -> dict[str, str]:
    """{parameter: the comment lines just above it, joined} of a parameter YAML file."""
    out, comment = {}, []
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#") and line.startswith("    "):
            comment.append(stripped.lstrip("#").strip())
        elif line.startswith("    ") and ":" in stripped:
            out[stripped.split(":", 1)[0]] = " ".join(comment)
            comment = []
    return out


@pytest.mark.parametrize(("node", "config"), CASES, ids=[c[0] for c in CASES])
def test_each_description_is_written_once_in_the_config(node, config):
    """The spec reads its description from the config field, and the YAML comment says the same: a
    description changed in one place only fails here, by name."""
    from marine_common.configs import described_fields, parameter_yaml

    described = {name: f.metadata["description"] for name, f in described_fields(type(config)).items()}
    specs = _node_specs(node)
    assert {name: spec.description for name, spec in specs.items()} == described
    path = ROOT / "src" / NODES[node].package / NODES[node].params_file
    text = path.read_text()
    in_yaml = _yaml_comments(text)
    differ = sorted(name for name in described if in_yaml.get(name) != described[name])
    assert not differ, f"{path.name}: the comment of {', '.join(differ)} is not the config's description"
    written = parameter_yaml(type(config), "scripts/write_parameter_files.py")
    assert text == written, f"{path.name} is not as written from its config: run scripts/write_parameter_files.py"


def test_the_paper_initial_pose_has_one_owner():
    assert SimConfig().initial_pose == PAPER_INITIAL_POSE == (0.0, 0.0, math.pi / 3.0)
    scenario = parse_scenario({"duration": 1.0})
    assert scenario.overrides["marine_sim"]["initial_pose"] == list(PAPER_INITIAL_POSE)


@pytest.mark.parametrize("node", LOOP_NODES)
def test_the_names_a_scenario_may_set_are_the_names_the_node_declares(node):
    from marine_bringup.scenarios.scenario import check_node_parameters, node_parameter_names

    assert node_parameter_names(node) == set(_node_specs(node)) | {"executor", "use_sim_time"}
    check_node_parameters(node, ["executor", "use_sim_time"], "test")  # declared by every node: accepted


# A config field's prefix that the part it configures drops from its own parameter's name
# (AllocatorConfig.osqp_eps_abs is OsqpSettings.eps_abs, ControllerConfig.station_omega a reference's omega).
FIELD_PREFIXES = ("osqp_", "pid_", "current_", "ellipse_", "station_", "waypoint_", "disturbance_")


def _source_files() -> list[Path]:
    """Every module of the packages and every script, tests aside."""
    files = [p for p in (ROOT / "src").glob("*/*/**/*.py") if "test" not in p.relative_to(ROOT / "src").parts[1:]]
    return sorted(files) + sorted((ROOT / "scripts").glob("*.py"))


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[2:]) if parts[0] == "src" else ".".join(parts)


def _field_owners() -> dict[str, set[str]]:
    """{parameter name a default may be given under: modules of the config dataclasses with that field}."""
    from dataclasses import fields

    owners: dict[str, set[str]] = {}
    for _, config in CASES:
        for f in fields(config):
            # the class that declares the field: a config may inherit fields (ForeignPublisherConfig)
            owner = next(k for k in type(config).__mro__ if f.name in inspect.get_annotations(k))
            names = [f.name] + [f.name[len(p) :] for p in FIELD_PREFIXES if f.name.startswith(p)]
            for name in names:
                owners.setdefault(name, set()).add(owner.__module__)
    return owners


def _is_literal(node) -> bool:
    import ast

    if isinstance(node, ast.Constant):
        return node.value is not None
    if isinstance(node, ast.UnaryOp):
        return _is_literal(node.operand)
    if isinstance(node, ast.BinOp):
        return _is_literal(node.left) and _is_literal(node.right)
    if isinstance(node, (ast.Tuple, ast.List)):
        return all(_is_literal(e) for e in node.elts)
    return False


def default_copies(files: list[Path]) -> list[str]:
    """Each place outside a field's config module that gives a parameter of the field's name a
    literal default: a function's default, a dataclass field, a module constant (NAME or
    DEFAULT_NAME), or the fallback of ``mapping.get(NAME, ...)``; as "file:line: name = value"."""
    import ast

    owners = _field_owners()
    found = []
    for path in files:
        module = _module_name(path) if path.is_relative_to(ROOT) else path.stem
        tree = ast.parse(path.read_text(encoding="utf-8"))

        def check(name: str, value, where: Path = path, module: str = module) -> None:
            key = name.lower().removeprefix("default_")
            if key in owners and module not in owners[key] and _is_literal(value):
                found.append(f"{where.name}:{value.lineno}: {name} = {ast.unparse(value)}")

        module_level = set(map(id, tree.body))
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                args = node.args
                positional = args.posonlyargs + args.args
                for arg, value in zip(positional[len(positional) - len(args.defaults) :], args.defaults, strict=True):
                    check(arg.arg, value)
                for arg, value in zip(args.kwonlyargs, args.kw_defaults, strict=True):
                    if value is not None:
                        check(arg.arg, value)
            elif isinstance(node, ast.ClassDef):
                for item in node.body:
                    if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name) and item.value:
                        check(item.target.id, item.value)
            elif isinstance(node, ast.Assign) and id(node) in module_level:
                for target in node.targets:
                    if isinstance(target, ast.Name):
                        check(target.id, node.value)
            elif (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr == "get"
                and len(node.args) == 2
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                check(node.args[0].value, node.args[1])
    return found


def test_every_default_is_written_once_in_its_config_dataclass():
    assert default_copies(_source_files()) == []


def test_a_copy_of_a_default_is_found_wherever_it_is_written(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text(
        "from dataclasses import dataclass\n"
        "DT = 0.01\n"
        "def law(k_c=(15.0, 15.0, 15.0), *, eps_abs=1e-4, k_eta=None):\n"
        "    return {}.get('solver', 'osqp')\n"
        "@dataclass\n"
        "class Gains:\n"
        "    gamma: float = 1.0\n"
        "    omega: float = -0.2\n"
    )
    assert default_copies([planted]) == [
        "planted.py:2: DT = 0.01",
        "planted.py:3: k_c = (15.0, 15.0, 15.0)",
        "planted.py:3: eps_abs = 0.0001",
        "planted.py:7: gamma = 1.0",
        "planted.py:8: omega = -0.2",
        "planted.py:4: solver = 'osqp'",
    ]
