import numpy

import dvrdiff
from conftest import small


def test_explain_two_items():
    a = small("levoy", 24)
    b = a.set({"classification.color_domain": "AS", "reconstruction.sampling.step": 0.5})
    calls = []
    e = dvrdiff.explain(a, b, metrics=["grey.mae"], progress=lambda d, n: calls.append((d, n)))
    d = e.to_dict()
    assert e.exact and e.renders == 4  # 2^2 specs, exact Shapley values
    assert calls and calls[-1][0] == 4
    m = d["metrics"]["grey.mae"]
    assert [g["items"] for g in m["groups"]] == [["classification.color_domain"], ["reconstruction.sampling.step"]]
    total = sum(g["shapley"] for g in m["groups"])
    assert abs(total - m["total"]) < 1e-9 * max(1.0, abs(m["total"]))  # efficiency
    assert "data:image/png;base64," in e.html()
    assert "grey.mae" in e.text()


def test_notebook_pictures():
    f = dvrdiff.render(small("levoy", 16), records=True)
    png = f._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    c = dvrdiff.compare(f, f)
    page = c._repr_html_()
    assert "<table>" in page and page.count("data:image/png;base64,") == 3
    assert "levoy" in repr(f) and "Records" in repr(f.records) and "Comparison" in repr(c)
    assert "Volume 3x3x3" in repr(dvrdiff.make_volume(f.spec))
