"""The shared library and its records, through ctypes (standard library only).

No struct layout is written here except the two of camboost/fields.h (the
field tables), and those are checked member by member against the library
at import: every other record is a buffer of the size the library gives
(cb_abi_sizeof) whose few members used here are read and written at the
offsets the library gives (cb_abi_member, camboost/abi.h).
"""

import ctypes
import glob
import math
import os

__all__ = ["lib", "Error", "Record", "check", "new_error", "table_find",
           "record_to_dict", "table_columns"]


# ---- finding the library -------------------------------------------------------

def _candidates():
    env = os.environ.get("CAMBOOST_LIB")
    if env:
        yield env
        return
    here = os.path.dirname(os.path.abspath(__file__))
    # installed: the install wrote where the library is (_install.py)
    try:
        from . import _install
        yield os.path.normpath(os.path.join(here, _install.LIBDIR, "libcamboost.so.0"))
    except ImportError:
        pass
    # installed elsewhere: PREFIX/lib/python3/dist-packages/camboost -> PREFIX/lib*/
    prefix = os.path.normpath(os.path.join(here, "..", "..", "..", ".."))
    for pattern in ("lib*/libcamboost.so.0", "lib*/*/libcamboost.so.0"):
        for path in sorted(glob.glob(os.path.join(prefix, pattern))):
            yield path
    # the source tree: python/camboost -> ./build*/
    root = os.path.normpath(os.path.join(here, "..", ".."))
    for path in [os.path.join(root, "build", "libcamboost.so.0")] + \
            sorted(glob.glob(os.path.join(root, "build*", "libcamboost.so.0"))):
        yield path
    yield "libcamboost.so.0"  # the dynamic loader's search path


def _load():
    tried = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("camboost: libcamboost.so.0 not found (set CAMBOOST_LIB); tried: "
                      + ", ".join(tried))


lib, LIB_PATH = _load()

_P = ctypes.c_void_p
_S = ctypes.c_char_p
_Z = ctypes.c_size_t
_D = ctypes.c_double
_I = ctypes.c_int

