#!/usr/bin/python3
"""Volume files written by independent tools read as the volume they were written from.

VolPack's MRI head, brainsmall.den (128x128x84 uint8, x fastest), is written by another
tool in each format dvrdiff reads: nibabel (NIfTI-1 .nii and .nii.gz, NIfTI-2 .nii, a
NIfTI-1 .hdr/.img pair), VTK (MetaImage .mha and .mhd, raw and zlib; VTK XML image data
in every data mode, raw and zlib) or teem-unu (NRRD, raw and gzip). For each file,
`dvrdiff info` must accept it as 128x128x84 uint8, and `dvrdiff render` of it must give the
same pixels, bit for bit, as the render of the .den with the same spec: the renders' EXR
files must hold the same compressed pixel chunks (their headers differ only in the spec's
file name), `dvrdiff compare` must find no differing pixel, and the image must not be
black.

Run with Debian's /usr/bin/python3 (python3-nibabel, python3-vtk9, teem-apps):
  independent_writers.py --writer nibabel|vtk|unu --dvrdiff PATH [--den PATH]
Exit 0 when every file passes, 1 on a failure, 77 (skipped) when the writer's module or
program, or brainsmall.den, is missing.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

SKIP = 77
DEN = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"


def read_den(path):
    """The .den volume as (dims, bytes), read from its 62-byte header (data/den.cpp)."""
    with open(path, "rb") as f:
        data = f.read()
    order = "<" if data[0:2] == b"\x01\x00" else ">"
    shorts = struct.unpack(order + "29h", data[:58])
    (length,) = struct.unpack(order + "i", data[58:62])
    dims = shorts[25:28]
    assert dims[0] * dims[1] * dims[2] == length == len(data) - 62, "not a whole .den file"
    return dims, data[62:]


def write_nibabel(dims, samples, out):
    import nibabel
    import numpy

    # .den is x fastest: C order (z, y, x); nibabel wants (x, y, z) and writes it x fastest.
    volume = numpy.frombuffer(samples, dtype=numpy.uint8).reshape(dims[2], dims[1], dims[0])
    volume = numpy.ascontiguousarray(volume.transpose(2, 1, 0))
    files = []
    for name, image in [("nib1.nii", nibabel.Nifti1Image), ("nib1.nii.gz", nibabel.Nifti1Image),
                        ("nib2.nii", nibabel.Nifti2Image), ("nibpair.hdr", nibabel.Nifti1Pair)]:
        path = os.path.join(out, name)
        img = image(volume, numpy.eye(4))
        img.set_data_dtype(numpy.uint8)
        nibabel.save(img, path)
        files.append(path)
    return files


def write_vtk(dims, samples, out):
    import vtk
    from vtk.util import numpy_support
    import numpy

    image = vtk.vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(1, 1, 1)
    image.SetOrigin(0, 0, 0)
    array = numpy_support.numpy_to_vtk(numpy.frombuffer(samples, dtype=numpy.uint8), deep=1)
    array.SetName("density")
    image.GetPointData().SetScalars(array)
    files = []
    for name, compress in [("vtk.mha", False), ("vtkz.mha", True), ("vtk.mhd", False), ("vtkz.mhd", True)]:
        path = os.path.join(out, name)
        w = vtk.vtkMetaImageWriter()
        w.SetInputData(image)
        w.SetFileName(path)
        if name.endswith(".mhd"):
            w.SetRAWFileName(path[:-4] + ".raw" if not compress else path[:-4] + ".zraw")
        w.SetCompression(compress)
        w.Write()
        files.append(path)
    # Every data mode, uncompressed and zlib; appended raw and base64; both header types.
    modes = [("ascii", 0, False, True, "UInt32"), ("binary", 1, False, True, "UInt32"),
             ("binaryz", 1, True, True, "UInt64"), ("appended", 2, False, False, "UInt32"),
             ("appendedz", 2, True, False, "UInt64"), ("appended64", 2, False, True, "UInt64"),
             ("appended64z", 2, True, True, "UInt32")]
    for name, mode, compress, encode, header in modes:
        if mode == 0 and compress:
            continue
        path = os.path.join(out, "vtk-%s.vti" % name)
        w = vtk.vtkXMLImageDataWriter()
        w.SetInputData(image)
        w.SetFileName(path)
        w.SetDataMode(mode)
        w.SetEncodeAppendedData(encode)
        w.SetHeaderTypeToUInt64() if header == "UInt64" else w.SetHeaderTypeToUInt32()
        if compress:
            w.SetCompressorTypeToZLib()
        else:
            w.SetCompressorTypeToNone()
        if not w.Write():
            raise RuntimeError("vtkXMLImageDataWriter failed for " + path)
        files.append(path)
    return files


def write_unu(dims, samples, out):
    raw = os.path.join(out, "head.raw")
    with open(raw, "wb") as f:
        f.write(samples)
    plain = os.path.join(out, "unu.nrrd")
    zipped = os.path.join(out, "unuz.nrrd")
    subprocess.run(["teem-unu", "make", "-i", raw, "-t", "uchar", "-s"] + [str(d) for d in dims] +
                   ["-e", "raw", "-o", plain], check=True, capture_output=True)
    subprocess.run(["teem-unu", "save", "-f", "nrrd", "-e", "gzip", "-i", plain, "-o", zipped],
                   check=True, capture_output=True)
    return [plain, zipped]


def exr_chunks(path):
    """The (y, compressed bytes) chunks of a single-part scanline EXR, whatever its header."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:4] == b"\x76\x2f\x31\x01", path + ": not an EXR"
    at, window, compression = 8, None, None
    while data[at] != 0:  # attributes: name\0 type\0 size value
        name_end = data.index(b"\0", at)
        type_end = data.index(b"\0", name_end + 1)
        (size,) = struct.unpack("<i", data[type_end + 1:type_end + 5])
        value = data[type_end + 5:type_end + 5 + size]
        name = data[at:name_end]
        if name == b"dataWindow":
            window = struct.unpack("<4i", value)
        if name == b"compression":
            compression = value[0]
        at = type_end + 5 + size
    at += 1
    lines = {0: 1, 1: 1, 2: 1, 3: 16, 4: 32, 5: 16, 6: 16, 7: 32, 8: 256, 9: 256}[compression]
    count = (window[3] - window[1] + lines) // lines
    offsets = struct.unpack("<%dQ" % count, data[at:at + 8 * count])
    chunks = []
    for offset in offsets:
        y, size = struct.unpack("<ii", data[offset:offset + 8])
        chunks.append((y, data[offset + 8:offset + 8 + size]))
    return chunks


