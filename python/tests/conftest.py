"""Shared fixtures: the graspx program beside the module (GRASPX_EXE, set by
ctest) to cross-check every function against the command's --json output."""
import json
import os
import subprocess

import pytest


def _exe():
    exe = os.environ.get("GRASPX_EXE")
    if not exe or not os.path.exists(exe):
        pytest.fail("GRASPX_EXE must name the graspx program (ctest sets it)")
    return exe


class Cli:
    """Runs `graspx <args>`."""

    def __init__(self, exe):
        self.exe = exe

    def run(self, *args, cwd=None):
        return subprocess.run([self.exe, *map(str, args)], capture_output=True, text=True,
                              cwd=cwd, timeout=600)

    def json(self, *args, cwd=None):
        """The --json document of a command that must succeed."""
        r = self.run(*args, "--json", cwd=cwd)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    def error(self, *args):
        """The message of a command that must fail with exit code 2, without
        the `graspx: error: ` prefix."""
        r = self.run(*args)
        assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
        lines = [l for l in r.stderr.splitlines() if l.startswith("graspx: error: ")]
        assert len(lines) == 1, r.stderr
        return lines[0][len("graspx: error: "):]


@pytest.fixture(scope="session")
def cli():
    return Cli(_exe())


def without(doc, *keys):
    """`doc` without the (timing) fields `keys`, recursively in dicts."""
    if isinstance(doc, dict):
        return {k: without(v, *keys) for k, v in doc.items() if k not in keys}
    if isinstance(doc, list):
        return [without(v, *keys) for v in doc]
    return doc
