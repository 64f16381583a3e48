import numpy
import pytest

import dvrdiff
from conftest import HEAD, small


def test_the_readme_line():
    v = dvrdiff.Volume(numpy.zeros((8, 8, 8), "f4"))
    assert dvrdiff.render(dvrdiff.spec("levoy"), v).image.shape == (256, 256, 4)


def test_array_axes_are_x_y_z():
    a = numpy.arange(2 * 3 * 4, dtype=numpy.float32).reshape(2, 3, 4)
    v = dvrdiff.Volume(a, spacing=(1, 2, 3), origin=(-1, 0, 1))
    assert v.dims == [2, 3, 4]
    assert v.spacing == [1, 2, 3] and v.origin == [-1, 0, 1]
    assert numpy.array_equal(v.values, a)
    assert v.values.flags.f_contiguous and not v.values.flags.writeable
    # a[i, j, k] is sample (i, j, k); axes="zyx" takes array[z, y, x] (SimpleITK's order).
    w = dvrdiff.Volume(a.transpose(), axes="zyx")
    assert w.dims == [2, 3, 4] and numpy.array_equal(w.values, a)
    assert v.range == (0.0, 23.0)


@pytest.mark.parametrize("dtype,kept", [("u1", "uint8"), ("u2", "uint16"), ("i2", "int16"),
                                         ("f4", "float32"), ("f8", "float32"), ("i4", "float32"),
                                         ("?", "float32")])
def test_sample_types(dtype, kept):
    a = (numpy.arange(27) % 2).reshape(3, 3, 3).astype(dtype)
    v = dvrdiff.Volume(a)
    assert v.source_type == kept
    assert numpy.array_equal(v.values, a.astype(numpy.float32))
    # 8- and 16-bit integers stay as they are in memory: the view has their dtype, no copy.
    assert v.values.dtype == numpy.dtype(kept)
    assert v.nbytes == 27 * numpy.dtype(kept).itemsize


def test_bad_arrays_say_what_was_expected():
    with pytest.raises(dvrdiff.UsageError, match="2 dimensions .expected 3"):
        dvrdiff.Volume(numpy.zeros((4, 4)))
    with pytest.raises(dvrdiff.UsageError, match="dtype complex"):
        dvrdiff.Volume(numpy.zeros((2, 2, 2), complex))
    with pytest.raises(dvrdiff.UsageError, match="axes"):
        dvrdiff.Volume(numpy.zeros((2, 2, 2)), axes="yxz")
    with pytest.raises(dvrdiff.Error, match="spacing"):
        dvrdiff.Volume(numpy.zeros((2, 2, 2)), spacing=(1, 0, 1))
    with pytest.raises(dvrdiff.Error):
        dvrdiff.Volume(numpy.zeros((0, 2, 2)))


def test_array_and_file_render_the_same_bits(head_array):
    """The head as a NumPy array (read here without dvrdiff) and through dvrdiff's .den reader
    give the same samples and the same image, bit for bit."""
    from_file = dvrdiff.load_volume(HEAD)
    from_array = dvrdiff.Volume(head_array)
    assert from_file.dims == from_array.dims == [128, 128, 84]
    assert from_array.source_type == from_file.source_type == "uint8"
    assert numpy.array_equal(from_file.values, from_array.values)
    s = small("levoy", 48)
    s, _ = dvrdiff.fit_tf(s, from_file, "percentiles")
    a = dvrdiff.render(s, from_file).image
    b = dvrdiff.render(s, from_array).image
    assert a.tobytes() == b.tobytes()
    assert a[..., 3].max() > 0.1  # the fitted classification shows the head


def test_load_volume_raw_and_errors(tmp_path):
    a = numpy.random.default_rng(1).integers(0, 65535, (5, 4, 3), dtype=numpy.uint16)
    path = tmp_path / "v.raw"
    path.write_bytes(a.astype(">u2").tobytes(order="F"))
    v = dvrdiff.load_volume(path, type="uint16", dims=(5, 4, 3), endian="big", spacing=(2, 2, 2))
    assert numpy.array_equal(v.values, a) and v.spacing == [2, 2, 2]
    with pytest.raises(dvrdiff.InputError, match="v.raw"):
        dvrdiff.load_volume(path, type="uint16", dims=(5, 4, 4))
    with pytest.raises(dvrdiff.InputError, match="missing.nrrd"):
        dvrdiff.load_volume(tmp_path / "missing.nrrd")


def test_make_volume_of_a_generator():
    v = dvrdiff.make_volume(dvrdiff.spec("levoy"))
    assert v.dims == [3, 3, 3]
    assert set(numpy.unique(v.values)) == {0.0, 255.0}
