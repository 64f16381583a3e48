"""The command's workflows called from Python: the same outputs as the command's."""
import json
import subprocess

import dvrdiff

SMALL = {"image.width": 32, "image.height": 32}
SETS = ["--set", "image.width=32", "--set", "image.height=32"]


def without_timing(d):
    return {k: v for k, v in d.items() if k != "timing"}


def test_run_compare_is_the_command(tmp_path, dvrdiff_bin):
    r = dvrdiff.run_compare(["levoy", "coherent-projection"], tmp_path / "py", overrides=SMALL,
                            alphas=[0.2, 0.4], report="single")
    out = subprocess.run([dvrdiff_bin, "compare", "levoy", "coherent-projection", "-o", str(tmp_path / "cmd"),
                          "--alpha", "0.2,0.4", "--report", "single", "--format", "json"] + SETS,
                         check=True, capture_output=True, text=True).stdout
    assert without_timing(r) == without_timing(json.loads(out))
    written = json.loads((tmp_path / "py" / "metrics.json").read_text())
    assert without_timing(written) == without_timing(r)
    assert (tmp_path / "py" / "report.html").stat().st_size > 1000
    assert r["pairs"][0]["data"]  # the data level, from records planned for the alphas


def test_run_compare_takes_specs_and_refuses_a_foreign_folder(tmp_path):
    a = dvrdiff.spec("levoy", SMALL)
    b = a.set({"reconstruction.sampling.step": 0.5})
    r = dvrdiff.run_compare([a, b], alphas=[0.2])
    assert r["pairs"][0]["image"]["channels"]["grey"]["mae"] > 0
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    try:
        dvrdiff.run_compare([a, b], foreign)
        raise AssertionError("expected an OutputError")
    except dvrdiff.Error as e:
        assert e.exit_code == 3 and "mine" in str(e)
    assert (foreign / "notes.txt").read_text() == "keep me"


def test_run_study_is_the_command(tmp_path, dvrdiff_bin):
    names = [s["name"] for s in dvrdiff.studies()]
    assert "fig6" in names and dvrdiff.study_file("fig6")["name"] == "fig6"
    text = dvrdiff.run_study("fig6", tmp_path / "py", scale=0.25, only=["J"])
    out = subprocess.run([dvrdiff_bin, "study", "run", "fig6", "-o", str(tmp_path / "cmd"), "--scale", "0.25",
                          "--only", "J"], check=True, capture_output=True, text=True).stdout
    assert text.replace(str(tmp_path / "py"), "DIR") == out.replace(str(tmp_path / "cmd"), "DIR")
    tables = [(tmp_path / d / "tables.txt").read_text().replace(str(tmp_path / d), "DIR") for d in ("py", "cmd")]
    assert tables[0] == tables[1]
    # A study given as a dict: the built-in one, edited.
    study = dvrdiff.study_file("fig6")
    study["name"] = "mine"
    dvrdiff.run_study(study, tmp_path / "mine", scale=0.25, only=["J"])
    assert (tmp_path / "mine" / "index.html").exists()


def test_accuracy_sweep(tmp_path, dvrdiff_bin):
    ref = dvrdiff.spec("levoy", dict(SMALL, **{"reconstruction.sampling.step": 0.25}))
    r = dvrdiff.accuracy("levoy", {"reconstruction.sampling.step": [1, 0.5]}, ref, overrides=SMALL,
                         repeats=1, output=tmp_path / "acc")
    rows = r["rows"]
    assert [row["label"] for row in rows] == ["1", "0.5"]
    assert rows[1]["rmse"]["grey"] < rows[0]["rmse"]["grey"]  # a finer step is closer to the reference
    assert (tmp_path / "acc" / "accuracy.csv").exists() and (tmp_path / "acc" / "accuracy.svg").exists()
    ref_path = tmp_path / "ref.json"
    ref_path.write_text(ref.json())
    out = subprocess.run([dvrdiff_bin, "study", "accuracy", "levoy", "--vary", "reconstruction.sampling.step=1,0.5",
                          "--reference", str(ref_path), "--repeats", "1", "--format", "json"] + SETS,
                         check=True, capture_output=True, text=True).stdout
    cmd = json.loads(out)
    strip = lambda rows: [{k: v for k, v in x.items() if not k.endswith("_ms") and k != "pareto"} for x in rows]
    assert strip(cmd["rows"]) == strip(rows)
