"""Start the whole ornithopter node suite on DDS (ROS 2 Jazzy).

    ros2 launch ornithopter ornithopter.launch.py
    ros2 launch ornithopter ornithopter.launch.py params_file:=/path/my.yaml rviz:=true
    ros2 launch ornithopter ornithopter.launch.py realtime_factor:=0 duration_s:=2.0

Nodes (names are part of the contract, see docs/architecture.md and docs/ros.md):
    /left/motor   /right/motor   motor_node   DC motor, gear, crank, mechanism; /tf of the wing
    /left/wing    /right/wing    wing_node    strips, stall, torsion modes
    /body                        body_node    rigid body, tail, drag; /tf odom -> base_link
    /aggregator                  aggregator_node  per-cycle performance, power flow
    /sim_clock                   sim_clock_node   lock-step, /clock
    /robot_state_publisher       publishes /robot_description (config/ornithopter.urdf)

Every suite node gets the same parameter file (each reads its part), `use_sim_time`, and
the pace of the run: this launch is for watching and driving the suite live (RViz,
`ros2 topic echo/pub`), so by default it runs in real time (`sim.realtime_factor` 1) for
10 minutes of sim time (`sim.duration_s` 600), overriding the file's values of those two
keys only; `realtime_factor:=0 duration_s:=2.0` gives the parameter file's own run.
launch_ros turns `parameters=[file, {...}]` into `--ros-args -r __node:=NAME -r __ns:=/NS
--params-file FILE --params-file TMP`, where TMP is a file it writes holding
`/NS/NAME: {ros__parameters: {use_sim_time: ..., sim.realtime_factor: ..., ...}}`; our
nodes parse those arguments themselves (a node's own entry wins over `/**`).

Nothing here depends on the RMW implementation: the Rust nodes speak RTPS directly, and
robot_state_publisher and rviz2 use whatever RMW_IMPLEMENTATION selects.
When /sim_clock exits (end of the run, or a stalled participant reported), the launch shuts
down the rest of the suite.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, Shutdown
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

PACKAGE = 'ornithopter'
SIDES = ('left', 'right')


def _suite_node(executable, name, namespace, params, **kwargs):
    """One of our node binaries, with the params file and use_sim_time."""
    return Node(
        package=PACKAGE,
        executable=executable,
        name=name,
        namespace=namespace,
        parameters=params,
        output='screen',
        emulate_tty=True,
        **kwargs,
    )


def generate_launch_description():
    """Return the launch description of the suite."""
    share = get_package_share_directory(PACKAGE)
    config_dir = os.path.join(share, 'config')

    params_file = LaunchConfiguration('params_file')
    use_sim_time = LaunchConfiguration('use_sim_time')
    rviz = LaunchConfiguration('rviz')
    rviz_config = LaunchConfiguration('rviz_config')

    arguments = [
        DeclareLaunchArgument(
            'params_file',
            default_value=os.path.join(config_dir, 'ornithopter.yaml'),
            description='ROS 2 parameter file read by every node (each reads its part)',
        ),
        DeclareLaunchArgument(
            'use_sim_time',
            default_value='true',
            choices=['true', 'false'],
            description='Follow /clock (published by /sim_clock)',
        ),
        DeclareLaunchArgument(
            'realtime_factor',
            default_value='1.0',
            description='sim.realtime_factor of every node: 1 = real time, 0 = as fast as possible',
        ),
        DeclareLaunchArgument(
            'step_s',
            default_value='0.0005',
            description='sim.step_s of every node: integration step, s (the parameter '
                        'file\'s, from the convergence study: docs/convergence.md)',
        ),
        DeclareLaunchArgument(
            'exchange_step_s',
            default_value='0.0',
            description='sim.exchange_step_s of every node: the nodes exchange their bonds '
                        'every this many s (a multiple of step_s; 0 = automatic, the largest '
                        'multiple <= 2 ms, with which the suite runs in real time: '
                        'docs/coupling.md)',
        ),
        DeclareLaunchArgument(
            'duration_s',
            default_value='600.0',
            description='sim.duration_s of every node: simulated time before /sim_clock stops, s',
        ),
        DeclareLaunchArgument(
            'rviz',
            default_value='false',
            choices=['true', 'false'],
            description='Also start rviz2 with the ornithopter view',
        ),
        DeclareLaunchArgument(
            'rviz_config',
            default_value=os.path.join(config_dir, 'ornithopter.rviz'),
            description='RViz configuration file',
        ),
    ]

    params = [
        params_file,
        {
            'use_sim_time': use_sim_time,
            'sim.realtime_factor': LaunchConfiguration('realtime_factor'),
            'sim.duration_s': LaunchConfiguration('duration_s'),
            'sim.step_s': LaunchConfiguration('step_s'),
            'sim.exchange_step_s': LaunchConfiguration('exchange_step_s'),
        },
    ]

    suite = []
    for side in SIDES:
        suite.append(_suite_node('motor_node', 'motor', side, params))
        suite.append(_suite_node('wing_node', 'wing', side, params))
    suite.append(_suite_node('body_node', 'body', None, params))
    suite.append(_suite_node('aggregator_node', 'aggregator', None, params))
    suite.append(
        _suite_node(
            'sim_clock_node',
            'sim_clock',
            None,
            params,
            on_exit=Shutdown(reason='/sim_clock exited'),
        )
    )

    with open(os.path.join(config_dir, 'ornithopter.urdf'), encoding='utf-8') as urdf:
        robot_description = urdf.read()
    description = Node(
        package='robot_state_publisher',
        executable='robot_state_publisher',
        name='robot_state_publisher',
        output='screen',
        parameters=[
            {
                'robot_description': ParameterValue(robot_description, value_type=str),
                'use_sim_time': use_sim_time,
            }
        ],
    )

    viewer = Node(
        package='rviz2',
        executable='rviz2',
        name='rviz2',
        arguments=['-d', rviz_config],
        parameters=[{'use_sim_time': use_sim_time}],
        output='screen',
        condition=IfCondition(rviz),
    )

    return LaunchDescription(arguments + suite + [description, viewer])
