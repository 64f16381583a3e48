#!/usr/bin/python3
"""The pictures of docs/reproduction.md, from study outputs.

Usage: scripts/doc_images.py STUDIES_DIR OUT_DIR NAME...
       scripts/doc_images.py --jitter DIR OUT.png

For each study NAME, reads STUDIES_DIR/NAME/index.html (written by `dvrdiff study run NAME
-o STUDIES_DIR/NAME`), takes the pictures it shows -- the renderings, the difference images
and the NS / NSD maps, each once, in the index's order -- and writes one contact sheet,
OUT_DIR/repro-NAME.png: a row of renderings, a row of differences, a row of maps (at most
MAX_MAPS: NSD at the first threshold of each comparison, NS at every one), each picture THUMB pixels wide with its
label below, in a 256-colour palette so that the sheets stay small.

With --jitter, DIR holds step1.png, step1-jitter.png and step01.png (the MRI head of fig1's
br-A at REG step 1 without and with reconstruction.sampling.jitter 1, and at step 0.1):
OUT.png shows the three, cropped to the head, and each step-1 picture's difference from the
step-0.1 one, 8 times brighter.

Needs Pillow (Debian's python3-pil) and NumPy. Exit codes: 0 ok, 2 usage or a missing input.
"""
import html
import os
import re
import sys
from html.parser import HTMLParser

from PIL import Image, ImageDraw, ImageFont

THUMB = 96        # thumbnail width in pixels
LABEL = 12        # label height
COLUMNS = 10      # pictures per row before it wraps
MAX_MAPS = 10     # map thumbnails per study
GAP = 4
BACKGROUND = (255, 255, 255)


class Figures(HTMLParser):
    """The (src, caption) of every <figure> of a study index, in order."""

    def __init__(self):
        super().__init__()
        self.figures, self._src, self._in_caption, self._caption = [], None, False, ""

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self._src = a.get("src")
        elif tag == "figcaption":
            self._in_caption, self._caption = True, ""

    def handle_endtag(self, tag):
        if tag == "figcaption":
            self._in_caption = False
        elif tag == "figure" and self._src:
            self.figures.append((html.unescape(self._src), self._caption.strip()))
            self._src = None

    def handle_data(self, data):
        if self._in_caption:
            self._caption += data


def short_label(caption):
    """'A (/path/specs/A.json)' -> 'A'; '|A - B| RGB, scaled by 2 (max ...)' -> '|A - B|'."""
    m = re.match(r"^(\S+) \(.*\.json\)$", caption)
    if m:
        return m.group(1)
    if caption.startswith("|"):
        return caption[: caption.index("|", 1) + 1]
    return caption


def kind(caption):
    if caption.startswith("|"):
        return "differences"
    if caption.startswith("NS ") or caption.startswith("NSD "):
        return "maps"
    return "renderings"


def sheet(study_dir):
    with open(os.path.join(study_dir, "index.html"), encoding="utf-8") as f:
        parser = Figures()
        parser.feed(f.read())
    rows = {"renderings": [], "differences": [], "maps": []}
    seen_labels, seen_src, first_alpha = set(), set(), {}
    for src, caption in parser.figures:
        # An explanation's path from A to B (a folder with explain.html) is not a figure of
        # the paper: left out.
        if os.path.isfile(os.path.join(study_dir, os.path.dirname(src), "explain.html")):
            continue
        k, label = kind(caption), short_label(caption)
        if src in seen_src or (k != "maps" and label in seen_labels):
            continue
        if k == "maps":
            if len(rows["maps"]) >= MAX_MAPS:
                continue
            # NSD: the first threshold of each comparison ("NSD A-B a=0.75" -> key "NSD A-B");
            # NS maps of a map set (Fig. 5) at every threshold, as the figure shows them.
            key, _, alpha = caption.rpartition(" a=")
            if caption.startswith("NSD ") and first_alpha.setdefault(key, alpha) != alpha:
                continue
        seen_src.add(src)
        seen_labels.add(label)
        rows[k].append((os.path.join(study_dir, src), label))
    return [r for r in (rows["renderings"], rows["differences"], rows["maps"]) if r]


