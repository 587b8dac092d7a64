"""setuptools driving CMake: builds the extension amcd._amcd and packages python/amcd.

The extension comes from one of (docs/python.md):
  AMCD_EXTENSION=path/to/_amcd*.so   an already built module of this checkout, copied as it is
                                     (ctest's python.pip_install uses its build's);
  otherwise                          a CMake build of the target _amcd in setuptools' build_temp
                                     (Release, for this interpreter; AMCD_CMAKE_ARGS adds options,
                                     CMAKE_BUILD_PARALLEL_LEVEL sets the jobs, default 2).
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

TOP = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(TOP, "CMakeLists.txt"), encoding="utf-8") as f:
        found = re.search(r"project\(amcd VERSION ([0-9.]+)", f.read())
    if not found:
        raise RuntimeError("setup.py: no `project(amcd VERSION ...)` in CMakeLists.txt")
    return found.group(1)


class CMakeBuild(build_ext):
    """build_ext for the one extension: copied from AMCD_EXTENSION or built by CMake."""

    def build_extension(self, ext):
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        built = os.environ.get("AMCD_EXTENSION") or self.cmake_build()
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        if not os.path.basename(built).endswith(suffix):
            raise RuntimeError("setup.py: %s is not a module for this interpreter (its suffix is %s)" % (built, suffix))
        shutil.copyfile(built, target)

    def cmake_build(self):
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        configure = ["cmake", "-S", TOP, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DAMCD_PYTHON=" + sys.executable,
                     "-DAMCD_BUILD_TESTS=OFF", "-DAMCD_BUILD_BENCHMARKS=OFF"]
        configure += shlex.split(os.environ.get("AMCD_CMAKE_ARGS", ""))
        subprocess.check_call(configure)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.check_call(["cmake", "--build", build, "--target", "_amcd", "-j", jobs])
        module_dir = os.path.join(build, "python", "amcd")
        for name in os.listdir(module_dir):
            if name.startswith("_amcd") and name.endswith(sysconfig.get_config_var("EXT_SUFFIX")):
                return os.path.join(module_dir, name)
        raise RuntimeError("setup.py: the CMake build made no _amcd module in " + module_dir)


setup(
    version=project_version(),
    packages=["amcd"],
    package_dir={"": "python"},
    package_data={"amcd": ["py.typed", "*.pyi"]},
    ext_modules=[Extension("amcd._amcd", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.path.join("build", "setuptools")}},
    zip_safe=False,
)