_PROTOTYPES = {
    "cb_library_init": (None, []),
    "cb_version": (_S, []),
    "cb_status_text": (_S, [_I]),
    "cb_abi_sizeof": (_Z, [_S]),
    "cb_abi_member": (_I, [_S, _S, ctypes.POINTER(_Z), ctypes.c_char_p, ctypes.POINTER(_Z), _P]),
    "cb_design_reference": (None, [_P]),
    "cb_design_load": (_I, [_S, _P, _P]),
    "cb_design_get": (_I, [_P, _S, ctypes.POINTER(_D), _P]),
    "cb_design_get_text": (_I, [_P, _S, _P, _Z, _P]),
    "cb_design_set_value": (_I, [_P, _S, _D, _P]),
    "cb_design_set_text": (_I, [_P, _S, _S, _P]),
    "cb_design_save": (_I, [_P, _S, _P]),
    "cb_design_validate": (_I, [_P, _P]),
    "cb_model_create": (_I, [_P, _D, ctypes.POINTER(_P), _P]),
    "cb_model_free": (None, [_P]),
    "cb_conditions_default": (None, [_P]),
    "cb_point_solve": (_I, [_P, _P, _P, _P, _P]),
    "cb_point_status_name": (_S, [_I]),
    "cb_region_name": (_S, [_I]),
    "cb_map_settings_default": (None, [_P]),
    "cb_map_run": (_I, [_P, _P, _P, _P]),
    "cb_map_free": (None, [_P]),
    "cb_ripple_settings_default": (None, [_P, _P]),
    "cb_ripple_run": (_I, [_P, _P, _P, _P]),
    "cb_ripple_free": (None, [_P]),
    "cb_simulate_settings_default": (None, [_P]),
    "cb_simulate_run": (_I, [_P, _P, _P, _P]),
    "cb_simulate_free": (None, [_P]),
    "cb_calc_count": (_Z, []),
    "cb_calc_at": (_P, [_Z]),
    "cb_calc_get": (_I, [_S, ctypes.POINTER(_P), _P]),
    "cb_calc_inputs_init": (None, [_P, _P]),
    "cb_calc_inputs_set": (_I, [_P, _S, _S, _P]),
    "cb_calc_inputs_set_real": (_I, [_P, _S, _D, _P]),
    "cb_calc_run": (_I, [_P, _P, _P, _P, _P]),
    "cb_field_table_find": (_P, [_S]),
    "cb_field_has_value": (_I, [_P, _P, _P]),
    "cb_field_value": (_D, [_P, _P, _P]),
    "cb_field_text": (_S, [_P, _P, _P]),
    "cb_data_path": (_I, [_S, _P, _Z, _P]),
    # the design studies (camboost/duty.h, sweep.h, optimize.h, calibrate.h,
    # compare.h, diff.h) and their writers (output.h)
    "cb_write_options_default": (None, [_P]),
    "cb_output_lock": (_I, [_S, _P, _P]),
    "cb_output_unlock": (None, [_P]),
    "cb_path_join": (_I, [_P, _Z, _S, _S, _P]),
    "cb_json_new": (_P, []),
    "cb_json_free": (None, [_P]),
    "cb_json_dumps": (_P, [_P]),
    "cb_duty_default": (None, [_P, _P]),
    "cb_duty_load": (_I, [_S, _P, _P]),
    "cb_duty_check": (_I, [_P, _P]),
    "cb_design_evaluate": (_I, [_P, _P, _D, _P, _P]),
    "cb_sweep_settings_default": (None, [_P]),
    "cb_sweep_load": (_I, [_S, _P, _P]),
    "cb_sweep_run": (_I, [_P, _P, _P]),
    "cb_sweep_free": (None, [_P]),
    "cb_sweep_evaluation": (_P, [_P, _Z]),
    "cb_sweep_best": (ctypes.c_long, [_P]),
    "cb_sweep_write": (_I, [_P, _S, _P, _P, _P]),
    "cb_sweep_summary_add": (_I, [_P, _P, _P]),
    "cb_optimize_settings_default": (None, [_P]),
    "cb_optimize_load": (_I, [_S, _P, _P]),
    "cb_optimize_run": (_I, [_P, _P, _P]),
    "cb_optimize_free": (None, [_P]),
    "cb_optimize_write": (_I, [_P, _S, _P, _P, _P]),
    "cb_optimize_json_add": (_I, [_P, _P, _S, _P]),
    "cb_calibrate_settings_default": (None, [_P]),
    "cb_calibrate_run": (_I, [_P, _P, _P, _P]),
    "cb_calibrate_free": (None, [_P]),
    "cb_calibrate_write": (_I, [_P, _S, _P, _P, _P]),
    "cb_compare_settings_default": (None, [_P]),
    "cb_compare_study": (_I, [_P, _P, _P, _P, _P]),
    "cb_compare_free": (None, [_P]),
    "cb_compare_write": (_I, [_P, _S, _P, _P, _P]),
    "cb_diff_settings_default": (None, [_P]),
    "cb_diff_run": (_I, [_P, _P, _P, _P, _P]),
    "cb_diff_free": (None, [_P]),
    "cb_diff_write": (_I, [_P, _S, _P, _P, _P]),
}

for _name, (_res, _args) in _PROTOTYPES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args

lib.cb_library_init()


def _text(b):
    return b.decode("utf-8", "replace") if b is not None else None


# ---- records: buffers the library sizes, members it places ------------------------

_KINDS = {"d": ctypes.c_double, "i": ctypes.c_int, "u": ctypes.c_uint,
          "l": ctypes.c_long, "z": ctypes.c_size_t, "p": ctypes.c_void_p}
_members = {}


def member(type_name, name):
    """(offset, kind, count) of a member, from the library (cached)."""
    key = (type_name, name)
    if key not in _members:
        off, cnt, kind = _Z(), _Z(), ctypes.create_string_buffer(1)
        if lib.cb_abi_member(type_name.encode(), name.encode(), ctypes.byref(off), kind,
                             ctypes.byref(cnt), None) != 0:
            raise ImportError("camboost: the library has no member %s.%s (a different "
                              "libcamboost version?)" % (type_name, name))
        _members[key] = (off.value, kind.raw.decode(), cnt.value)
    return _members[key]


def sizeof(type_name):
    n = lib.cb_abi_sizeof(type_name.encode())
    if n == 0:
        raise ImportError("camboost: the library does not know the struct %s" % type_name)
    return n


