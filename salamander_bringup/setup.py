"""Build salamander_bringup (ament_python): the graph module and the launch files, no executables."""

from glob import glob

from setuptools import setup

PACKAGE = "salamander_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Salamander maintainers",
    maintainer_email="maintainers@salamander-robot.org",
    description="Node list, DDS and clock settings and launch files of the salamander graph.",
    license="MIT",
)
