import json
import subprocess

import numpy
import pytest

import dvrdiff
from conftest import small


# The default scene (the 3^3 checkerboard) is translucent: levoy reaches opacity 0.46 at most.
ALPHAS = (0.2, 0.4)


def pair(size=32):
    a = dvrdiff.render(small("levoy", size, **{"classification.color_domain": "NAS"}), records=True)
    b = dvrdiff.render(small("splatting", size, **{"classification.color_domain": "NAS"}), records=True)
    return a, b


def test_a_frame_against_itself_differs_nowhere():
    a, _ = pair()
    c = dvrdiff.compare(a, a, ALPHAS)
    assert c.metric("mae") == 0 and c.metric("rmse") == 0
    m = c.maps(0.4)
    reached = ~numpy.isnan(m["nsd"])
    assert reached.any() and numpy.all(m["nsd"][reached] == 0)
    assert numpy.array_equal(m["ns_a"], m["ns_b"])


def test_metrics_equal_the_commands_on_the_same_files(tmp_path, dvrdiff_bin):
    """The same two renderings compared by the library here and by `dvrdiff compare` on the
    files written from them: every metric of the JSON is the same."""
    a, b = pair()
    a.save(tmp_path / "a.exr", records=tmp_path / "a-rec.exr")
    b.save(tmp_path / "b.exr", records=tmp_path / "b-rec.exr")
    here = dvrdiff.compare(a, b, ALPHAS).to_dict()
    out = subprocess.run([dvrdiff_bin, "compare", str(tmp_path / "a.exr") + "+" + str(tmp_path / "a-rec.exr"),
                          str(tmp_path / "b.exr") + "+" + str(tmp_path / "b-rec.exr"), "--format", "json", "--alpha", "0.2,0.4"],
                         check=True, capture_output=True, text=True).stdout
    there = json.loads(out)
    strip = lambda d: {k: v for k, v in d["pairs"][0].items() if k not in ("a", "b", "test", "reference")}
    assert strip(here) == strip(there)
    assert here["pairs"][0]["image"] and here["pairs"][0]["data"]


def test_maps_and_metrics_agree():
    a, b = pair()
    c = dvrdiff.compare(a, b, alphas=[0.2, 0.4])
    assert c.has_data and c.alphas == [0.2, 0.4]
    m = c.maps(0.2)
    assert m["ns_a"].shape == (32, 32) and m["corr_grey"].dtype == numpy.float32
    both = (m["ns_a"] >= 0) & (m["ns_b"] >= 0)
    assert numpy.array_equal(~numpy.isnan(m["nsd"]), both)
    assert numpy.array_equal(m["nsd"][both], (m["ns_a"] - m["ns_b"])[both])
    assert both.any()
    assert c.metric("nsd_abs_0.2") == numpy.abs(m["nsd"][both]).max()
    diff = c.difference()
    assert numpy.allclose(diff[..., :3], numpy.abs(a.image - b.image)[..., :3])
    with pytest.raises(dvrdiff.UsageError, match="alpha 0.75: not compared"):
        c.maps(0.75)
    with pytest.raises(dvrdiff.UsageError, match="metric \"nope\""):
        c.metric("nope")


def test_specs_are_rendered_with_their_records():
    c = dvrdiff.compare(small("levoy", 24), small("coherent-projection", 24))
    assert c.has_data and c.a.records is not None
    keys = [d["key"] for d in dvrdiff.compare(*pair(16)).meaning_differences()]
    assert "color_lighting.opacity_correction" in keys  # DISC against the power law


def test_image_level_only_and_bad_pairs():
    a = dvrdiff.render(small("levoy", 16))
    b = dvrdiff.render(small("levoy", 16, **{"classification.color_domain": "NAS"}))
    c = dvrdiff.compare(a, b)
    assert not c.has_data and c.metric("nsd_abs_0.95") is None
    with pytest.raises(dvrdiff.UsageError, match="no data-level metrics"):
        c.maps(0.95)
    with pytest.raises(dvrdiff.SizeError, match="16x16 and 8x8") as e:
        dvrdiff.compare(a, dvrdiff.render(small("levoy", 8)))
    assert e.value.exit_code == 5 and e.value.kind == "size" and isinstance(e.value, ValueError)
    with pytest.raises(dvrdiff.UsageError, match="pairing"):
        dvrdiff.compare(a, b, pairing="diagonal")
    with pytest.raises(dvrdiff.UsageError, match="alphas"):
        dvrdiff.compare(a, b, alphas=[1.5])


def test_the_corr_reading_matches_the_command(tmp_path, dvrdiff_bin):
    # A binary surface of one colour and opacity (Fig. 11): Pearson's Corr is undefined on
    # its constant vectors; the accumulated reading gives a value, the same as the command's.
    sets = {"scene.volume": {"generator": "ramp", "n": 4, "axis": "x", "low": 0, "high": 255},
            "classification.combine": "replace", "color_lighting.opacity_correction.convention": "none",
            "reconstruction.sampling.pattern": "REG", "reconstruction.sampling.step": 0.1,
            "classification.surface": {"type": "BIN", "range": [127, 255], "color": [1, 1, 1], "opacity": 0.45}}
    a = dvrdiff.render(small("levoy", 16, **sets), records=True)
    b = dvrdiff.render(small("levoy", 16, **dict(sets, **{"classification.surface.opacity": 0.3})), records=True)
    plain = dvrdiff.compare(a, b, alphas=[0.75]).to_dict()["pairs"][0]["data"]
    assert plain["corr_reading"] == "values=composited,form=pearson,leading=keep"
    assert plain["alphas"][0]["corr"]["A"]["mean"] is None
    acc = dvrdiff.compare(a, b, alphas=[0.75], corr="values=accumulated").to_dict()["pairs"][0]["data"]
    assert acc["corr_reading"] == "values=accumulated,form=pearson,leading=keep"
    assert 0.5 < acc["alphas"][0]["corr"]["A"]["mean"] < 1.0
    a.save(str(tmp_path / "a.exr"), records=str(tmp_path / "a-rec.exr"))
    b.save(str(tmp_path / "b.exr"), records=str(tmp_path / "b-rec.exr"))
    out = subprocess.run([dvrdiff_bin, "compare", str(tmp_path / "a.exr") + "+" + str(tmp_path / "a-rec.exr"),
                          str(tmp_path / "b.exr") + "+" + str(tmp_path / "b-rec.exr"), "--alpha", "0.75",
                          "--corr", "values=accumulated", "--format", "json"],
                         check=True, capture_output=True, text=True).stdout
    cmd = json.loads(out[out.index("{"):])["pairs"][0]["data"]
    assert cmd["alphas"][0]["corr"]["A"]["mean"] == acc["alphas"][0]["corr"]["A"]["mean"]
    with pytest.raises(dvrdiff.UsageError, match="corr: \"form=spearman\""):
        dvrdiff.compare(a, b, corr="form=spearman")
