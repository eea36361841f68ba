from glob import glob

from setuptools import find_packages, setup

PACKAGE = "thrust_allocator"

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
        "QP thrust allocator over linearized thrust regions and region combinations (pape"
        "r section 3), publishing thruster setpoints."
    ),
    license="Apache-2.0",
    entry_points={"console_scripts": ["allocator_node = thrust_allocator.allocator_node:main"]},
)
