"""dvrdiff: direct volume rendering variants, compared at the image and the data level.

The library of the ``dvrdiff`` command from Python, with NumPy arrays in and out::

    import dvrdiff, numpy
    volume = dvrdiff.Volume(numpy.zeros((8, 8, 8), "f4"))
    frame = dvrdiff.render(dvrdiff.spec("levoy"), volume, records=True)
    frame.image          # H x W x 4 float32, linear, associated alpha
    frame.records.data   # every sample record, a NumPy structured array

docs/python.md describes the whole API.
"""

from ._errors import Error, UsageError, SpecError, InputError, OutputError, InternalError, SizeError
from . import _core
from ._core import Volume, Spec, Frame, Records, Comparison, Explanation
from ._api import (spec, presets, load_volume, make_volume, render, compare, explain,
                   load_frame, frame_from_image, read_records, write_records, read_png,
                   fit_tf, advise, value_summary, volpack_available,
                   run_compare, studies, study_file, run_study, accuracy)
from . import _display

__version__ = _core.__version__

__all__ = [
    "Error", "UsageError", "SpecError", "InputError", "OutputError", "InternalError", "SizeError",
    "Volume", "Spec", "Frame", "Records", "Comparison", "Explanation",
    "spec", "presets", "load_volume", "make_volume", "render", "compare", "explain",
    "load_frame", "frame_from_image", "read_records", "write_records", "read_png",
    "fit_tf", "advise", "value_summary", "volpack_available",
    "run_compare", "studies", "study_file", "run_study", "accuracy",
]

_display.install()
