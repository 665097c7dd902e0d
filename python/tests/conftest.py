"""Shared fixtures: the CLI built next to the module (SHADELAB_CLI, set by
ctest), the source tree, and an independent PFM reader."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("SHADELAB_SOURCE_DIR", Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SHADELAB_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("SHADELAB_CLI is not set to the shadelab executable (ctest sets it)")
    return path


def run(cli, *args, check=True):
    """Runs the CLI; returns the CompletedProcess (text)."""
    proc = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"shadelab {' '.join(map(str, args))} exited {proc.returncode}: {proc.stderr}")
    return proc


def cli_error(proc):
    """The CLI's error message without its 'shadelab: error: ' prefix."""
    lines = [l for l in proc.stderr.splitlines() if l.startswith("shadelab: error: ")]
    assert lines, proc.stderr
    return lines[-1][len("shadelab: error: "):]


def read_pfm(path):
    """A PFM as an array with row 0 at the top (the file stores the bottom row first)."""
    data = Path(path).read_bytes()
    parts = data.split(b"\n", 3)
    magic, size, scale, pixels = parts[0], parts[1], parts[2], parts[3]
    width, height = map(int, size.split())
    channels = 3 if magic == b"PF" else 1
    assert float(scale) < 0, "little-endian PFM expected"
    a = np.frombuffer(pixels, dtype="<f4").reshape(height, width, channels)
    return a[::-1] if channels == 3 else a[::-1, :, 0]


def write_json(path, data):
    Path(path).write_text(json.dumps(data))
    return path
