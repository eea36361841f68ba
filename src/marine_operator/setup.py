from glob import glob

from setuptools import find_packages, setup

PACKAGE = "marine_operator"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/console", glob("console/*")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Marine control maintainers",
    maintainer_email="maintainers@marine-control.org",
    description="The operator's side of the marine control graph: live view, console and guidance.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "live_view = marine_operator.live_view_node:main",
            "guidance_node = marine_operator.guidance_node:main",
        ]
    },
)
