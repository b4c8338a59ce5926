#!/usr/bin/python3
"""Checks that the folders of src/ddmesh are the library's layers (issue 30).

Reads the layers from CMakeLists.txt: each `ddmesh_layer(NAME files...)` is a layer, its files
one folder of src/ddmesh, and `target_link_libraries(NAME PUBLIC ...)` the layers below it.
Then every `#include "ddmesh/FOLDER/..."` of every file in src/ddmesh must name its own
folder or one of a layer below (linked, directly or through another). Prints each include
that reaches up or across, and exits 1 if there is one.

Usage: scripts/check_layers.py [SOURCE_DIR]   (default: this script's repository)
"""
import pathlib
import re
import sys


def layers(cmake_text):
    """{layer: folder} and {layer: set of layers it links} from the CMakeLists text."""
    folder, links = {}, {}
    for name, body in re.findall(r"ddmesh_layer\((ddmesh_\w+)(.*?)\)", cmake_text, re.S):
        folders = set(re.findall(r"src/ddmesh/(\w+)/", body))
        if len(folders) != 1:
            sys.exit(f"CMakeLists.txt: layer {name} has files in {sorted(folders)}, not one folder")
        folder[name] = folders.pop()
        links[name] = set()
    for name, body in re.findall(r"target_link_libraries\((ddmesh_\w+)(.*?)\)", cmake_text, re.S):
        if name in links:
            public = body.split("PRIVATE")[0]
            links[name] |= set(re.findall(r"ddmesh_\w+", public)) & set(folder)
    return folder, links


def below(layer, links):
    """The layers `layer` links, directly or through another."""
    seen, todo = set(), list(links[layer])
    while todo:
        other = todo.pop()
        if other not in seen:
            seen.add(other)
            todo.extend(links[other])
    return seen


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1])
    folder, links = layers((root / "CMakeLists.txt").read_text())
    layer_of = {f: name for name, f in folder.items()}
    src = root / "src" / "ddmesh"
    loose = sorted(p.name for p in src.iterdir() if p.is_file())
    wrong = [f"src/ddmesh/{name}: a file outside every layer's folder" for name in loose]
    for sub in sorted(p for p in src.iterdir() if p.is_dir()):
        if sub.name not in layer_of:
            wrong.append(f"src/ddmesh/{sub.name}/: a folder that no layer of CMakeLists.txt has")
            continue
        layer = layer_of[sub.name]
        allowed = {folder[other] for other in below(layer, links)} | {sub.name}
        for path in sorted(sub.glob("*.[ch]pp")):
            text = path.read_text()
            for line, target in re.findall(r'^(\s*#include "ddmesh/(\w+)/)', text, re.M):
                if target not in allowed:
                    wrong.append(f"{path.relative_to(root)}: includes ddmesh/{target}/, "
                                 f"which layer {layer} does not link")
    for message in wrong:
        print(message)
    print(f"{len(folder)} layers, {len(wrong)} includes or files out of place")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
