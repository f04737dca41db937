"""What the add-ons' packaging scripts share: stage an add-on folder with the binding and
liblot beside its own files, check that the versions agree, and zip it.

The binding is copied from plugins/python/lot.py at packaging time, never kept as a second copy
in an add-on's source folder, so there is one binding to fix.
"""

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import zipfile

PYTHON_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(os.path.dirname(PYTHON_DIR))
BINDING = os.path.join(PYTHON_DIR, "lot.py")


def crate_version():
    """The version in Cargo.toml, the one place lot's version is written."""
    with open(os.path.join(REPO_ROOT, "Cargo.toml"), encoding="utf-8") as f:
        match = re.search(r'^version = "(\d+\.\d+\.\d+)"', f.read(), re.MULTILINE)
    if not match:
        sys.exit("addon_zip: no version in Cargo.toml")
    return match.group(1)


def check_version(what, found, expected):
    if found != expected:
        sys.exit(f"addon_zip: {what} says version {found}, Cargo.toml {expected}: update it")


def stage(source_dir, files, library, staging_dir):
    """Fills staging_dir (emptied first) with ``files`` from source_dir, lot.py and the library
    as liblot.so; returns staging_dir."""
    if os.path.isdir(staging_dir):
        shutil.rmtree(staging_dir)
    os.makedirs(staging_dir)
    for name in files:
        shutil.copy2(os.path.join(source_dir, name), staging_dir)
    shutil.copy2(BINDING, staging_dir)
    target = os.path.join(staging_dir, "liblot.so")
    # realpath: the build's liblot.so is a symlink chain; the add-on carries the file itself.
    shutil.copyfile(os.path.realpath(library), target)
    os.chmod(target, 0o755)
    # The release build keeps line tables for backtraces; an add-on does not need them (9 MB -> 2).
    strip = shutil.which("strip")
    if strip:
        subprocess.run([strip, "--strip-debug", target], check=True)
    return staging_dir


def check_library(staging_dir, expected_version):
    """Loads the staged library through the staged binding, as the host will, so a library the
    binding cannot use (missing symbols, struct sizes, version) fails here, not in the host."""
    spec = importlib.util.spec_from_file_location("lot_staged", os.path.join(staging_dir, "lot.py"))
    lot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(lot)
    found = lot.version(os.path.join(staging_dir, "liblot.so"))
    check_version("liblot", found, expected_version)


def write_zip(staging_dir, zip_path, folder_name):
    """Zips staging_dir's files under folder_name/ (the layout both hosts install from)."""
    os.makedirs(os.path.dirname(os.path.abspath(zip_path)), exist_ok=True)
    with zipfile.ZipFile(zip_path, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(os.listdir(staging_dir)):
            path = os.path.join(staging_dir, name)
            if os.path.isfile(path) and not name.endswith(".pyc"):
                archive.write(path, f"{folder_name}/{name}")
    return zip_path
