"""ament_python package: built by colcon on a ROS 2 install, or pip-installed into a venv."""

from setuptools import find_packages, setup

PACKAGE = "origami_twin"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    package_data={"origami_twin.sweep": ["examples/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/launch", ["launch/twin.launch.py"]),
        (
            f"share/{PACKAGE}/config",
            ["config/twin.yaml", "config/twin.rviz", "config/twin.foxglove.json"],
        ),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Origami twin maintainers",
    maintainer_email="maintainers@origami-twin.invalid",
    description=(
        "The twin's orchestration: in-process trial comparison, the campaign, calibration,"
        " sweeps, the demo and the ROS-graph harness."
    ),
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "origami_calibrate = origami_twin.cli.calibrate:main",
            "origami_campaign = origami_twin.campaign:main",
            "origami_demo = origami_twin.demo:main",
            "origami_resume = origami_twin.cli.resume:main",
            "origami_sweep = origami_twin.cli.sweep:main",
        ],
    },
)
