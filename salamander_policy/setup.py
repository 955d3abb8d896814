"""Build salamander_policy (ament_python); colcon puts the entry points in lib/<pkg>/.

`salamander-gait` is a user command, so it also goes to bin/ as a data file (setup.cfg sends
every console script to lib/<pkg>/, where `ros2 run` looks): colcon puts a package's bin/ on PATH
in install/setup.bash, on the pip route and on an apt ROS 2 machine alike.
"""

from setuptools import setup

PACKAGE = "salamander_policy"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        ("bin", ["bin/salamander-gait"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Salamander maintainers",
    maintainer_email="maintainers@salamander-robot.org",
    description="Policy and trajectory-generator nodes of the salamander graph.",
    license="MIT",
    entry_points={
        "console_scripts": [
            "policy_node = salamander_policy.policy_node:main",
            "tg_node = salamander_policy.tg_node:main",
            "recorder_node = salamander_policy.recorder_node:main",
            "salamander-gait = salamander_policy.gait_cli:main",
        ],
    },
)