class Record:
    """A zeroed buffer holding one C struct of the library."""

    def __init__(self, type_name, size=None):
        self.type = type_name
        self.buf = ctypes.create_string_buffer(size if size is not None else sizeof(type_name))
        self.ptr = ctypes.cast(self.buf, ctypes.c_void_p)

    @property
    def addr(self):
        return self.ptr.value

    def _scalar(self, name, index=0):
        off, kind, cnt = member(self.type, name)
        if kind == "c":
            raise TypeError("%s.%s is text" % (self.type, name))
        if not 0 <= index < cnt:
            raise IndexError("%s.%s[%d]" % (self.type, name, index))
        ct = _KINDS[kind]
        return ct.from_address(self.addr + off + index * ctypes.sizeof(ct))

    def get(self, name, index=0):
        """A member's value; for a char array its text, and for an array of
        strings (abi.h) string `index`."""
        off, kind, cnt = member(self.type, name)
        if kind == "c":
            return _text(ctypes.string_at(self.addr + off + index * cnt, cnt).split(b"\0", 1)[0])
        if kind == "s":
            raise TypeError("%s.%s is a struct (use at)" % (self.type, name))
        return self._scalar(name, index).value

    def at(self, name):
        """The address of a member (an embedded struct, the first of an array)."""
        return self.addr + member(self.type, name)[0]

    def set_text(self, name, text):
        off, kind, cnt = member(self.type, name)
        if kind != "c":
            raise TypeError("%s.%s is not text" % (self.type, name))
        raw = text.encode()
        if len(raw) >= cnt:
            raise Error("%s: '%s' is longer than %d bytes" % (name, text, cnt - 1),
                        status=CB_ERR_INPUT, param=name)
        ctypes.memmove(self.addr + off, raw + b"\0", len(raw) + 1)

    def set(self, name, value):
        self._scalar(name).value = value

    def set_at(self, name, index, value):
        self._scalar(name, index).value = value

    def count(self, name):
        return member(self.type, name)[2]


class View(Record):
    """A struct of the library at an address it owns (an element of one of
    its arrays, a member of a record): read and written in place."""

    def __init__(self, type_name, addr):  # pylint: disable=super-init-not-called
        self.type = type_name
        self.buf = None
        self.ptr = ctypes.c_void_p(addr)


# ---- errors ------------------------------------------------------------------------

class Error(Exception):
    """A library error: the one-line message and, where a parameter is at
    fault, its name ("section.key" or a settings name), value and bounds in
    the unit the name carries (None where the library gave none)."""

    def __init__(self, message, status=-1, param=None, value=None, min=None, max=None):
        super().__init__(message)
        self.message = message
        self.status = status
        self.status_text = _text(lib.cb_status_text(status))
        self.param = param
        self.value = value
        self.min = min
        self.max = max


def new_error():
    return Record("cb_error")


CB_OK = 0
CB_ERR_INPUT = -1  # camboost/status.h


def check(status, err):
    """Raise Error from a cb_error record when status is not CB_OK."""
    if status == CB_OK:
        return
    has_value, has_range = err.get("has_value"), err.get("has_range")
    raise Error(err.get("message") or _text(lib.cb_status_text(status)),
                status=status,
                param=err.get("param") or None,
                value=err.get("value") if has_value else None,
                min=err.get("min") if has_range else None,
                max=err.get("max") if has_range else None)


# ---- field tables (camboost/fields.h), mirrored and checked ------------------------------

CB_FIELD_REAL, CB_FIELD_INT, CB_FIELD_TEXT, CB_FIELD_BOOL, CB_FIELD_ARRAY, CB_FIELD_OBJECT = range(6)
CB_FIELD_NO_JSON = 1 << 2
CB_FIELD_OMIT_EMPTY = 1 << 3


class Field(ctypes.Structure):
    _fields_ = [("name", _S), ("unit", _S), ("description", _S), ("type", ctypes.c_int),
                ("offset", _Z), ("scale", _D), ("shift", _D), ("format", _S),
                ("when", ctypes.c_uint), ("group", _S), ("json_key", _S),
                ("flags", ctypes.c_uint), ("get", _P), ("text", _P), ("sub", _P),
                ("count_offset", _Z)]


class FieldTable(ctypes.Structure):
    _fields_ = [("name", _S), ("description", _S), ("fields", _P), ("n", _Z),
                ("record_size", _Z), ("has_status", ctypes.c_int), ("status_offset", _Z),
                ("status_name", _P)]


