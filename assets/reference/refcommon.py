"""Shared writer for the reference tables in assets/reference/.

Every table is JSON: {"description", "generator", "mpmath_version", "dps", "cases": [...]}.
Inputs are the exact IEEE doubles the program receives, written with repr() (round-trip);
mpmath converts them exactly (mpf(float) is exact). Outputs are decimal strings with 30
significant digits, computed at `dps` decimal digits; "inf"/"-inf" for infinities.
The tables' own accuracy: every generator works at >= 50 digits and checks its results at a
higher precision (see each script), so a stored value is correct to all 30 written digits
unless the script says otherwise.
"""
import json
import os
import sys

import mpmath

HERE = os.path.dirname(os.path.abspath(__file__))
DIGITS = 30


def s(x):
    """An mpmath number (or float/int) as a 30-digit decimal string.

    An mpf is formatted from its own binary value: converting it with mpf(x) first would round
    it to the *global* precision (15 digits unless the caller raised it) and silently store a
    15-digit value.
    """
    if x == mpmath.inf:
        return "inf"
    if x == -mpmath.inf:
        return "-inf"
    if not isinstance(x, mpmath.mpf):
        with mpmath.workprec(113):
            x = mpmath.mpf(x)
    return mpmath.nstr(x, DIGITS)


def around(x, k=2):
    """x and its k nearest doubles on each side (inputs that straddle a branch switch)."""
    import math
    out = [x]
    lo = hi = x
    for _ in range(k):
        lo = math.nextafter(lo, -math.inf)
        hi = math.nextafter(hi, math.inf)
        out += [lo, hi]
    return out


def write_table(name, description, cases, dps):
    path = os.path.join(HERE, name + ".json")
    doc = {
        "description": description,
        "generator": "assets/reference/" + os.path.basename(sys.argv[0]),
        "mpmath_version": mpmath.__version__,
        "dps": dps,
        "cases": cases,
    }
    with open(path + ".tmp", "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print(f"wrote {path}: {len(cases)} cases")
