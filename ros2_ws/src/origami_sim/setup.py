"""ament_python package: built by colcon on a ROS 2 install, or pip-installed into a venv."""

from setuptools import find_packages, setup

PACKAGE = "origami_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    package_data={"origami_sim": ["model/*.yaml", "hinges/coefficients/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Origami twin maintainers",
    maintainer_email="maintainers@origami-twin.invalid",
    description=(
        "Multibody deployment model of a Miura-ori unit with tape-spring hinges,"
        " the simulator node and the comparator node."
    ),
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "origami_sim = origami_sim.nodes.sim_node:main",
            "comparator = origami_sim.nodes.comparator_node:main",
            "origami_batch = origami_sim.cli.batch:main",
            "origami_report = origami_sim.cli.report:main",
            "hinge_fit = origami_sim.cli.fit:main",
            "origami_synth = origami_sim.cli.synth:main",
            "panel_markers = origami_sim.nodes.panel_markers_node:main",
        ],
    },
)
