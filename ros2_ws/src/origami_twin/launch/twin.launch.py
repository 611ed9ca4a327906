"""Launch the twin on a full ROS 2 install: replay, simulator, comparator, panel markers, RViz.

    ros2 launch origami_twin twin.launch.py bag:=bags/cup_down_01
    ros2 launch origami_twin twin.launch.py bag:=my_trial rviz:=false
    ros2 service call /vicon_replay/resume std_srvs/srv/Trigger   # once everything is up

The replay starts paused (``start_paused: true`` in ``config/twin.yaml``) so that nothing is
published before the simulator and the comparator listen; resume it once they are up (the
comparator logs "comparing ...; writing ..."). Parameters come from ``config/twin.yaml`` of this
package; RViz opens ``config/twin.rviz`` (the measured and predicted panel meshes and the
markers in the palette: measured blue, prediction orange). The launch system is not
installable in the pip venv this suite is tested in: tests/test_review_launch.py checks
statically that every executable, parameter and file named here exists.
"""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "origami_twin"


def generate_launch_description() -> LaunchDescription:
    """The four nodes of the twin (and RViz), with the shipped parameter file."""
    share = Path(get_package_share_directory(PACKAGE))
    params = str(share / "config" / "twin.yaml")
    rviz_config = str(share / "config" / "twin.rviz")
    return LaunchDescription(
        [
            DeclareLaunchArgument("bag", description="trial bag to replay (directory or file)"),
            DeclareLaunchArgument("output_dir", default_value="out", description="outputs"),
            DeclareLaunchArgument("rviz", default_value="true", description="start RViz"),
            Node(
                package="vicon_replay",
                executable="vicon_replay",
                name="vicon_replay",
                parameters=[params, {"bag": LaunchConfiguration("bag")}],
                output="screen",
            ),
            Node(
                package="origami_sim",
                executable="origami_sim",
                name="origami_sim",
                parameters=[params],
                output="screen",
            ),
            Node(
                package="origami_sim",
                executable="comparator",
                name="comparator",
                parameters=[params, {"output_dir": LaunchConfiguration("output_dir")}],
                output="screen",
            ),
            Node(
                package="origami_sim",
                executable="panel_markers",
                name="panel_markers",
                parameters=[params],
                output="screen",
            ),
            Node(
                package="rviz2",
                executable="rviz2",
                name="rviz2",
                arguments=["-d", rviz_config],
                parameters=[{"use_sim_time": True}],
                condition=IfCondition(LaunchConfiguration("rviz")),
            ),
        ]
    )
