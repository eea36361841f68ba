from glob import glob

from setuptools import find_packages, setup

PACKAGE = "marine_sim"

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
        "Cybership II plant simulator: 3-DOF hull dynamics, time-varying disturbance and "
        "thrusters (paper section 4.1), publishing /clock and /odom."
    ),
    license="Apache-2.0",
    entry_points={"console_scripts": ["sim_node = marine_sim.sim_node:main"]},
)
