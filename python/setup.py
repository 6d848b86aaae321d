# Packs the module a CMake build made (see pyproject.toml): its version is the project's (CMake's
# project() line), and the wheel is tagged for this interpreter and platform, as the module is.
import os
import re
import shutil

from setuptools import setup
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.path.abspath(os.environ.get("GANTRYPLAN_BUILD_DIR", os.path.join(HERE, "..", "build")))
BUILT = os.path.join(BUILD, "python", "gantryplan")
STAGED = os.path.join(HERE, ".staged", "gantryplan")


class CompiledDistribution(Distribution):
    """The package holds a compiled module: not a pure-Python wheel."""

    def has_ext_modules(self):
        return True


def project_version():
    with open(os.path.join(HERE, "..", "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(gantryplan VERSION ([0-9.]+)", f.read()).group(1)


def stage():
    modules = [f for f in os.listdir(BUILT) if f.startswith("_gantryplan") and f.endswith(".so")] if os.path.isdir(BUILT) else []
    if not modules:
        raise SystemExit(f"gantryplan: no compiled module in {BUILT}: build first (scripts/setup.sh) or set GANTRYPLAN_BUILD_DIR")
    shutil.rmtree(STAGED, ignore_errors=True)
    os.makedirs(STAGED)
    for name in ["__init__.py"] + modules:
        shutil.copy2(os.path.join(BUILT, name), STAGED)


stage()
setup(
    version=project_version(),
    packages=["gantryplan"],
    package_dir={"gantryplan": os.path.relpath(STAGED, HERE)},
    package_data={"gantryplan": ["_gantryplan*.so"]},
    distclass=CompiledDistribution,
)
