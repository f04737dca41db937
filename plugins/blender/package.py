#!/usr/bin/env python3
"""Builds the installable Blender add-on: lot_triangulate-VERSION.zip, holding the folder
lot_triangulate/ with the add-on, lot.py and liblot.so.

    plugins/blender/package.py --library build/lib/liblot.so [--out DIR]

The same zip installs in Blender 3.x/4.x (Preferences > Add-ons > Install) and as an extension
in Blender 4.2+ (blender_manifest.toml in its single top folder). Prints the zip's path.
"""

import argparse
import ast
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import addon_zip  # noqa: E402

ADDON = "lot_triangulate"
SOURCE = os.path.join(HERE, ADDON)
FILES = ("__init__.py", "triangulate_op.py", "blender_manifest.toml")


def bl_info_version():
    """bl_info["version"] read without importing the add-on (which needs bpy)."""
    with open(os.path.join(SOURCE, "__init__.py"), encoding="utf-8") as f:
        tree = ast.parse(f.read())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "bl_info"
                                                for t in node.targets):
            info = ast.literal_eval(node.value)
            return ".".join(str(part) for part in info["version"])
    sys.exit("package.py: no bl_info in __init__.py")


def manifest_version():
    with open(os.path.join(SOURCE, "blender_manifest.toml"), encoding="utf-8") as f:
        match = re.search(r'^version = "([^"]+)"', f.read(), re.MULTILINE)
    return match.group(1) if match else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", required=True, help="liblot.so to ship")
    parser.add_argument("--out", default=os.path.join(addon_zip.REPO_ROOT, "dist"),
                        help="folder for the zip and its staging folder (default: dist/)")
    args = parser.parse_args()

    version = addon_zip.crate_version()
    addon_zip.check_version("bl_info", bl_info_version(), version)
    addon_zip.check_version("blender_manifest.toml", manifest_version(), version)
    staging = addon_zip.stage(SOURCE, FILES, args.library,
                              os.path.join(args.out, "blender-staging", ADDON))
    addon_zip.check_library(staging, version)
    print(addon_zip.write_zip(staging, os.path.join(args.out, f"{ADDON}-{version}.zip"), ADDON))


if __name__ == "__main__":
    main()
