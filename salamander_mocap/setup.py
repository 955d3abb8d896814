"""Build salamander_mocap (ament_python); colcon puts the entry points in lib/salamander_mocap/."""

from setuptools import setup

PACKAGE = "salamander_mocap"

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
    description="Motion-capture node of the salamander graph.",
    license="MIT",
    entry_points={
        "console_scripts": [
            "mocap_node = salamander_mocap.mocap_node:main",
        ],
    },
)