def _check_mirror(cls, type_name):
    if ctypes.sizeof(cls) != sizeof(type_name):
        raise ImportError("camboost: %s is %d bytes in the library, %d here"
                          % (type_name, sizeof(type_name), ctypes.sizeof(cls)))
    for name, _ in cls._fields_:
        if getattr(cls, name).offset != member(type_name, name)[0]:
            raise ImportError("camboost: %s.%s is not where the library has it"
                              % (type_name, name))


_check_mirror(Field, "cb_field")
_check_mirror(FieldTable, "cb_field_table")

_tables = {}


def table_find(name):
    """The field table named `name` (address), or raise."""
    if name not in _tables:
        addr = lib.cb_field_table_find(name.encode())
        if not addr:
            raise Error("no field table '%s'" % name)
        _tables[name] = addr
    return _tables[name]


def table_at(addr):
    return FieldTable.from_address(addr)


def table_fields(taddr):
    t = table_at(taddr)
    size = ctypes.sizeof(Field)
    return [(t.fields + i * size, Field.from_address(t.fields + i * size)) for i in range(t.n)]


def _field_value(taddr, faddr, f, rec, cls=dict):
    if f.type == CB_FIELD_REAL:
        v = lib.cb_field_value(taddr, faddr, rec)
        return v if math.isfinite(v) else None
    if f.type in (CB_FIELD_INT, CB_FIELD_BOOL):
        if not lib.cb_field_has_value(taddr, faddr, rec):
            return None
        v = lib.cb_field_value(taddr, faddr, rec)
        return bool(v) if f.type == CB_FIELD_BOOL else int(v)
    if f.type == CB_FIELD_TEXT:
        if not lib.cb_field_has_value(taddr, faddr, rec):
            return None
        return _text(lib.cb_field_text(taddr, faddr, rec))
    if f.type == CB_FIELD_OBJECT:
        return record_to_dict(f.sub, rec + f.offset, cls)
    if f.type == CB_FIELD_ARRAY:
        items = ctypes.c_void_p.from_address(rec + f.offset).value
        count = ctypes.c_int.from_address(rec + f.count_offset).value
        step = table_at(f.sub).record_size
        return [record_to_dict(f.sub, items + k * step, cls) for k in range(count if items else 0)]
    return None


def record_to_dict(taddr, rec, cls=dict):
    """One record as the CLI's JSON has it: the same keys, groups as nested
    objects, None where JSON has null (values in output units)."""
    out = cls()
    for faddr, f in table_fields(taddr):
        if f.flags & CB_FIELD_NO_JSON:
            continue
        if (f.flags & CB_FIELD_OMIT_EMPTY) and f.type == CB_FIELD_TEXT and \
                not lib.cb_field_text(taddr, faddr, rec):
            continue
        target = out
        if f.group:
            g = _text(f.group)
            if g not in out:
                out[g] = cls()
            target = out[g]
        key = _text(f.json_key or f.name)
        target[key] = _field_value(taddr, faddr, f, rec, cls)
    return out


def records_to_dicts(taddr, records, n, cls=dict):
    """n records from address `records`, stepping by the table's record size."""
    step = table_at(taddr).record_size
    return [record_to_dict(taddr, records + k * step, cls) for k in range(n if records else 0)]


_libc = ctypes.CDLL(None)
_libc.free.argtypes = [_P]
_libc.free.restype = None


def json_of(add, *args):
    """The JSON a library builder (cb_X_json_add, cb_X_summary_add) makes,
    as Python values: the text the CLI's --json prints, parsed."""
    import json
    j = lib.cb_json_new()
    if not j:
        raise MemoryError("cb_json_new")
    try:
        err = new_error()
        check(add(j, *args, err.ptr), err)
        text = lib.cb_json_dumps(j)
        if not text:
            raise MemoryError("cb_json_dumps")
        try:
            return json.loads(ctypes.string_at(text).decode())
        finally:
            _libc.free(text)
    finally:
        lib.cb_json_free(j)


def table_columns(taddr, records, n):
    """Columns {name: [values]} of the scalar fields (CSV names) of n records
    from address `records` (stepping by the table's record size)."""
    t = table_at(taddr)
    cols = {}
    for faddr, f in table_fields(taddr):
        if f.type in (CB_FIELD_OBJECT, CB_FIELD_ARRAY):
            continue
        cols[_text(f.name)] = [_field_value(taddr, faddr, f, records + k * t.record_size)
                               for k in range(n)]
    return cols
