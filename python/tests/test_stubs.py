"""The type stubs (rbd/__init__.pyi) describe the module as it is: mypy's stubtest compares
every name, signature and class in the stub with the installed extension."""

import os
import subprocess
import sys

import pytest


def test_stubs_match_the_extension():
    if not os.environ.get("CI"):
        pytest.importorskip("mypy")
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "rbd"], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout + result.stderr
