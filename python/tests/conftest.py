"""Shared fixtures: the graspx program beside the module to cross-check every
function against the command's --json output.

ctest passes both on the command line (--graspx-module-dir: the directory of
the built module, put first on sys.path; --graspx-exe: the program), so the
run does not depend on the environment; by hand, PYTHONPATH and GRASPX_EXE
work too."""
import json
import os
import subprocess
import sys

import pytest


def pytest_addoption(parser):
    parser.addoption("--graspx-module-dir", default=None,
                     help="directory holding the built graspx module")
    parser.addoption("--graspx-exe", default=os.environ.get("GRASPX_EXE"),
                     help="the graspx program (default: $GRASPX_EXE)")


def pytest_configure(config):
    """Imports the module under test before any test module is collected, so
    that a module that is missing or does not load fails once, saying what
    was there."""
    module_dir = config.getoption("--graspx-module-dir")
    if module_dir:
        sys.path.insert(0, module_dir)
    try:
        import graspx  # noqa: F401
    except ImportError as e:
        listing = sorted(os.listdir(module_dir)) if module_dir and os.path.isdir(module_dir) else None
        raise pytest.UsageError(
            f"cannot import graspx: {e}; --graspx-module-dir={module_dir!r} holds {listing}; "
            f"python {sys.executable} {sys.version.split()[0]}; sys.path={sys.path}")


def _exe(config):
    exe = config.getoption("--graspx-exe")
    if not exe or not os.path.exists(exe):
        pytest.fail(f"--graspx-exe or GRASPX_EXE must name the graspx program (got {exe!r})")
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
def cli(pytestconfig):
    return Cli(_exe(pytestconfig))


def without(doc, *keys):
    """`doc` without the (timing) fields `keys`, recursively in dicts."""
    if isinstance(doc, dict):
        return {k: without(v, *keys) for k, v in doc.items() if k not in keys}
    if isinstance(doc, list):
        return [without(v, *keys) for v in doc]
    return doc