def compose(rows, out_path):
    font = ImageFont.load_default()
    lines = []  # each: list of (path, label), at most COLUMNS
    for row in rows:
        for i in range(0, len(row), COLUMNS):
            lines.append(row[i:i + COLUMNS])
    cell_w, cell_h = THUMB + GAP, THUMB + LABEL + GAP
    width = max(len(line) for line in lines) * cell_w + GAP
    height = len(lines) * cell_h + GAP
    out = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(out)
    for y, line in enumerate(lines):
        for x, (path, label) in enumerate(line):
            with Image.open(path) as im:
                im = im.convert("RGB")
                h = round(im.height * THUMB / im.width)
                im = im.resize((THUMB, min(h, THUMB)), Image.LANCZOS)
                out.paste(im, (GAP + x * cell_w, GAP + y * cell_h))
            text = label if draw.textlength(label, font=font) <= THUMB else label[: THUMB // 6]
            draw.text((GAP + x * cell_w, GAP + y * cell_h + THUMB + 1), text, fill=(0, 0, 0), font=font)
    out.quantize(colors=256).save(out_path, optimize=True)


def jitter_sheet(d, out_path):
    import numpy as np
    names = ["step1.png", "step1-jitter.png", "step01.png"]
    for n in names:
        if not os.path.isfile(os.path.join(d, n)):
            print("doc_images.py: %s: missing (scripts/doc-images.sh renders it)" % os.path.join(d, n), file=sys.stderr)
            return 2
    rgb = [np.asarray(Image.open(os.path.join(d, n)).convert("RGB"), dtype=np.float64) / 255 for n in names]
    tiles = rgb + [np.clip(np.abs(rgb[0] - rgb[2]) * 8, 0, 1), np.clip(np.abs(rgb[1] - rgb[2]) * 8, 0, 1)]
    labels = ["step 1", "step 1, jitter 1", "step 0.1", "|step 1 - 0.1| x8", "|jitter - 0.1| x8"]
    h, w = tiles[0].shape[:2]
    y0, x0, size = h * 40 // 256, w * 30 // 256, min(h, w) * 160 // 256  # the head
    font = ImageFont.load_default()
    out = Image.new("RGB", (5 * (size + GAP) + GAP, size + LABEL + 2 * GAP), BACKGROUND)
    draw = ImageDraw.Draw(out)
    for i, (t, label) in enumerate(zip(tiles, labels)):
        im = Image.fromarray((t[y0:y0 + size, x0:x0 + size] * 255 + 0.5).astype(np.uint8))
        out.paste(im, (GAP + i * (size + GAP), GAP))
        draw.text((GAP + i * (size + GAP), GAP + size + 2), label, fill=(0, 0, 0), font=font)
    tmp = out_path + ".tmp.png"
    out.quantize(colors=256).save(tmp, optimize=True)
    os.replace(tmp, out_path)
    print("%s: %d bytes" % (out_path, os.path.getsize(out_path)))
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == "--jitter":
        return jitter_sheet(argv[2], argv[3])
    if len(argv) < 4:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    studies, out_dir, names = argv[1], argv[2], argv[3:]
    os.makedirs(out_dir, exist_ok=True)
    for name in names:
        d = os.path.join(studies, name)
        if not os.path.isfile(os.path.join(d, "index.html")):
            print("doc_images.py: %s: no index.html (run: dvrdiff study run %s -o %s)" % (d, name, d), file=sys.stderr)
            return 2
        rows = sheet(d)
        if not rows:
            print("doc_images.py: %s: the index shows no picture" % d, file=sys.stderr)
            return 2
        path = os.path.join(out_dir, "repro-%s.png" % name)
        tmp = path + ".tmp.png"
        compose(rows, tmp)
        os.replace(tmp, path)
        print("%s: %d pictures, %d bytes" % (path, sum(len(r) for r in rows), os.path.getsize(path)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