def run(dvrdiff, *args):
    return subprocess.run([dvrdiff] + list(args), capture_output=True, text=True)


def render(dvrdiff, volume, exr):
    return run(dvrdiff, "render", "levoy", "--set", "scene.volume.file=" + volume, "--set", "image.width=64",
               "--set", "image.height=64", "--fit-tf", "percentiles", "-o", exr)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--writer", choices=["nibabel", "vtk", "unu"], required=True)
    parser.add_argument("--dvrdiff", required=True)
    parser.add_argument("--den", default=DEN)
    a = parser.parse_args()
    if not os.path.exists(a.den):
        print("skipped: %s is not installed (libvolpack1-dev)" % a.den)
        return SKIP
    try:
        if a.writer == "nibabel":
            import nibabel  # noqa: F401
        elif a.writer == "vtk":
            import vtk  # noqa: F401
        elif shutil.which("teem-unu") is None:
            raise ImportError("teem-unu")
    except ImportError as e:
        print("skipped: %s is not available (%s)" % (a.writer, e))
        return SKIP
    dims, samples = read_den(a.den)
    out = tempfile.mkdtemp(prefix="dvrdiff-independent-%s-" % a.writer)
    failures = []
    try:
        write = {"nibabel": write_nibabel, "vtk": write_vtk, "unu": write_unu}[a.writer]
        files = write(dims, samples, out)
        reference = os.path.join(out, "den.exr")
        r = render(a.dvrdiff, a.den, reference)
        if r.returncode != 0:
            print("FAIL: render of the .den: " + r.stderr)
            return 1
        expected = exr_chunks(reference)
        for volume in files:
            name = os.path.basename(volume)
            info = run(a.dvrdiff, "info", volume)
            dims_line = "dims %dx%dx%d" % tuple(dims)
            if info.returncode != 0 or dims_line not in info.stdout or "type: uint8" not in info.stdout:
                failures.append("%s: info exit %d: %s%s" % (name, info.returncode, info.stdout, info.stderr))
                continue
            fmt = next(line for line in info.stdout.splitlines() if line.startswith("format: "))
            exr = os.path.join(out, name + ".exr")
            r = render(a.dvrdiff, volume, exr)
            if r.returncode != 0:
                failures.append("%s: render exit %d: %s" % (name, r.returncode, r.stderr))
                continue
            same = exr_chunks(exr) == expected
            c = run(a.dvrdiff, "compare", reference, exr, "--format", "json")
            image = json.loads(c.stdout)["pairs"][0]["image"] if c.returncode == 0 else None
            differing = image["differing_pixels"] if image else None
            print("%-22s %s: %s (compare: %s differing pixels of %s, %s not black)" % (
                name, "bit for bit the .den's pixels" if same else "DIFFERENT pixels", fmt[8:],
                differing, image["pixels"] if image else "?", image["nonblack_pixels"] if image else "?"))
            if not same or differing != 0 or image["nonblack_pixels"] == 0:
                failures.append("%s: the render differs from the .den's (compare exit %d: %s)" % (
                    name, c.returncode, c.stderr.strip()))
    finally:
        shutil.rmtree(out, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
