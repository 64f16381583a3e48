"""How dvrdiff's objects show themselves: short reprs, and in a notebook a frame as its
picture, a comparison as its tables beside the images, an explanation as its page."""

import base64
import html

import numpy

from . import _api, _core


def _volume_repr(v):
    d = v.dims
    lo, hi = v.range
    grid = "rectilinear" if v.rectilinear else "spacing %g %g %g" % tuple(v.spacing)
    return "<dvrdiff.Volume %dx%dx%d %s, %s, values %g .. %g>" % (d[0], d[1], d[2], v.source_type, grid, lo, hi)


def _spec_get(s, key):
    """The spec item at a key path ("image.width"), as JSON values come to Python."""
    node = s.to_dict()
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(key)
        node = node[part]
    return node


def _spec_set(s, overrides=None, **items):
    """A new spec: this one with the overrides applied (see dvrdiff.spec)."""
    return _api.spec(s, overrides, **items)


def _spec_repr(s):
    d = s.to_dict()
    engine = d.get("algorithm", {}).get("engine", "?")
    return "<dvrdiff.Spec %s, %s, %dx%d>" % (s.preset or "(no preset)", engine, s.width, s.height)


def _png_uri(png_bytes):
    return "data:image/png;base64," + base64.b64encode(png_bytes).decode("ascii")


def _frame_repr(f):
    r = f.records
    rec = "" if r is None else ", %d records" % len(r)
    return "<dvrdiff.Frame %dx%d from %s%s>" % (f.width, f.height, f.source or "?", rec)


def _frame_save(f, path, *, png=None, records=None):
    """Writes the image as EXR to ``path``, and optionally a PNG preview and the records
    (deep EXR); each file atomically, with the spec embedded."""
    import os
    if records is not None and f.records is None:  # refused before anything is written
        from ._errors import UsageError
        raise UsageError("records: the frame has none (render with records=True)")
    _core._write_exr(f, os.fspath(path))
    if png is not None:
        _core._write_png(f, os.fspath(png), None)
    if records is not None:
        _core._write_records(f.records, os.fspath(records), f.spec_json)


def _records_repr(r):
    return "<dvrdiff.Records %dx%d, %d records>" % (r.width, r.height, len(r))


def _records_counts(r):
    """Records per pixel, an H x W array."""
    return numpy.diff(r.offsets).astype(numpy.int64).reshape(r.height, r.width)


def _records_pixel(r, x, y):
    """The records of pixel (x, y), front to back (a view into ``data``)."""
    if not (0 <= x < r.width and 0 <= y < r.height):
        raise IndexError("pixel (%d, %d) outside %dx%d" % (x, y, r.width, r.height))
    p = y * r.width + x
    o = r.offsets
    return r.data[int(o[p]):int(o[p + 1])]


def _records_from_arrays(width, height, counts, data):
    """Records from per-pixel counts (H x W or flat, row-major) and a structured array of the
    record fields (Records.dtype), pixel after pixel."""
    return _core.Records._from_counts(int(width), int(height), numpy.ravel(counts), data)


def _fmt(v, digits=4):
    if v is None:
        return "—"
    if isinstance(v, float):
        return "%.*g" % (digits, v)
    return html.escape(str(v))


def _comparison_repr(c):
    grey = c.metric("mae")
    return "<dvrdiff.Comparison %s vs %s, grey MAE %.4g (0-255)%s>" % (
        c.a.source, c.b.source, grey, ", data level" if c.has_data else "")


def _comparison_html(c):
    names = c.metric_names(c.alphas)
    rows = []
    for n in names:
        rows.append("<tr><td><code>%s</code></td><td>%s</td></tr>" % (html.escape(n), _fmt(c.metric(n))))
    meaning = "".join("<li><code>%s</code>: %s vs %s — %s</li>" % (html.escape(m["key"]), html.escape(m["a"]),
                                                                   html.escape(m["b"]), html.escape(m["why"]))
                      for m in c.meaning_differences())
    diff = c.difference()
    d = _core._frame_from_image(numpy.ascontiguousarray(diff), None, "|A - B|")
    imgs = "".join('<figure style="margin:0 8px 0 0"><img src="%s" style="image-rendering:pixelated;width:%dpx"/>'
                   '<figcaption>%s</figcaption></figure>' % (_png_uri(png), min(256, c.a.width), html.escape(cap))
                   for png, cap in ((c.a.png(), "A: " + c.a.source), (c.b.png(), "B: " + c.b.source),
                                    (d.png((0.0, 0.0, 0.0)), "|A − B|")))
    out = ['<div class="dvrdiff-comparison">', '<div style="display:flex">%s</div>' % imgs]
    if meaning:
        out.append("<p>Spec items that change what the numbers mean:</p><ul>%s</ul>" % meaning)
    out.append('<table><tr><th>metric</th><th>value</th></tr>%s</table>' % "".join(rows))
    out.append("<pre>%s</pre></div>" % html.escape(c.text()))
    return "".join(out)


def _explanation_html(e):
    page = e.html("dvrdiff explain")
    return '<iframe srcdoc="%s" style="width:100%%;height:720px;border:0"></iframe>' % html.escape(page, quote=True)


def install():
    V, S, F, R, C, E = _core.Volume, _core.Spec, _core.Frame, _core.Records, _core.Comparison, _core.Explanation
    V.__repr__ = _volume_repr
    S.__repr__ = _spec_repr
    S.__getitem__ = _spec_get
    S.set = _spec_set
    F.__repr__ = _frame_repr
    F._repr_png_ = lambda f: f.png()
    F.save = _frame_save
    R.__repr__ = _records_repr
    R.counts = _records_counts
    R.pixel = _records_pixel
    R.from_arrays = staticmethod(_records_from_arrays)
    C.__repr__ = _comparison_repr
    C._repr_html_ = _comparison_html
    E.__repr__ = lambda e: "<dvrdiff.Explanation %d renders, %s>" % (e.renders, "exact" if e.exact else "sampled")
    E._repr_html_ = _explanation_html
