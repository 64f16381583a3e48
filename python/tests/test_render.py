import gc

import numpy
import pytest

import dvrdiff
from conftest import small


def composite(records, width, height):
    """Front-to-back "over" of every pixel's records, in NumPy: what the image must be."""
    img = numpy.zeros((height * width, 4))
    o = records.offsets
    d = records.data
    for p in range(width * height):
        c = numpy.zeros(3)
        a = 0.0
        for r in d[o[p]:o[p + 1]]:
            c += (1 - a) * numpy.array([r["r"], r["g"], r["b"]])
            a += (1 - a) * r["alpha"]
        img[p, :3] = c
        img[p, 3] = a
    return img.reshape(height, width, 4)


@pytest.mark.parametrize("preset", ["levoy", "splatting", "coherent-projection"])
def test_records_composite_to_the_image(preset):
    s = small(preset, 24, **{"classification.color_domain": "NAS"})
    f = dvrdiff.render(s, records=True)
    assert f.image.shape == (24, 24, 4) and f.image.dtype == numpy.float32
    assert f.records.width == 24 and f.records.total == len(f.records.data) > 0
    assert f.records.data.dtype == dvrdiff.Records.dtype
    assert list(f.records.data.dtype.names) == ["t0", "t1", "scalar", "r", "g", "b", "alpha",
                                                "alpha_raw", "accumulated_alpha", "source"]
    numpy.testing.assert_allclose(composite(f.records, 24, 24), f.image, atol=2e-5)
    assert f.records.counts().sum() == f.records.total
    p = f.records.pixel(12, 12)
    assert len(p) == f.records.counts()[12, 12]
    assert numpy.all(numpy.diff(p["accumulated_alpha"]) >= 0)  # monotone along the ray


def test_arrays_are_views_that_keep_the_frame_alive():
    f = dvrdiff.render(small("levoy", 16), records=True)
    image, data = f.image, f.records.data
    first = image.copy(), data.copy()
    assert not image.flags.writeable and not data.flags.writeable
    assert not image.flags.owndata  # a view into the frame, not a copy
    del f
    gc.collect()
    assert numpy.array_equal(image, first[0])
    assert data.tobytes() == first[1].tobytes()


def test_threads_never_change_a_bit():
    s = small("splatting", 40, **{"classification.color_domain": "NAS"})
    a = dvrdiff.render(s, records=True, threads=1)
    b = dvrdiff.render(s, records=True, threads=2)
    assert a.image.tobytes() == b.image.tobytes()
    assert a.records == b.records


def test_simd_lanes_never_change_a_bit():
    s = small("splatting", 40, **{"classification.color_domain": "NAS"})
    frames = [dvrdiff.render(s, simd_lanes=n) for n in (0, 1, 2, 4)]
    assert frames[1].stats["kernel"].endswith("/lanes1_baseline")
    assert frames[2].stats["kernel"].endswith("/lanes2_baseline")
    assert "/lanes4_" in frames[3].stats["kernel"]
    for f in frames[1:]:
        assert f.image.tobytes() == frames[0].image.tobytes()
    with pytest.raises(dvrdiff.UsageError, match="simd_lanes: 3"):
        dvrdiff.render(s, simd_lanes=3)


def test_rows_render_the_whole_frame_band_by_band():
    s = small("splatting", 40, **{"classification.color_domain": "NAS"})
    whole = dvrdiff.render(s, records=True)
    n = 0
    for y0, y1 in ((0, 16), (16, 32), (32, 40)):
        band = dvrdiff.render(s, records=True, rows=(y0, y1))
        assert band.image[y0:y1].tobytes() == whole.image[y0:y1].tobytes()
        assert not band.image[:y0].any() and not band.image[y1:].any()
        counts = band.records.counts()
        assert counts[:y0].sum() == 0 and counts[y1:].sum() == 0
        for y in range(y0, y1):
            for x in range(40):
                assert band.records.pixel(x, y).tobytes() == whole.records.pixel(x, y).tobytes()
        n += band.records.total
    assert n == whole.records.total > 0
    with pytest.raises(dvrdiff.UsageError, match="rows"):
        dvrdiff.render(s, rows=(8, 16))


def test_records_alpha_cuts_each_pixel_after_the_crossing():
    s = small("levoy", 32, **{"reconstruction.termination": 1.0})
    full = dvrdiff.render(s, records=True)
    cut = dvrdiff.render(s, records=True, records_alpha=0.2)
    assert cut.records_alpha == 0.2 and cut.records.total < full.records.total
    counts = cut.records.counts().ravel()
    last = cut.records.data["accumulated_alpha"][numpy.cumsum(counts)[counts > 0] - 1]
    reached = full.image[..., 3].ravel()[counts > 0] >= 0.2
    assert reached.any() and numpy.all(last[reached] >= 0.2)
    with pytest.raises(dvrdiff.UsageError, match="records_alpha"):
        dvrdiff.render(s, records=True, records_alpha=0)


def test_stats_say_what_ran():
    f = dvrdiff.render(small("levoy", 32))
    st = f.stats
    assert st["rays"] == 32 * 32 and st["samples"] > 0 and st["threads"] >= 1
    assert st["kernel"]  # the typed loop's name
    assert f.records is None


def test_rgb_is_the_png_preview(tmp_path):
    f = dvrdiff.render(small("levoy", 20, **{"scene.background": [0.2, 0.4, 0.6]}))
    f.save(tmp_path / "x.exr", png=tmp_path / "x.png")
    rgb, spec_json = dvrdiff.read_png(tmp_path / "x.png")
    assert numpy.array_equal(rgb, f.rgb())
    assert dvrdiff.spec(__import__("json").loads(spec_json)) == f.spec
    black = f.rgb(background=(0, 0, 0))
    assert not numpy.array_equal(black, rgb)


def test_render_of_a_preset_name_and_a_missing_volume_file():
    assert dvrdiff.render("levoy").source == "levoy"
    with pytest.raises(dvrdiff.InputError, match="nowhere.nrrd"):
        dvrdiff.render(dvrdiff.spec("levoy", {"scene.volume": {"file": "nowhere.nrrd"}}))
