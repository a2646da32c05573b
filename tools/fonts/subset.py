#!/usr/bin/env python3
"""Cut the app's three UI fonts from their originals (crates/cgar-app/assets/fonts).

egui's default fonts carry every script Ubuntu and Hack cover (670 kB, a quarter of the
gzipped browser build). The app's text is English and German with the lecture's Greek and
mathematical signs, so each font keeps the blocks below, with its hinting (egui hints) and
its layout tables; glyph outlines are unchanged. Three combining signs and ᵀ that neither
font has (n̂, u⃗, Rᵀ) come from DejaVu Sans. Each derivative is renamed as its licence asks.

    python3 -m venv /tmp/fonts && /tmp/fonts/bin/pip install -r tools/fonts/requirements.txt
    /tmp/fonts/bin/python tools/fonts/subset.py            # rewrites the three .ttf files
    /tmp/fonts/bin/python tools/fonts/subset.py --check    # fails when they differ

Sources: Ubuntu-Light.ttf and Hack-Regular.ttf from the epaint_default_fonts crate egui
builds with (found in cargo's registry), DejaVuSans.ttf from Debian's fonts-dejavu-core.
"""
import glob
import io
import os
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "crates", "cgar-app", "assets", "fonts")

# Basic Latin, Latin-1, Latin Extended-A, Greek, general punctuation, super- and subscripts,
# currency, letterlike symbols, number forms, arrows, mathematical operators, geometric shapes
TEXT_BLOCKS = [
    (0x0020, 0x007E), (0x00A0, 0x017F), (0x0370, 0x03FF), (0x2000, 0x206F),
    (0x2070, 0x209F), (0x20A0, 0x20CF), (0x2100, 0x218F), (0x2190, 0x21FF),
    (0x2200, 0x22FF), (0x25A0, 0x25FF),
]
# combining diacritics (n̂), modifier letters (ᵀ), combining marks for symbols (u⃗)
MARK_BLOCKS = [(0x0300, 0x036F), (0x1D2C, 0x1D6A), (0x20D0, 0x20FF)]

FONTS = [
    # (output, source, blocks, new family name, hinting kept: the marks are too few to matter)
    ("UbuntuLight-cgar.ttf", "Ubuntu-Light.ttf", TEXT_BLOCKS, "Ubuntu Light derivative cgar", True),
    ("Hack-cgar.ttf", "Hack-Regular.ttf", TEXT_BLOCKS, "Hack cgar", True),
    ("DejaVuSans-cgar-marks.ttf", "DejaVuSans.ttf", MARK_BLOCKS, "DejaVu Sans cgar marks", False),
]


def source(name):
    if name == "DejaVuSans.ttf":
        return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
    home = os.path.expanduser("~/.cargo/registry/src")
    found = sorted(glob.glob(f"{home}/*/epaint_default_fonts-0.37.*/fonts/{name}"))
    if not found:
        sys.exit(f"{name}: not in {home}: fetch the crate epaint_default_fonts 0.37 (a scratch "
                 "project depending on it, then cargo fetch)")
    return found[-1]


def cut(src, blocks, family, hinted):
    font = TTFont(src, recalcTimestamp=False)
    options = subset.Options()
    options.layout_features = ["*"]
    options.name_IDs = ["*"]
    options.name_languages = ["*"]
    options.notdef_outline = True
    options.hinting = hinted
    options.recalc_timestamp = False
    sub = subset.Subsetter(options)
    sub.populate(unicodes=[c for lo, hi in blocks for c in range(lo, hi + 1)])
    sub.subset(font)
    # name IDs 1, 3, 4, 6, 16 and 17 carry the family; a derivative must not pass as the original
    name = font["name"]
    for rec in list(name.names):
        if rec.nameID in (1, 3, 4, 6, 16, 17, 21, 22):
            name.removeNames(nameID=rec.nameID)
    style = "Regular"
    postscript = family.replace(" ", "") + "-" + style
    for nid, value in [(1, family), (2, style), (3, f"{postscript};cgar"), (4, f"{family}"),
                       (6, postscript)]:
        name.setName(value, nid, 3, 1, 0x409)
        name.setName(value, nid, 1, 0, 0)
    buf = io.BytesIO()
    font.save(buf)
    return buf.getvalue()


def main():
    check = "--check" in sys.argv
    bad = []
    for out, src, blocks, family, hinted in FONTS:
        data = cut(source(src), blocks, family, hinted)
        path = os.path.join(OUT, out)
        if check:
            if not os.path.exists(path) or open(path, "rb").read() != data:
                bad.append(out)
        else:
            with open(path, "wb") as f:
                f.write(data)
            print(f"{out}: {len(data)} bytes from {src}")
    if bad:
        sys.exit("differ from tools/fonts/subset.py's output: " + ", ".join(bad))


if __name__ == "__main__":
    main()
