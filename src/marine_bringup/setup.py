from glob import glob

from setuptools import find_packages, setup

PACKAGE = "marine_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml") + glob("config/*.xml") + glob("config/*.json")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Marine control maintainers",
    maintainer_email="maintainers@marine-control.org",
    description="Orchestrator, MCAP recorder, bag reading, metrics and figures of the marine control graph.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "recorder = marine_bringup.nodes.recorder:main",
            "graph_container = marine_bringup.nodes.container:console_main",
            "consequence_analysis = marine_bringup.nodes.consequence_node:main",
        ]
    },
)
