"""scripts/doc_images.py: the contact sheets of docs/reproduction.md drawn from a real study
output (fig11 at 1/8 size), with one thumbnail per picture the index shows."""
import pathlib
import subprocess
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "doc_images.py"


def test_a_sheet_per_study_from_its_index(tmp_path, dvrdiff_bin):
    PIL = pytest.importorskip("PIL.Image")
    subprocess.run([dvrdiff_bin, "study", "run", "fig11", "--scale", "0.125", "-o", str(tmp_path / "fig11")],
                   check=True, capture_output=True)
    out = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), str(tmp_path / "img"), "fig11"],
                         check=True, capture_output=True, text=True).stdout
    sheet = tmp_path / "img" / "repro-fig11.png"
    # Renderings A-D once each, the two difference images once each (A-B-acc and C-D-acc
    # show the same pairs), NSD at the first threshold of each of the four comparisons.
    assert "repro-fig11.png: 10 pictures" in out, out
    with PIL.open(sheet) as im:
        assert im.mode == "P"  # a 256-colour palette keeps the sheets small
        assert im.width == 4 + 4 * (96 + 4) and im.height == 4 + 3 * (96 + 12 + 4)
    assert not list((tmp_path / "img").glob("*.tmp.png"))


def test_a_missing_study_output_is_named(tmp_path):
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), str(tmp_path / "img"), "fig6"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "fig6: no index.html (run: dvrdiff study run fig6" in r.stderr
    assert not (tmp_path / "img" / "repro-fig6.png").exists()
