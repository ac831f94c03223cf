"""The quick-start notebook runs top to bottom (nbclient) on the smoke preset."""

import os

import nbformat
import pytest
from nbclient import NotebookClient

NB = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    "experiments",
    "notebooks",
    "quickstart.ipynb",
)

pytestmark = pytest.mark.xdist_group("cli")  # shares the smoke preset's compiled programs with test_cli


def test_quickstart_notebook_executes(tmp_path, monkeypatch):
    monkeypatch.setenv("SPPO_NOTEBOOK_UPDATES", "2")
    nb = nbformat.read(NB, as_version=4)
    NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "2 updates; last eval return" in outputs and "bodies:" in outputs
    assert (tmp_path / "runs" / "notebook-smoke" / "curve.png").exists()
    assert (tmp_path / "runs" / "notebook-smoke" / "design.png").stat().st_size > 1000
