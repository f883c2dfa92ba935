"""JSON text of reports and other results, one serializer for the core and the algorithms.

NaN and infinities become null (JSON has none), numpy scalars and arrays become numbers and lists, a CRS its
WKT, and objects with ``to_dict()`` their dict.

The text is laid out for a person and written fast: objects are indented down to :data:`LAYOUT_LEVELS`
levels and lists of objects or lists (a report's GCPs, a covariance's rows) get one item per line; what lies
deeper, and every list of plain values, is written compact on its line by the json module's C encoder (the
pure-Python encoder that an ``indent`` needs would cost milliseconds per report).
"""

import json
import math

import numpy as np

# Levels of objects laid out one key per line; deeper values are compact on their line.
LAYOUT_LEVELS = 2


def _builtin(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if hasattr(value, "to_wkt"):
        return value.to_wkt()
    if hasattr(value, "to_dict"):
        return value.to_dict()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _clean(value):
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _clean(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(item) for item in value]
    if isinstance(value, (np.generic, np.ndarray)) or hasattr(value, "to_wkt") or hasattr(value, "to_dict"):
        return _clean(_builtin(value))
    return value


_COMPACT = json.JSONEncoder(allow_nan=False, separators=(", ", ": "), default=_builtin)


def _compact_function():
    """``_COMPACT.encode`` of one value, through one C encoder made once (``encode`` makes one per call, which is
    most of its cost on a GCP row); the encode itself where the json module has no C encoder."""
    make = getattr(json.encoder, "c_make_encoder", None)
    if make is None:
        return _COMPACT.encode
    encoder = make(None, _builtin, json.encoder.encode_basestring_ascii, None, ": ", ", ", False, False, False)

    def encode(value):
        if isinstance(value, str):
            return json.encoder.encode_basestring_ascii(value)
        return "".join(encoder(value, 0))

    return encode


_encode = _compact_function()
# Keys' text, kept (a report's keys are a few dozen names).
_KEY_TEXT = {}


def _key_text(key):
    text = _KEY_TEXT.get(key)
    if text is None:
        if len(_KEY_TEXT) > 4096:
            _KEY_TEXT.clear()
        text = _KEY_TEXT[key] = _encode(str(key)) + ": "
    return text


# The types _layout may lay out over several lines (below LAYOUT_LEVELS); any other value is a leaf.
_LAID_OUT = (dict, list, np.ndarray)


def _layout(value, level, indent, parts):
    """Append the text of ``value`` at ``level`` to ``parts`` (see the module's docstring)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()  # laid out as the list it is
    if level < LAYOUT_LEVELS and isinstance(value, dict) and value:
        inner = "\n" + " " * (indent * (level + 1))
        separator = "," + inner
        deeper = level + 1 < LAYOUT_LEVELS
        append = parts.append
        append("{" + inner)
        for position, (key, item) in enumerate(value.items()):
            append(separator + _key_text(key) if position else _key_text(key))
            # What _layout would lay out goes down a level; the rest (every value at the last level) is a leaf.
            if deeper and isinstance(item, _LAID_OUT):
                _layout(item, level + 1, indent, parts)
            else:
                append(_leaf(item))
        append("\n" + " " * (indent * level) + "}")
    elif (level < LAYOUT_LEVELS and isinstance(value, list) and value
          and all(isinstance(item, (dict, list)) for item in value)):
        inner = "\n" + " " * (indent * (level + 1))
        parts.append("[" + inner + ("," + inner).join(map(_encode, value))
                     + "\n" + " " * (indent * level) + "]")
    else:
        parts.append(_leaf(value))


def _leaf(value):
    """Compact text of a value on its line: the common scalars directly, the rest by the C encoder."""
    kind = type(value)
    if kind is float:
        if not math.isfinite(value):
            raise ValueError("NaN or infinity")
        return float.__repr__(value)
    if kind is str:
        return json.encoder.encode_basestring_ascii(value)
    if value is None:
        return "null"
    if kind is bool:
        return "true" if value else "false"
    if kind is int:
        return int.__repr__(value)
    return _encode(value)


def to_json(data, indent=2):
    """JSON text of ``data`` (dicts, lists, numbers, strings, numpy values), NaN as null; ``indent=None``:
    all on one line."""
    try:
        return _text(data, indent)
    except ValueError:  # a NaN or an infinity somewhere: replaced by null, the slow way
        return _text(_clean(data), indent)


def _text(data, indent):
    if indent is None:
        return json.dumps(data, default=_builtin, allow_nan=False)
    parts = []
    _layout(data, 0, indent, parts)
    return "".join(parts)
