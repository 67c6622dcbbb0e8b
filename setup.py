"""Package discovery that pyproject.toml cannot express: grammar/ ships as afford.grammar."""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["afford", "afford.*"]) + ["afford.grammar"],
    package_dir={"afford.grammar": "grammar"},
)
