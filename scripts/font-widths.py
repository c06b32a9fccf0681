#!/usr/bin/env python3
"""Writes src/chart/font.rs: the advance widths of DejaVu Serif, the widest of the fonts the SVG
figures name, for printable ASCII and for every other character in the sources under src/ that
the font has, in thousandths of an em (rounded up), so that a width estimated from them is not
short in that font and, the others being narrower, in none of them.

Usage: scripts/font-widths.py [FONT.ttf]  (default /usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf)
Reads the TrueType tables head, hhea, hmtx and cmap (format 4) with the standard library only.
"""
import math
import pathlib
import struct
import sys

root = pathlib.Path(__file__).resolve().parent.parent
path = sys.argv[1] if len(sys.argv) > 1 else "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf"
data = pathlib.Path(path).read_bytes()

num_tables = struct.unpack(">H", data[4:6])[0]
tables = {}
for k in range(num_tables):
    tag, _, offset, length = struct.unpack(">4sIII", data[12 + 16 * k : 28 + 16 * k])
    tables[tag.decode()] = (offset, length)

units = struct.unpack(">H", data[tables["head"][0] + 18 : tables["head"][0] + 20])[0]
metrics = struct.unpack(">H", data[tables["hhea"][0] + 34 : tables["hhea"][0] + 36])[0]
hmtx = tables["hmtx"][0]
advance = [struct.unpack(">H", data[hmtx + 4 * g : hmtx + 4 * g + 2])[0] for g in range(metrics)]

cmap = tables["cmap"][0]
count = struct.unpack(">H", data[cmap + 2 : cmap + 4])[0]
sub = None
for k in range(count):
    platform, encoding, offset = struct.unpack(">HHI", data[cmap + 4 + 8 * k : cmap + 12 + 8 * k])
    fmt = struct.unpack(">H", data[cmap + offset : cmap + offset + 2])[0]
    if platform == 3 and encoding == 1 and fmt == 4:
        sub = cmap + offset
if sub is None:
    sys.exit("no Unicode BMP cmap (platform 3, encoding 1, format 4)")
seg2 = struct.unpack(">H", data[sub + 6 : sub + 8])[0]
seg = seg2 // 2
ends = struct.unpack(f">{seg}H", data[sub + 14 : sub + 14 + seg2])
starts = struct.unpack(f">{seg}H", data[sub + 16 + seg2 : sub + 16 + 2 * seg2])
deltas = struct.unpack(f">{seg}h", data[sub + 16 + 2 * seg2 : sub + 16 + 3 * seg2])
range_at = sub + 16 + 3 * seg2
ranges = struct.unpack(f">{seg}H", data[range_at : range_at + seg2])


def glyph(code):
    for k in range(seg):
        if starts[k] <= code <= ends[k]:
            if ranges[k] == 0:
                return (code + deltas[k]) & 0xFFFF
            at = range_at + 2 * k + ranges[k] + 2 * (code - starts[k])
            g = struct.unpack(">H", data[at : at + 2])[0]
            return (g + deltas[k]) & 0xFFFF if g else 0
    return 0


def width(c):
    g = glyph(ord(c))
    if g == 0:
        return None
    return math.ceil(1000 * advance[min(g, metrics - 1)] / units)


ascii_widths = [width(chr(c)) for c in range(0x20, 0x7F)]
others = sorted(
    {c for f in (root / "src").rglob("*.rs") for c in f.read_text() if ord(c) > 0x7E and ord(c) <= 0xFFFF}
)
others = [(c, width(c)) for c in others]
others = [(c, w) for c, w in others if w is not None]
widest = max(ascii_widths + [w for _, w in others])

out = []
out.append("//! The advance widths of DejaVu Serif, the widest of the fonts the SVG figures name")
out.append("//! ([`super::svg`]), in thousandths of an em, rounded up: an estimate of a text's width from")
out.append("//! them is not short in that font, nor in Times, which the figures name first and which is")
out.append("//! narrower. Written by")
out.append("//! `scripts/font-widths.py` from the font file; do not edit.")
out.append("")
out.append("/// Printable ASCII, from U+0020 (space) to U+007E.")
out.append("#[rustfmt::skip]")
out.append("pub(super) const ASCII: [u16; 95] = [")
for k in range(0, 95, 12):
    out.append("    " + ", ".join(str(w) for w in ascii_widths[k : k + 12]) + ",")
out.append("];")
out.append("")
out.append("/// The other characters of the program's sources that the font has, in code point order.")
out.append("#[rustfmt::skip]")
out.append("pub(super) const OTHERS: &[(char, u16)] = &[")
for c, w in others:
    out.append(f"    ('\\u{{{ord(c):04x}}}', {w}),")
out.append("];")
out.append("")
out.append("/// Any other character: the widest of the above.")
out.append(f"pub(super) const WIDEST: u16 = {widest};")
(root / "src" / "chart" / "font.rs").write_text("\n".join(out) + "\n")
print(f"{len(others)} characters beyond ASCII; widest {widest}", file=sys.stderr)
