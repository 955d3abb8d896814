"""Build salamander_sim (ament_python); colcon puts the entry points in lib/salamander_sim/."""

from setuptools import setup

PACKAGE = "salamander_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Salamander maintainers",
    maintainer_email="maintainers@salamander-robot.org",
    description="MuJoCo simulation node of the salamander graph.",
    license="MIT",
    entry_points={
        "console_scripts": [
            "sim_node = salamander_sim.sim_node:main",
        ],
    },
)
