"""What the FreeCAD tests share: the check collector and the lot CLI's reference counts."""

import json
import os
import subprocess
import tempfile


class Checks:
    """Collects pass/fail lines, so one run reports every failed check, not only the first."""

    def __init__(self):
        self.passed = 0
        self.failed = []

    def check(self, condition, what):
        print(f"freecad test: {'ok  ' if condition else 'FAIL'} {what}", flush=True)
        if condition:
            self.passed += 1
        else:
            self.failed.append(what)


def cli_summary(cli, cloud, *flags):
    """The lot command line's counts for the same file (with ``flags``): the reference."""
    with tempfile.TemporaryDirectory() as folder:
        run = subprocess.run([cli, cloud, "-o", os.path.join(folder, "mesh.ply"), "--json", "-q",
                              *flags], check=True, capture_output=True, text=True)
    return json.loads(run.stdout)
