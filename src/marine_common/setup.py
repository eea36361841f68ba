from glob import glob

from setuptools import find_packages, setup

PACKAGE = "marine_common"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config/vessels", glob("config/vessels/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Marine control maintainers",
    maintainer_email="maintainers@marine-control.org",
    description="Shared frames, vessel description, thrust regions and node runtime helpers.",
    license="Apache-2.0",
)
