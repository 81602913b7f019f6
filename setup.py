"""Builds the _prism extension with CMake (the same python/CMakeLists.txt target the main build
has) for the interpreter running pip, and puts it in the package. Offline: it needs only the
Debian packages cmake, g++, pybind11-dev, python3-dev and python3-numpy (see docs/PYTHON.md)."""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        try:
            import numpy  # noqa: F401  (the package needs it at run time; say so now)
        except ImportError:
            sys.exit(f"prism: {sys.executable} has no numpy; use an interpreter that has it "
                     "(Debian: /usr/bin/python3 with python3-numpy, or a venv made with "
                     "`/usr/bin/python3 -m venv --system-site-packages`)")
        build_dir = os.path.join(HERE, "build", "pip", f"py{sys.version_info[0]}{sys.version_info[1]}")
        cmake = shutil.which("cmake")
        if not cmake:
            sys.exit("prism: cmake is needed to build the extension (Debian: apt-get install cmake g++)")
        configure = [cmake, "-S", HERE, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DPRISM_BUILD_TESTS=OFF", "-DPRISM_BUILD_EXAMPLES=OFF", "-DPRISM_PYTHON=ON",
                     "-DPRISM_UNITY_BUILD=ON",  # fewer, larger compiles: a clean build in less CPU time
                     f"-DPython_EXECUTABLE={sys.executable}"]
        if shutil.which("ninja") and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            configure += ["-G", "Ninja"]
        subprocess.check_call(configure)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.check_call([cmake, "--build", build_dir, "--target", "prism_python", "-j", jobs])
        built = os.path.join(build_dir, "python", "prism", os.path.basename(self.get_ext_filename(ext.name)))
        if not os.path.exists(built):
            sys.exit(f"prism: CMake did not build {built}: is pybind11-dev installed, and python3-dev for "
                     f"{sys.executable}? (the CMake output above says which is missing)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built, target)


setup(
    packages=["prism"],
    package_dir={"": "python"},
    ext_modules=[Extension("prism._prism", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
