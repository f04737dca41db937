#!/usr/bin/env python3
"""Builds the installable FreeCAD add-on: lot-freecad-VERSION.zip, holding the Mod folder lot/
with the add-on, lot.py and liblot.so. Unzipped into FreeCAD's Mod folder it is installed.

    plugins/freecad/package.py --library build/lib/liblot.so [--out DIR]

Prints the zip's path.
"""

import argparse
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import addon_zip  # noqa: E402

MOD = "lot"
SOURCE = os.path.join(HERE, MOD)
FILES = ("Init.py", "InitGui.py", "package.xml", "lot_freecad.py", "lot_freecad_gui.py", "lot.svg")


def package_xml_version():
    with open(os.path.join(SOURCE, "package.xml"), encoding="utf-8") as f:
        match = re.search(r"<version>([^<]+)</version>", f.read())
    return match.group(1) if match else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", required=True, help="liblot.so to ship")
    parser.add_argument("--out", default=os.path.join(addon_zip.REPO_ROOT, "dist"),
                        help="folder for the zip and its staging folder (default: dist/)")
    args = parser.parse_args()

    version = addon_zip.crate_version()
    addon_zip.check_version("package.xml", package_xml_version(), version)
    staging = addon_zip.stage(SOURCE, FILES, args.library,
                              os.path.join(args.out, "freecad-staging", MOD))
    addon_zip.check_library(staging, version)
    print(addon_zip.write_zip(staging, os.path.join(args.out, f"lot-freecad-{version}.zip"), MOD))


if __name__ == "__main__":
    main()
