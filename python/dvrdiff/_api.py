"""The functions of the dvrdiff package: specs, volumes, rendering, comparing, files."""

import json
import os

import numpy

from . import _core
from ._errors import UsageError


def _assignments(overrides):
    """{"image.width": 512, "classification.color_domain": "NAS"} -> ["image.width=512", ...]:
    each value as JSON, as ``--set`` reads it."""
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise UsageError("overrides: a %s (expected a dict of spec keys to values)"
                         % type(overrides).__name__)
    out = []
    for key, value in overrides.items():
        if not isinstance(key, str) or not key:
            raise UsageError("overrides: key %r (expected a spec key path such as image.width)" % (key,))
        try:
            text = json.dumps(value, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise UsageError("overrides: %s: %r (expected a JSON value: %s)" % (key, value, e)) from None
        out.append("%s=%s" % (key, text))
    return out


def spec(source="levoy", overrides=None, **items):
    """A validated spec from a preset name, a spec file (JSON), a dict of spec JSON or a Spec,
    with ``overrides`` (spec key paths to values, like ``--set``) applied in order, then
    ``items`` (the same with ``__`` for the dots: ``image__width=512``). Raises SpecError
    naming the key, as ``dvrdiff spec check`` does."""
    sets = _assignments(overrides) + _assignments({k.replace("__", "."): v for k, v in items.items()})
    if isinstance(source, _core.Spec):
        return _core._spec_with(source, sets)
    if isinstance(source, dict):
        return _core._spec_from_dict(source, sets)
    if isinstance(source, os.PathLike):
        source = os.fspath(source)
    if not isinstance(source, str):
        raise UsageError("spec: a %s (expected a preset name, a spec file, a dict or a Spec)"
                         % type(source).__name__)
    return _core._load_spec(source, sets)


def presets():
    """Every preset (the paper's Tables 3 and 4): dicts with name, citation, description, notes."""
    return _core._presets()


def load_volume(path, *, format="auto", type=None, dims=None, endian="little", header_bytes=0,
                spacing=None, origin=None, allow_nonfinite=False):
    """A volume file, read as ``scene.volume.file`` reads it (NRRD, VolPack .den, raw with
    ``type`` and ``dims``; see docs/file-formats.md). ``spacing``/``origin`` override the file's."""
    return _core._load_volume(os.fspath(path), format, type, None if dims is None else tuple(dims),
                              endian, header_bytes, None if spacing is None else tuple(spacing),
                              None if origin is None else tuple(origin), allow_nonfinite)


def make_volume(spec_or_source):
    """The volume a spec's scene.volume describes (a generator of the paper's test data, or a
    file)."""
    return _core._make_volume(_as_spec(spec_or_source))


def _as_spec(s):
    return s if isinstance(s, _core.Spec) else spec(s)


def render(spec_or_source, volume=None, *, records=False, records_alpha=1.0, threads=0,
           max_record_bytes=0, simd_lanes=0, rows=None):
    """Renders a spec (or a preset name, spec file or dict) over ``volume`` (a Volume; None:
    the spec's own scene.volume). ``records=True`` keeps the sample records, up to the pixel's
    accumulated opacity ``records_alpha`` (1: every record). ``simd_lanes`` (0: the widest this
    CPU runs; 1, 2 or 4) chooses the SIMD lanes of the kernels that have them. The result is
    bit-identical for any ``threads`` and any ``simd_lanes``. ``rows=(y0, y1)`` renders only
    the image rows y0 <= y < y1 (each a multiple of 16 or the image height), the whole frame's
    bits there, the other rows transparent without records: a frame's records a band at a
    time. The GIL is released while rendering."""
    s = _as_spec(spec_or_source)
    source = spec_or_source if isinstance(spec_or_source, str) else (s.preset or "spec")
    window = (0, 0) if rows is None else (int(rows[0]), int(rows[1]))
    return _core._render(s, volume, records, float(records_alpha), int(threads),
                         int(max_record_bytes), source, int(simd_lanes), window)


def compare(a, b, alphas=(0.75, 0.95), *, pairing="auto", corr="", volume=None, threads=0,
            labels=("A", "B")):
    """Compares two renderings as ``dvrdiff compare`` does: ``a`` and ``b`` are Frames (data-level
    metrics when both carry records), or specs / preset names, which are rendered here with every
    sample record (over ``volume`` when given). ``corr`` is the Corr reading as ``--corr`` takes it
    (``"values=accumulated,form=cosine"``; empty: the default). Returns a Comparison: ``to_dict()``
    (the JSON of ``dvrdiff compare --format json``), ``text()``, ``maps(alpha)``, ``difference()``."""
    fa = a if isinstance(a, _core.Frame) else render(a, volume, records=True, threads=threads)
    fb = b if isinstance(b, _core.Frame) else render(b, volume, records=True, threads=threads)
    alphas = [float(x) for x in (alphas if not isinstance(alphas, (int, float)) else [alphas])]
    return _core._compare(fa, fb, alphas, pairing, int(threads), labels[0], labels[1], corr)


def explain(a, b, metrics=("grey.mae", "nsd.0.95"), *, budget=256, max_exact_groups=8, seed=1,
            threads=0, keep_images=True, progress=None):
    """Which spec items make the renderings of specs ``a`` and ``b`` differ, and how much of each
    metric each carries (Shapley values; docs/explain.md). ``progress(done, planned)`` is called
    after each render. Renders each spec's own scene.volume."""
    return _core._explain(_as_spec(a), _as_spec(b), list(metrics), int(budget), int(max_exact_groups),
                          int(seed), int(threads), bool(keep_images), progress)


def load_frame(path, records=None):
    """A rendering from our files: a flat EXR, a deep EXR of sample records, or both (``records``
    the deep EXR beside the image). The spec embedded in the files comes with it."""
    paths = [os.fspath(path)] + ([] if records is None else [os.fspath(records)])
    return _core._load_frame(paths)


def frame_from_image(image, spec=None, source="array"):
    """A Frame of an H x W x 4 (or x 3) float array, associated alpha, to compare with others."""
    return _core._frame_from_image(numpy.asarray(image), None if spec is None else _as_spec(spec), source)


def read_records(path):
    """(Records, spec JSON text) of a deep EXR of sample records."""
    return _core._read_records(os.fspath(path))


def write_records(path, records, spec=None):
    """Writes sample records as a deep EXR (atomically), with ``spec`` embedded when given."""
    spec_json = "" if spec is None else _as_spec(spec).json()
    _core._write_records(records, os.fspath(path), spec_json)


def read_png(path):
    """(H x W x 3 uint8 array, spec JSON text) of a PNG (any PNG; ours carry their spec)."""
    return _core._read_png(os.fspath(path))


def fit_tf(spec_or_source, volume, mode="percentiles"):
    """(spec, what was done): the classification's values mapped onto the volume's values,
    ``"range"`` (min .. max) or ``"percentiles"`` (p1 .. p99), as ``--fit-tf`` does."""
    return _core._fit_tf(_as_spec(spec_or_source), volume, mode)


def advise(spec_or_source, volume=None):
    """[(spec key, warning)]: what ``dvrdiff render`` warns about this spec (and volume)."""
    return _core._advise(_as_spec(spec_or_source), volume)


def value_summary(volume):
    """min, max, p1, p50, p99 of a volume's finite samples, and how many there are."""
    return _core._value_summary(volume)


def volpack_available():
    """Whether this build has VolPack's shear-warp engine (algorithm.engine volpack)."""
    return _core._volpack_available()


# ---- The command's workflows (workflow/): folders, reports, studies, accuracy sweeps -------

class _SpecFiles:
    """Spec arguments as the command takes them: preset names and files pass as they are; a
    Spec or dict is written to a temporary spec file for the run."""

    def __init__(self):
        self._dir = None

    def __call__(self, item, name):
        if isinstance(item, (str, os.PathLike)):
            return os.fspath(item)
        s = _as_spec(item)
        if self._dir is None:
            import tempfile
            self._dir = tempfile.TemporaryDirectory(prefix="dvrdiff-")
        path = os.path.join(self._dir.name, "%s.json" % name)
        with open(path, "w") as f:
            f.write(s.json())
        return path

    def close(self):
        if self._dir is not None:
            self._dir.cleanup()


def run_compare(inputs, output=None, *, reference=None, labels=None, alphas=(0.75, 0.95),
                overrides=None, overrides_a=None, overrides_b=None, pairing="auto", corr="", threads=0,
                max_memory="", fit_tf=None, report="folder", maps=True):
    """``dvrdiff compare`` as a call: ``inputs`` are presets, spec files, EXR files (``"a.exr+a-rec.exr"``
    for an image with its records), Specs or dicts; each spec is rendered once with the records
    its alphas need. With ``output`` the folder is written whole (images, maps, metrics.json,
    report.html in the ``report`` form). Returns the JSON of ``--format json`` as a dict."""
    files = _SpecFiles()
    try:
        names = [files(x, "input-%d" % i) for i, x in enumerate(inputs)]
        ref = "" if reference is None else files(reference, "reference")
        return _core._run_compare(names, list(labels or []), ref, [float(a) for a in alphas],
                                  "" if output is None else os.fspath(output), _assignments(overrides),
                                  _assignments(overrides_a), _assignments(overrides_b), pairing, int(threads),
                                  str(max_memory), fit_tf or "", report, not maps, corr)
    finally:
        files.close()


def studies():
    """The built-in comparison studies (the paper's experiments): name, title, paper, counts."""
    return _core._studies()


def study_file(name):
    """A built-in study file as a dict (to edit and save as your own study)."""
    return json.loads(_core._study_text(name))


def run_study(study, output, *, scale=1.0, only=(), threads=0, max_memory="", fit_tf=None,
              report="single"):
    """``dvrdiff study run``: renders a study's specs, runs its comparisons and threshold maps,
    and writes the folder ``output`` whole (tables.txt, index.html, one folder per comparison).
    ``study`` is a built-in name, a study file, or a dict of a study. Returns the tables."""
    if isinstance(study, dict):
        import tempfile
        with tempfile.TemporaryDirectory(prefix="dvrdiff-") as d:
            path = os.path.join(d, "%s.json" % study.get("name", "study"))
            with open(path, "w") as f:
                json.dump(study, f)
            return run_study(path, output, scale=scale, only=only, threads=threads,
                             max_memory=max_memory, fit_tf=fit_tf, report=report)
    return _core._run_study(os.fspath(study), os.fspath(output), float(scale), list(only), int(threads),
                            str(max_memory), fit_tf or "", report)


def accuracy(spec, vary=None, reference=None, *, output=None, repeats=3, overrides=None, threads=0,
             max_memory="", alphas=(0.75, 0.95)):
    """``dvrdiff study accuracy``: every combination of the ``vary`` items ({key: [values]}),
    timed (median of ``repeats`` renders) and measured against ``reference`` (a spec, preset or
    flat EXR; an accuracy study names its own), with the Pareto front of error against time.
    ``spec`` is a preset, spec file, Spec, or an accuracy study name. Returns the JSON dict."""
    files = _SpecFiles()
    try:
        name = spec if isinstance(spec, str) else files(spec, "spec")
        ref = "" if reference is None else files(reference, "reference")
        items = [(k, list(v)) for k, v in (vary or {}).items()]
        return _core._run_accuracy(name, items, ref, _assignments(overrides),
                                   "" if output is None else os.fspath(output), int(repeats), int(threads),
                                   str(max_memory), [float(a) for a in alphas])
    finally:
        files.close()
