import json
import os

import numpy
import pytest

import dvrdiff
from conftest import small


def test_frames_round_trip_through_our_files(tmp_path):
    f = dvrdiff.render(small("splatting", 24, **{"classification.color_domain": "NAS"}), records=True)
    f.save(tmp_path / "f.exr", png=tmp_path / "f.png", records=tmp_path / "r.exr")
    g = dvrdiff.load_frame(tmp_path / "f.exr", records=tmp_path / "r.exr")
    assert g.image.tobytes() == f.image.tobytes()
    assert g.records == f.records
    assert g.spec == f.spec
    # A deep EXR alone: the image its records composite to.
    h = dvrdiff.load_frame(tmp_path / "r.exr")
    numpy.testing.assert_allclose(h.image, f.image, atol=2e-5)
    recs, spec_json = dvrdiff.read_records(tmp_path / "r.exr")
    assert recs == f.records and dvrdiff.spec(json.loads(spec_json)) == f.spec


def test_records_from_arrays(tmp_path):
    f = dvrdiff.render(small("levoy", 8), records=True)
    r = f.records
    again = dvrdiff.Records.from_arrays(r.width, r.height, r.counts(), r.data.copy())
    assert again == r
    dvrdiff.write_records(tmp_path / "x.exr", again, f.spec)
    assert dvrdiff.read_records(tmp_path / "x.exr")[0] == r
    with pytest.raises(dvrdiff.InputError):
        dvrdiff.Records.from_arrays(r.width, r.height, r.counts() + 1, r.data.copy())


def test_an_image_array_becomes_a_frame():
    img = numpy.zeros((4, 5, 4), numpy.float32)
    img[..., 3] = 1
    f = dvrdiff.frame_from_image(img)
    assert f.width == 5 and f.height == 4 and f.spec is None
    rgb = dvrdiff.frame_from_image(numpy.ones((4, 5, 3)))
    assert numpy.array_equal(rgb.image[..., 3], numpy.ones((4, 5)))
    with pytest.raises(dvrdiff.UsageError, match="expected height x width x 4"):
        dvrdiff.frame_from_image(numpy.zeros((4, 5)))


def test_bad_files_are_named_and_nothing_is_left(tmp_path):
    bad = tmp_path / "bad.exr"
    bad.write_bytes(b"not an exr at all")
    with pytest.raises(dvrdiff.InputError, match="bad.exr"):
        dvrdiff.load_frame(bad)
    with pytest.raises(dvrdiff.InputError, match="none.exr: no such file"):
        dvrdiff.load_frame(tmp_path / "none.exr")
    f = dvrdiff.render(small("levoy", 8))
    with pytest.raises(dvrdiff.OutputError, match="nodir"):
        f.save(tmp_path / "nodir" / "x.exr")
    assert not (tmp_path / "nodir").exists()
    before = sorted(os.listdir(tmp_path))
    with pytest.raises(dvrdiff.UsageError, match="has none"):
        f.save(tmp_path / "y.exr", records=tmp_path / "y-rec.exr")
    assert "y-rec.exr" not in os.listdir(tmp_path)
    assert set(os.listdir(tmp_path)) - set(before) <= {"y.exr"}
