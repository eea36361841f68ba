from glob import glob

from setuptools import find_packages, setup

PACKAGE = "ship_controller"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Marine control maintainers",
    maintainer_email="maintainers@marine-control.org",
    description=(
        "Adaptive RBF neural-network backstepping controller with limit-aware anti-w"
        "indup (paper section 2), publishing /tau."
    ),
    license="Apache-2.0",
    entry_points={"console_scripts": ["controller_node = ship_controller.controller_node:main"]},
)
