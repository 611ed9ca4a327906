"""ament_python package: built by colcon on a ROS 2 install, or pip-installed into a venv."""

from setuptools import find_packages, setup

PACKAGE = "vicon_replay"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    package_data={"vicon_replay": ["rigs/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Origami twin maintainers",
    maintainer_email="maintainers@origami-twin.invalid",
    description=(
        "Replays recorded Vicon motion-capture bags at their recorded timing with /clock;"
        " imports C3D, Nexus CSV and TRC files to bags."
    ),
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vicon_replay = vicon_replay.nodes.replay_node:main",
            "vicon_import = vicon_replay.cli.import_mocap:main",
            "vicon_article = vicon_replay.cli.make_article:main",
            "vicon_bag_check = vicon_replay.cli.bag_check:main",
            "vicon_register = vicon_replay.cli.register:main",
        ],
    },
)
