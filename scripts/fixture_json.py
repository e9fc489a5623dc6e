"""How every reference fixture of the workspace is written.

Each fixture script calls ``write_fixture(__file__, "name.json", data)``:
the file goes next to the script, with sorted keys, every float at full
precision (Python's shortest round-trip ``repr``, so the Rust reader gets
the same f64 bits) and a ``generated_by`` record naming the script and the
versions of Python and of the numerical packages it had loaded. NaN and
infinities are refused: JSON has no spelling for them that serde_json reads.

Scripts import it with the ``scripts/`` folder of the workspace on their
path (see ``scripts/regenerate-fixtures``, which runs them all).
"""
import json
import os
import platform
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# the packages whose versions can change a reference value
PACKAGES = ("numpy", "scipy", "mpmath", "control", "slycot")


def generated_by(script, settings=None):
    """The record of what made a fixture: the script (relative to the
    workspace root), Python's version, each of ``PACKAGES`` it loaded and
    the ``settings`` that decide its values (``{"mpmath_dps": 50}``)."""
    record = {
        "script": os.path.relpath(os.path.abspath(script), ROOT).replace(os.sep, "/"),
        "python": platform.python_version(),
    }
    for name in PACKAGES:
        module = sys.modules.get(name)
        if module is not None:
            record[name] = module.__version__
    if settings:
        record["settings"] = settings
    return record


def _plain(value):
    """numpy scalars and arrays as the Python values JSON writes."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON: convert it to float first")


def write_fixture(script, name, data, settings=None):
    """Writes ``data`` (a dict) as ``name`` (relative to the folder of
    ``script``, the caller's ``__file__``) with its ``generated_by`` record
    (see ``generated_by``); returns the path."""
    if not isinstance(data, dict) or "generated_by" in data:
        raise ValueError("a fixture is a JSON object without a generated_by key of its own")
    path = os.path.join(os.path.dirname(os.path.abspath(script)), name)
    out = dict(data, generated_by=generated_by(script, settings))
    with open(path, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True, allow_nan=False, default=_plain)
        f.write("\n")
    return path
