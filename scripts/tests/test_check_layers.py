# scripts/check_layers.py: the source tree passes, and a copy of it with an include that reaches
# a layer above, or with a file outside every layer's folder, does not.
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("DDMESH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CHECK = SOURCE_DIR / "scripts" / "check_layers.py"


def check(root):
    return subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True)


@pytest.fixture
def tree(tmp_path):
    """CMakeLists.txt and src/ddmesh copied into tmp_path."""
    shutil.copy(SOURCE_DIR / "CMakeLists.txt", tmp_path / "CMakeLists.txt")
    shutil.copytree(SOURCE_DIR / "src" / "ddmesh", tmp_path / "src" / "ddmesh")
    return tmp_path


def test_the_source_tree_is_in_layers():
    result = check(SOURCE_DIR)
    assert result.returncode == 0, result.stdout
    assert "11 layers, 0 includes" in result.stdout


@pytest.mark.parametrize("file, include", [
    ("core/geometry.cpp", "ddmesh/scene/scene.hpp"),      # up
    ("remesh/local_update.hpp", "ddmesh/locate/locator.hpp"),  # across, to a sibling
])
def test_an_include_a_layer_does_not_link_is_found(tree, file, include):
    path = tree / "src" / "ddmesh" / file
    path.write_text(f'#include "{include}"\n' + path.read_text())
    result = check(tree)
    assert result.returncode == 1
    assert f"src/ddmesh/{file}: includes ddmesh/{include.split('/')[1]}/" in result.stdout


def test_a_loose_file_is_found(tree):
    (tree / "src" / "ddmesh" / "helpers.hpp").write_text("#pragma once\n")
    result = check(tree)
    assert result.returncode == 1
    assert "src/ddmesh/helpers.hpp: a file outside every layer's folder" in result.stdout
