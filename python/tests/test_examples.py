"""The examples run: the script writes its figure, the notebook's code cells execute."""
import json
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "python/examples"


def test_script_writes_its_figure(tmp_path):
    out = tmp_path / "fig.png"
    proc = subprocess.run([sys.executable, str(EXAMPLES / "compare_modes.py"), str(out)],
                          capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes().startswith(b"\x89PNG")


def test_notebook_cells_run():
    nb = json.loads((EXAMPLES / "compare_modes.ipynb").read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert code
    env = {}
    for cell in code:
        exec(compile("".join(cell["source"]), "compare_modes.ipynb", "exec"), env)
    assert env["exact"]._repr_png_().startswith(b"\x89PNG")
