"""Recording stand-ins for the ROS 2 Jazzy launch API, to run a launch file without ROS.

`load_launch_file(path, share_dir)` installs fake `launch`, `launch.actions`,
`launch.conditions`, `launch.substitutions`, `launch_ros.actions`,
`launch_ros.parameter_descriptions` and `ament_index_python.packages` modules, imports the
launch file and returns what its `generate_launch_description()` built.

The fakes only record their arguments. Their signatures are those of Jazzy's classes
(ros2/launch and ros2/launch_ros, branch jazzy: keyword-only arguments, the same names), so
a launch file that passes an argument Jazzy does not accept fails here with a TypeError
too. The real modules are restored afterwards.
"""

from __future__ import annotations

import importlib.util
import sys
import types
from contextlib import contextmanager
from typing import Any


class LaunchConfiguration:
    """launch.substitutions.LaunchConfiguration(variable_name, *, default=None)."""

    def __init__(self, variable_name, *, default=None):
        self.variable_name = variable_name
        self.default = default

    def __eq__(self, other):
        return isinstance(other, LaunchConfiguration) and \
            (self.variable_name, self.default) == (other.variable_name, other.default)

    def __hash__(self):
        return hash(("LaunchConfiguration", self.variable_name))

    def __repr__(self):
        return f"LaunchConfiguration({self.variable_name!r})"


class Action:
    """launch.Action(*, condition=None)."""

    def __init__(self, *, condition=None):
        self.condition = condition


class DeclareLaunchArgument(Action):
    """launch.actions.DeclareLaunchArgument(name, *, default_value, description, choices)."""

    def __init__(self, name, *, default_value=None, description=None, choices=None,
                 **kwargs):
        super().__init__(**kwargs)
        self.name = name
        self.default_value = default_value
        self.description = description
        self.choices = choices


class Shutdown(Action):
    """launch.actions.Shutdown(*, reason='reason not given')."""

    def __init__(self, *, reason="reason not given", **kwargs):
        super().__init__(**kwargs)
        self.reason = reason


class OpaqueFunction(Action):
    """launch.actions.OpaqueFunction(*, function, args=None, kwargs=None)."""

    def __init__(self, *, function, args=None, kwargs=None, **left_over_kwargs):
        super().__init__(**left_over_kwargs)
        if not callable(function):
            raise TypeError("OpaqueFunction expected a callable")
        self.function = function
        self.args = args
        self.kwargs = kwargs


class IfCondition:
    """launch.conditions.IfCondition(predicate_expression)."""

    def __init__(self, predicate_expression):
        self.predicate_expression = predicate_expression


class UnlessCondition(IfCondition):
    """launch.conditions.UnlessCondition(predicate_expression)."""


class LaunchDescription:
    """launch.LaunchDescription(initial_entities=None, *, deprecated_reason=None)."""

    def __init__(self, initial_entities=None, *, deprecated_reason=None):
        self.entities = list(initial_entities) if initial_entities is not None else []
        self.deprecated_reason = deprecated_reason

    def add_action(self, action):
        self.entities.append(action)


class Node(Action):
    """launch_ros.actions.Node: its own keywords, then ExecuteProcess's and ExecuteLocal's."""

    def __init__(self, *, executable, package=None, name=None, namespace=None,
                 exec_name=None, parameters=None, remappings=None, ros_arguments=None,
                 arguments=None,
                 # ExecuteProcess
                 prefix=None, cwd=None, env=None, additional_env=None,
                 # ExecuteLocal
                 shell=False, sigterm_timeout=None, sigkill_timeout=None, emulate_tty=False,
                 output="log", output_format=None, cached_output=False, log_cmd=False,
                 on_exit=None, respawn=False, respawn_delay=None, respawn_max_retries=-1,
                 # Action
                 condition=None):
        super().__init__(condition=condition)
        if parameters is not None and not isinstance(parameters, list):
            raise TypeError("Node: 'parameters' must be a list (launch_ros ensure_argument_type)")
        self.executable = executable
        self.package = package
        self.name = name
        self.namespace = namespace
        self.parameters = parameters
        self.remappings = remappings
        self.ros_arguments = ros_arguments
        self.arguments = arguments
        self.output = output
        self.emulate_tty = emulate_tty
        self.on_exit = on_exit
        self.respawn = respawn

    @property
    def full_name(self) -> str:
        """The node's fully qualified name, as launch_ros makes a relative namespace
        absolute (no enclosing `ros_namespace`)."""
        ns = (self.namespace or "").strip("/")
        return f"/{ns}/{self.name}" if ns else f"/{self.name}"


class ParameterValue:
    """launch_ros.parameter_descriptions.ParameterValue(value, *, value_type=None)."""

    def __init__(self, value, *, value_type=None):
        self.value = value
        self.value_type = value_type


def _modules(share_dir: str) -> dict[str, types.ModuleType]:
    def module(name: str, **attrs: Any) -> types.ModuleType:
        m = types.ModuleType(name)
        m.__dict__.update(attrs)
        return m

    def get_package_share_directory(package_name: str) -> str:
        if package_name != "ornithopter":
            raise LookupError(f"fake ament index knows only `ornithopter`, not {package_name}")
        return share_dir

    actions = module("launch.actions", DeclareLaunchArgument=DeclareLaunchArgument,
                     Shutdown=Shutdown, OpaqueFunction=OpaqueFunction)
    conditions = module("launch.conditions", IfCondition=IfCondition,
                        UnlessCondition=UnlessCondition)
    substitutions = module("launch.substitutions", LaunchConfiguration=LaunchConfiguration)
    launch = module("launch", LaunchDescription=LaunchDescription, Action=Action,
                    actions=actions, conditions=conditions, substitutions=substitutions)
    ros_actions = module("launch_ros.actions", Node=Node)
    ros_params = module("launch_ros.parameter_descriptions", ParameterValue=ParameterValue)
    launch_ros = module("launch_ros", actions=ros_actions,
                        parameter_descriptions=ros_params)
    packages = module("ament_index_python.packages",
                      get_package_share_directory=get_package_share_directory)
    ament = module("ament_index_python", packages=packages)
    return {
        "launch": launch, "launch.actions": actions, "launch.conditions": conditions,
        "launch.substitutions": substitutions, "launch_ros": launch_ros,
        "launch_ros.actions": ros_actions, "launch_ros.parameter_descriptions": ros_params,
        "ament_index_python": ament, "ament_index_python.packages": packages,
    }


@contextmanager
def _installed(fakes: dict[str, types.ModuleType]):
    saved = {name: sys.modules.get(name) for name in fakes}
    sys.modules.update(fakes)
    try:
        yield
    finally:
        for name, old in saved.items():
            if old is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = old


def load_launch_file(path, share_dir) -> LaunchDescription:
    """Imports the launch file at `path` against the fakes (the package share directory
    being `share_dir`) and returns its `generate_launch_description()`."""
    with _installed(_modules(str(share_dir))):
        spec = importlib.util.spec_from_file_location("ornithopter_launch_under_test", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        description = module.generate_launch_description()
    if not isinstance(description, LaunchDescription):
        raise TypeError("generate_launch_description() did not return a LaunchDescription")
    return description
