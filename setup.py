# The Python module `ddmesh` for `pip install .` (pyproject.toml): CMake configures the
# project for the interpreter that runs pip and builds the target ddmesh_python, whose
# library is copied into the wheel. The version is CMakeLists.txt's project(VERSION).
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
VERSION = re.search(r"project\(ddmesh VERSION ([0-9.]+)",
                    (ROOT / "CMakeLists.txt").read_text()).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        tree = ROOT / "build" / f"pip-py{sys.version_info.major}{sys.version_info.minor}"
        configure = ["cmake", "-S", str(ROOT), "-B", str(tree), "-DCMAKE_BUILD_TYPE=Release",
                     "-DDDMESH_TESTS=OFF", f"-DPython_EXECUTABLE={sys.executable}"]
        if shutil.which("ninja"):
            configure += ["-G", "Ninja"]
        try:  # pybind11 from the package index (an isolated build); else Debian's pybind11-dev
            import pybind11
            configure.append(f"-Dpybind11_DIR={pybind11.get_cmake_dir()}")
        except ImportError:
            pass
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(tree), "--target", "ddmesh_python"], check=True)
        built = sorted((tree / "python").glob("ddmesh.*.so"))
        if not built:
            raise RuntimeError(f"CMake built no Python module into {tree / 'python'}: is "
                               "pybind11 installed (apt-get install pybind11-dev)?")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[0], target)


setup(version=VERSION, ext_modules=[Extension("ddmesh", sources=[])],
      cmdclass={"build_ext": CMakeBuild}, zip_safe=False,
      options={"build": {"build_base": str(ROOT / "build" / "pip")},
               "egg_info": {"egg_base": str(ROOT / "build")}})
