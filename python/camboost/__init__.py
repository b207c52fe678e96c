"""camboost from Python: the library's designs, studies and calculators.

    import camboost
    d = camboost.Design.reference()          # or camboost.Design.load("my.ini")
    d.set("cam.stroke_mm", 9)                # any key, in the unit its name carries
    p = d.point(p1_bar=200, q1_lpm=20)       # p.p2_bar, p.efficiency, p.losses_w.bearing
    m = d.map(p1=(50, 400, 15), q1=(2, 80, 15))
    print(m.best.efficiency, m.best.p1_bar)

The design studies, as the CLI's commands run them:

    s = camboost.sweep("examples/sweep.ini", threads=0, output_dir="out/sweep")
    s.rows, s.best, s.counts, s.sensitivity, s.column("efficiency")
    o = camboost.optimize("examples/optimize.ini")   # o.best_value, o.design, o.history
    e = d.evaluate()                         # over its default duty, a study file's, a list
    c = d.compare("bench.csv")               # table 1, points
    f = d.calibrate("bench.csv", ["friction.roller_bushing_scale"])  # f.estimates, f.design
    x = d.diff(camboost.Design.load("other.ini"))  # params, designs.a / .b

Every number comes from the library: the package parses the arguments,
calls the study and reads its records through the field tables; with
output_dir the library writes the command's files.

Results carry the names of the CLI's JSON output (`camboost point --json`),
taken from the library's field tables; values are in the units the names
carry. Library errors raise camboost.Error (message, param, value, min,
max). The shared library is found through CAMBOOST_LIB, else beside the
installed package (PREFIX/lib*/libcamboost.so.0), else in the source tree's
build directory. Standard library only; with numpy importable, columns
(MapResult.column, RippleResult.samples, SweepResult.column,
OptimizeResult.column) are numpy arrays.
"""

import ctypes
import math

from . import _native
from ._native import Error, Record, check, lib, new_error

try:  # optional
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the machine
    _np = None

__all__ = ["Design", "Result", "MapResult", "RippleResult", "SimulateResult", "Error", "calc",
           "calculators", "version", "data_path", "sweep", "optimize", "SweepResult",
           "OptimizeResult", "EvaluationResult", "CalibrateResult", "CompareResult",
           "DiffResult"]

# SI conversions at the edge, as camboost/units.h has them
_BAR = 1e5
_LPM = 1e-3 / 60.0
_DEG = math.pi / 180.0
_ZERO_C = 273.15
_LITRE = 1e-3
_MS = 1e-3

# cb_point_form (camboost/point.h): which pair is known
_FORMS = {("p1", "q1"): 0, ("p2", "q2"): 1, ("q1", "p2"): 2, ("p1", "q2"): 3}


def version():
    """The shared library's version (cb_version)."""
    return _native._text(lib.cb_version())


def data_path(relative):
    """Path of a shipped file, e.g. "designs/reference.ini" (cb_data_path)."""
    buf = ctypes.create_string_buffer(4096)
    err = new_error()
    check(lib.cb_data_path(relative.encode(), buf, len(buf), err.ptr), err)
    return buf.value.decode()


class Result(dict):
    """A result record: a dict with the CLI's JSON keys, also readable as
    attributes (r.p2_bar, r.losses_w.bearing)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self):
        return list(self.keys()) + list(dict.__dir__(self))


def _as_array(values):
    if _np is None:
        return values
    if values and all(v is None or isinstance(v, (int, float)) for v in values):
        return _np.array([_np.nan if v is None else v for v in values], dtype=float)
    return _np.array(values, dtype=object)


def _conditions(rec, prefix, p1_bar=None, q1_lpm=None, p2_bar=None, q2_lpm=None,
                p3_bar=20.0, temp_c=50.0, reverse=False, lossless=False, form=True):
    """Fill a cb_conditions (at member prefix) from engineering units."""
    given = {"p1": p1_bar, "q1": q1_lpm, "p2": p2_bar, "q2": q2_lpm}
    known = [k for k in ("p1", "q1", "p2", "q2") if given[k] is not None]
    if form:
        key = tuple(sorted(known, key=lambda k: ("p1", "q1", "p2", "q2").index(k)))
        if key not in _FORMS:
            raise Error("point: give exactly one pressure and one flow (p1_bar and q1_lpm, "
                        "p2_bar and q2_lpm, q1_lpm and p2_bar, or q2_lpm and p1_bar); got "
                        + (", ".join(k + ("_bar" if k[0] == "p" else "_lpm") for k in known)
                           or "none"), status=_native.CB_ERR_INPUT)
        rec.set(prefix + "form", _FORMS[key])
    for k in known:
        rec.set(prefix + k, float(given[k]) * (_BAR if k[0] == "p" else _LPM))
    rec.set(prefix + "p3", float(p3_bar) * _BAR)
    rec.set(prefix + "temp", float(temp_c) + _ZERO_C)
    rec.set(prefix + "reverse", 1 if reverse else 0)
    if lossless:
        rec.set(prefix + "losses", 0)


class _Model:
    def __init__(self, design, step_deg):
        self.ptr = ctypes.c_void_p()
        err = new_error()
        check(lib.cb_model_create(design.addr, float(step_deg) * _DEG,
                                  ctypes.byref(self.ptr), err.ptr), err)

    def __del__(self):
        if getattr(self, "ptr", None) and self.ptr.value and lib is not None:
            lib.cb_model_free(self.ptr)
            self.ptr = ctypes.c_void_p()


class Design:
    """One booster design (cb_design): the reference, a file, any key by its
    "section.key" name in its engineering unit."""

    def __init__(self, _record=None):
        self._rec = _record if _record is not None else Record("cb_design")
        self._models = {}

    @classmethod
    def reference(cls):
        """The built-in reference design (designs/reference.ini)."""
        d = cls()
        lib.cb_design_reference(d._rec.ptr)
        return d

    @classmethod
    def load(cls, path):
        """A design file: the reference overridden by the file, validated."""
        d = cls()
        err = new_error()
        check(lib.cb_design_load(str(path).encode(), d._rec.ptr, err.ptr), err)
        return d

    @property
    def name(self):
        return self._rec.get("name")

    @property
    def addr(self):
        return self._rec.ptr

    def copy(self):
        d = Design()
        ctypes.memmove(d._rec.buf, self._rec.buf, len(self._rec.buf))
        return d

    def get(self, name):
        """A key's value: a float for a number, a str for a word, path or name."""
        err = new_error()
        v = ctypes.c_double()
        st = lib.cb_design_get(self._rec.ptr, name.encode(), ctypes.byref(v), err.ptr)
        if st == 0:
            return v.value
        if st != _native.CB_ERR_INPUT:  # else a text parameter (or a word)
            check(st, err)
        buf = ctypes.create_string_buffer(4096)
        err = new_error()
        check(lib.cb_design_get_text(self._rec.ptr, name.encode(), buf, len(buf), err.ptr), err)
        return buf.value.decode()

    def set(self, name, value):
        """Set a key from a number (in the key's unit) or a text as a design
        file holds it; its own range is checked (Error with param, value,
        min, max), the whole design when a study builds its model."""
        err = new_error()
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            st = lib.cb_design_set_text(self._rec.ptr, name.encode(), str(value).encode(),
                                        err.ptr)
        else:
            st = lib.cb_design_set_value(self._rec.ptr, name.encode(), float(value), err.ptr)
        check(st, err)
        self._models.clear()
        return self

    def validate(self):
        err = new_error()
        check(lib.cb_design_validate(self._rec.ptr, err.ptr), err)

    def save(self, path):
        """Write the design as a commented INI file (atomically)."""
        err = new_error()
        check(lib.cb_design_save(self._rec.ptr, str(path).encode(), err.ptr), err)

    def model(self, step_deg=1.0):
        key = float(step_deg)
        if key not in self._models:
            self._models[key] = _Model(self._rec, key)
        return self._models[key]

    # ---- studies ---------------------------------------------------------------

    def point(self, p1_bar=None, q1_lpm=None, p2_bar=None, q2_lpm=None, p3_bar=20.0,
              temp_c=50.0, reverse=False, lossless=False, step_deg=1.0):
        """One operating point (cb_point_solve): one pressure and one flow
        known, as `camboost point`. A Result with the keys of point --json."""
        m = self.model(step_deg)
        c = Record("cb_conditions")
        lib.cb_conditions_default(c.ptr)
        _conditions(c, "", p1_bar, q1_lpm, p2_bar, q2_lpm, p3_bar, temp_c, reverse, lossless)
        p = Record("cb_point")
        err = new_error()
        check(lib.cb_point_solve(m.ptr, c.ptr, p.ptr, None, err.ptr), err)
        return _native.record_to_dict(_native.table_find("point"), p.addr, Result)

    def map(self, p1=(50.0, 400.0, 41), q1=(2.0, 80.0, 41), p3_bar=20.0, temp_c=50.0,
            reverse=False, lossless=False, threads=0, step_deg=1.0):
        """The (p1, Q1) map (cb_map_run): p1 = (from_bar, to_bar, n),
        q1 = (from_lpm, to_lpm, n), ends included."""
        m = self.model(step_deg)
        s = Record("cb_map_settings")
        lib.cb_map_settings_default(s.ptr)
        _conditions(s, "base.", p3_bar=p3_bar, temp_c=temp_c, reverse=reverse,
                    lossless=lossless, form=False)
        for axis, grid, scale in (("p1", p1, _BAR), ("q1", q1, _LPM)):
            lo, hi, n = grid
            s.set(axis + ".from", float(lo) * scale)
            s.set(axis + ".to", float(hi) * scale)
            s.set(axis + ".n", int(n))
        s.set("threads", int(threads))
        out = Record("cb_map")
        err = new_error()
        check(lib.cb_map_run(m.ptr, s.ptr, out.ptr, err.ptr), err)
        try:
            return MapResult(self.name, out, p3_bar, temp_c)
        finally:
            lib.cb_map_free(out.ptr)

    def ripple(self, p1_bar=200.0, q1_lpm=20.0, p3_bar=20.0, temp_c=50.0, lossless=False,
               orders=0, line_volume_l=0.5, window_ms=0.0, step_deg=1.0):
        """The flow-stability study (cb_ripple_run): the booster beside the
        design's [intensifier]; window_ms 0: three intensifier cycles,
        orders 0: 4 N_P N_L."""
        m = self.model(step_deg)
        s = Record("cb_ripple_settings")
        lib.cb_ripple_settings_default(s.ptr, self._rec.ptr)
        _conditions(s, "point.", p1_bar, q1_lpm, p3_bar=p3_bar, temp_c=temp_c,
                    lossless=lossless)
        s.set("orders", int(orders))
        s.set("line_volume", float(line_volume_l) * _LITRE)
        s.set("window", float(window_ms) * _MS)
        out = Record("cb_ripple_result")
        err = new_error()
        check(lib.cb_ripple_run(m.ptr, s.ptr, out.ptr, err.ptr), err)
        try:
            return RippleResult(out)
        finally:
            lib.cb_ripple_free(out.ptr)

    def simulate(self, q1_lpm=20.0, p2_bar=None, p1_bar=None, p3_bar=20.0, temp_c=50.0,
                 line_volume_l=0.5, load="orifice", revolutions=40, lossless=False,
                 step_deg=1.0):
        """The chamber-resolved time-domain model to its periodic steady state
        (cb_simulate_run), as `camboost simulate`: q1_lpm with p2_bar (the
        test bench, the default with p2 550 bar) or with p1_bar; load
        "orifice" or "pressure"; line_volume_l the P2 line."""
        m = self.model(step_deg)
        s = Record("cb_simulate_settings")
        lib.cb_simulate_settings_default(s.ptr)
        if p1_bar is not None and p2_bar is not None:
            raise Error("simulate: give p2_bar (with q1_lpm) or p1_bar, not both",
                        status=_native.CB_ERR_INPUT)
        if p1_bar is not None:
            s.set("form", 1)  # CB_SIMULATE_P1_Q1
            s.set("p1", float(p1_bar) * _BAR)
        else:
            s.set("form", 0)  # CB_SIMULATE_Q1_P2
            if p2_bar is not None:
                s.set("p2", float(p2_bar) * _BAR)
        s.set("q1", float(q1_lpm) * _LPM)
        s.set("p3", float(p3_bar) * _BAR)
        s.set("temp", float(temp_c) + _ZERO_C)
        if lossless:
            s.set("losses", 0)
        loads = {"orifice": 0, "pressure": 1}  # cb_simulate_load
        if load not in loads:
            raise Error("simulate: load '%s' is not orifice or pressure" % load,
                        status=_native.CB_ERR_INPUT, param="simulate.load")
        s.set("load", loads[load])
        s.set_at("line_volume", 1, float(line_volume_l) * _LITRE)  # [P1, P2, P3]
        s.set("revolutions", int(revolutions))
        out = Record("cb_simulate_result")
        err = new_error()
        check(lib.cb_simulate_run(m.ptr, s.ptr, out.ptr, err.ptr), err)
        try:
            return SimulateResult(out)
        finally:
            lib.cb_simulate_free(out.ptr)


class MapResult:
    """A solved map. rows: one Result per grid point (map.csv's columns,
    p1 varying fastest); best: the most efficient valid point (map --json's
    "best", None when none is valid); counts: points per solver status
    (map --json's "counts"); regions: points per operating region;
    p1_bar, q1_lpm: the grid values; column(name): a value over the grid,
    [i_q1][i_p1] (a numpy array with numpy)."""

    def __init__(self, design_name, rec, p3_bar, temp_c):
        self.design = design_name
        self.n_p1 = rec.get("n_p1")
        self.n_q1 = rec.get("n_q1")
        self.p3_bar = float(p3_bar)
        self.temp_c = float(temp_c)
        n = self.n_p1 * self.n_q1
        p1 = rec.get("p1")
        q1 = rec.get("q1")
        dbl = ctypes.sizeof(ctypes.c_double)
        self.p1_bar = [ctypes.c_double.from_address(p1 + dbl * i).value / _BAR
                       for i in range(self.n_p1)]
        self.q1_lpm = [ctypes.c_double.from_address(q1 + dbl * i).value / _LPM
                       for i in range(self.n_q1)]
        points = rec.get("points")
        mt = _native.table_find("map")
        step = _native.table_at(mt).record_size
        self.rows = [_native.record_to_dict(mt, points + k * step, Result) for k in range(n)]
        self._columns = _native.table_columns(mt, points, n)
        self.counts = Result((_native._text(lib.cb_point_status_name(i)),
                              rec.get("status_count", i))
                             for i in range(rec.count("status_count")))
        self.regions = Result((_native._text(lib.cb_region_name(i)), rec.get("count", i))
                              for i in range(rec.count("count")))
        best = rec.get("best")
        self.best_index = best if best >= 0 else None
        self.best = (_native.record_to_dict(_native.table_find("map_best"),
                                            points + best * step, Result)
                     if best >= 0 else None)

    def column(self, name):
        """Field `name` (a map.csv column) over the grid, [i_q1][i_p1]."""
        if name not in self._columns:
            raise KeyError("map has no column '%s' (known: %s)"
                           % (name, ", ".join(self._columns)))
        v = self._columns[name]
        rows = [v[i * self.n_p1:(i + 1) * self.n_p1] for i in range(self.n_q1)]
        if _np is not None:
            a = _as_array(v)
            return a.reshape(self.n_q1, self.n_p1)
        return rows

    @property
    def columns(self):
        return list(self._columns)


class RippleResult(Result):
    """The ripple study: a Result with the keys of ripple --json, and
    `samples`, the time series of ripple.csv as columns (numpy arrays with
    numpy)."""

    def __init__(self, rec):
        super().__init__(_native.record_to_dict(_native.table_find("ripple"), rec.addr, Result))
        cols = _native.table_columns(_native.table_find("ripple_sample"), rec.get("samples"),
                                     rec.get("n_samples"))
        self.samples = Result((k, _as_array(v)) for k, v in cols.items())


class SimulateResult(Result):
    """The time-domain model: a Result with the keys of simulate --json, and
    `series`, the recorded revolution (numpy arrays with numpy): time_ms,
    angle_deg, p_line1_bar .. p_line3_bar, q_port1_lpm .. q_port3_lpm (the
    port flows: into P1, out of P2, out of P3), q_source1_lpm, q_load_lpm,
    speed_rpm, torque_nm."""

    _SERIES = (("time", "time_ms", _MS, 0.0), ("angle", "angle_deg", _DEG, 0.0),
               ("p_line1", "p_line1_bar", _BAR, 0.0), ("p_line2", "p_line2_bar", _BAR, 0.0),
               ("p_line3", "p_line3_bar", _BAR, 0.0), ("q_port1", "q_port1_lpm", _LPM, 0.0),
               ("q_port2", "q_port2_lpm", _LPM, 0.0), ("q_port3", "q_port3_lpm", _LPM, 0.0),
               ("q_source1", "q_source1_lpm", _LPM, 0.0), ("q_load", "q_load_lpm", _LPM, 0.0),
               ("speed", "speed_rpm", 2.0 * math.pi / 60.0, 0.0), ("torque", "torque_nm", 1.0, 0.0))

    def __init__(self, rec):
        super().__init__(_native.record_to_dict(_native.table_find("simulate"), rec.addr, Result))
        n = rec.get("samples")
        dbl = ctypes.sizeof(ctypes.c_double)
        self.series = Result()
        for member, name, scale, shift in self._SERIES:
            base = rec.get(member)
            values = [ctypes.c_double.from_address(base + dbl * i).value / scale + shift
                      for i in range(n)] if base else []
            self.series[name] = _as_array(values)


# ---- calculators ------------------------------------------------------------------

def calculators():
    """The calculators' names, in the registry's order."""
    names = []
    for i in range(lib.cb_calc_count()):
        c = lib.cb_calc_at(i)
        off = _native.member("cb_calc", "name")[0]
        names.append(ctypes.string_at(ctypes.c_void_p.from_address(c + off).value).decode())
    return names


def calc(name, design=None, **inputs):
    """Run a calculator (camboost calc NAME): inputs by name ("temp_c") or
    short name ("temp"), numbers in the input's unit or text; design gives
    the oil and the design defaults (None: the reference). A Result with
    the keys of calc --json."""
    err = new_error()
    c = ctypes.c_void_p()
    check(lib.cb_calc_get(name.encode(), ctypes.byref(c), err.ptr), err)
    ins = Record("cb_calc_inputs")
    lib.cb_calc_inputs_init(ins.ptr, c)
    for key, value in inputs.items():
        err = new_error()
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            st = lib.cb_calc_inputs_set(ins.ptr, key.encode(), str(value).encode(), err.ptr)
        else:
            st = lib.cb_calc_inputs_set_real(ins.ptr, key.encode(), float(value), err.ptr)
        check(st, err)
    table = ctypes.c_void_p.from_address(c.value + _native.member("cb_calc", "result")[0]).value
    res = Record("cb_calc_result", max(_native.table_at(table).record_size,
                                       _native.sizeof("cb_calc_result")))
    err = new_error()
    check(lib.cb_calc_run(c, ins.ptr, design.addr if design is not None else None, res.ptr,
                          err.ptr), err)
    return _native.record_to_dict(table, res.addr, Result)


# ---- the design studies: duty evaluation, sweep, optimize, calibrate, compare, diff ------

def _records(table, addr, n):
    return _native.records_to_dicts(_native.table_find(table), addr, n, Result)


def _flat(taddr, rec):
    """One record's scalar fields under their CSV names (a sweep.csv or
    history.csv row), in the table's order."""
    row = Result()
    for faddr, f in _native.table_fields(taddr):
        if f.type in (_native.CB_FIELD_OBJECT, _native.CB_FIELD_ARRAY):
            continue
        row[_native._text(f.name)] = _native._field_value(taddr, faddr, f, rec)
    return row


def _columns(rows, name, known):
    if name not in known:
        raise KeyError("no column '%s' (known: %s)" % (name, ", ".join(known)))
    return _as_array([r[name] for r in rows])


def _design_at(addr):
    d = Design()
    ctypes.memmove(d._rec.buf, addr, len(d._rec.buf))
    return d


def _to_result(v):
    if isinstance(v, dict):
        return Result((k, _to_result(x)) for k, x in v.items())
    if isinstance(v, list):
        return [_to_result(x) for x in v]
    return v


def _read_csv(path):
    """Rows of a CSV file the library wrote: numbers as floats, empty as None."""
    import csv

    def num(v):
        if v == "":
            return None
        try:
            return int(v)
        except ValueError:
            pass
        try:
            return float(v)
        except ValueError:
            return v

    with open(path, newline="") as f:
        return [Result((k, num(v)) for k, v in row.items()) for row in csv.DictReader(f)]


class _Output:
    """An output directory for one run: locked (cb_output_lock, as the CLI
    locks it), the writer options and the report of what was written."""

    def __init__(self, directory, plots=True, hdf5=False):
        self.dir = str(directory)
        if not self.dir:
            raise Error("output_dir: an empty directory name", status=_native.CB_ERR_INPUT,
                        param="output_dir")
        self.lock = Record("cb_dir_lock")
        self.lock.set("slot", -1)
        err = new_error()
        check(lib.cb_output_lock(self.dir.encode(), self.lock.ptr, err.ptr), err)
        self.options = Record("cb_write_options")
        lib.cb_write_options_default(self.options.ptr)
        self.options.set("plots", 1 if plots else 0)
        self.options.set("hdf5", 1 if hdf5 else 0)
        self.report = Record("cb_write_report")

    def path(self, name):
        buf = ctypes.create_string_buffer(4200)
        err = new_error()
        check(lib.cb_path_join(buf, len(buf), self.dir.encode(), name.encode(), err.ptr), err)
        return buf.value.decode()

    def write(self, writer, rec):
        """writer(record, dir, options, report, err): the files written, as
        the CLI's --json lists them (DIR/NAME)."""
        err = new_error()
        check(writer(rec.ptr, self.dir.encode(), self.options.ptr, self.report.ptr, err.ptr), err)
        return self.files()

    def files(self):
        return ["%s/%s" % (self.dir, self.report.get("files", k))
                for k in range(self.report.get("nfiles"))]

    @property
    def warning(self):
        return self.report.get("warning") or None

    def close(self):
        lib.cb_output_unlock(self.lock.ptr)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _maybe_output(output_dir, plots=True, hdf5=False):
    if output_dir is None:
        import contextlib
        return contextlib.nullcontext(None)
    return _Output(output_dir, plots, hdf5)


def _duty(design, duty):
    """A cb_duty: None the design's default duty (cb_duty_default), a path
    a study file's [duty] / [duty-NAME] sections (cb_duty_load), or a list
    of points, each a dict with p1_bar, q1_lpm and optionally p3_bar
    (20), temp_c (50), weight (1), name."""
    rec = Record("cb_duty")
    if duty is None:
        lib.cb_duty_default(rec.ptr, design.addr)
        return rec
    if isinstance(duty, (str, bytes)) or hasattr(duty, "__fspath__"):
        err = new_error()
        check(lib.cb_duty_load(str(duty).encode(), rec.ptr, err.ptr), err)
        return rec
    points = list(duty)
    if len(points) > rec.count("point"):
        raise Error("duty: %d points, at most %d" % (len(points), rec.count("point")),
                    status=_native.CB_ERR_INPUT, param="duty")
    size = _native.sizeof("cb_duty_point")
    for k, pt in enumerate(points):
        unknown = set(pt) - {"name", "p1_bar", "q1_lpm", "p3_bar", "temp_c", "weight"}
        if unknown:
            raise Error("duty point %d: unknown key %s (p1_bar, q1_lpm, p3_bar, temp_c, weight, "
                        "name)" % (k + 1, ", ".join(sorted(unknown))),
                        status=_native.CB_ERR_INPUT, param="duty." + sorted(unknown)[0])
        for key in ("p1_bar", "q1_lpm"):
            if key not in pt:
                raise Error("duty point %d: %s is required" % (k + 1, key),
                            status=_native.CB_ERR_INPUT, param="duty." + key)
        v = _native.View("cb_duty_point", rec.at("point") + k * size)
        v.set_text("name", str(pt.get("name", k + 1)))
        v.set("p1", float(pt["p1_bar"]) * _BAR)
        v.set("q1", float(pt["q1_lpm"]) * _LPM)
        v.set("p3", float(pt.get("p3_bar", 20.0)) * _BAR)
        v.set("temp", float(pt.get("temp_c", 50.0)) + _ZERO_C)
        v.set("weight", float(pt.get("weight", 1.0)))
    rec.set("n", len(points))
    err = new_error()
    check(lib.cb_duty_check(rec.ptr, err.ptr), err)
    return rec


class EvaluationResult(Result):
    """A design over its duty (cb_design_evaluate): a Result with the keys
    of the "evaluation" table (a sweep row's metrics, an optimiser
    candidate's), and `duty` (the duty points, "duty_point" table) and
    `points` (the solved duty points, each a Result as Design.point gives)."""


def _evaluate(design, duty=None, step_deg=1.0):
    """The design over a duty cycle (cb_design_evaluate): duty None the
    design's default duty (its rated point and two part loads), a path
    the [duty] / [duty-NAME] sections of a study file, or a list of
    dicts (p1_bar, q1_lpm; p3_bar, temp_c, weight, name optional). An
    EvaluationResult: the "evaluation" table's keys (the metrics of a
    sweep row), with duty and the solved points."""
    d = _duty(design, duty)
    e = Record("cb_evaluation")
    err = new_error()
    check(lib.cb_design_evaluate(design.addr, d.ptr, float(step_deg) * _DEG, e.ptr, err.ptr), err)
    res = EvaluationResult(_native.record_to_dict(_native.table_find("evaluation"), e.addr, Result))
    res.duty = _records("duty_point", d.at("point"), d.get("n"))
    res.points = [_native.record_to_dict(_native.table_find("point"),
                                         e.at("point") + k * _native.sizeof("cb_point"), Result)
                  for k in range(e.get("points"))]
    return res


class SweepResult:
    """A sweep (cb_sweep_run), as `camboost sweep`. rows: one Result per
    design in index order with sweep.csv's columns (index, the varied keys
    in their units, the "evaluation" fields); keys: the varied keys;
    best_index, best: the best design by duty-weighted efficiency
    (cb_sweep_best; None when no design is ok); counts: designs,
    feasible, ok, no_solution, infeasible, resumed, ranks; sensitivity:
    the first-order indices ("sweep_sensitivity" rows); summary: sweep
    --json's object (without "files"); with output_dir: files (the CLI's
    files: sweep.csv, effects.csv, sensitivity.csv, pictures), effects
    (effects.csv's rows) and plots_note. column(name): a sweep.csv column
    over the designs (numpy with numpy)."""

    def __init__(self, r):
        self.summary = _to_result(_native.json_of(lib.cb_sweep_summary_add, r.ptr))
        n, nk = r.get("n"), r.get("nkeys")
        self.keys = [r.get("key", k) for k in range(nk)]
        values = r.get("values")
        dbl = ctypes.sizeof(ctypes.c_double)
        et = _native.table_find("evaluation")
        self.rows = []
        for i in range(n):
            row = Result(index=i)
            for k, key in enumerate(self.keys):
                row[key] = ctypes.c_double.from_address(values + dbl * (i * nk + k)).value
            row.update(_flat(et, lib.cb_sweep_evaluation(r.ptr, i)))
            self.rows.append(row)
        best = lib.cb_sweep_best(r.ptr)
        self.best_index = best if best >= 0 else None
        self.best = self.rows[best] if best >= 0 else None
        self.counts = Result((k, self.summary[k]) for k in
                             ("designs", "feasible", "ok", "no_solution", "infeasible", "resumed",
                              "ranks"))
        self.sensitivity = self.summary.get("sensitivity", [])
        self.files = []
        self.effects = None
        self.plots_note = None

    @property
    def columns(self):
        return list(self.rows[0]) if self.rows else ["index"] + self.keys

    def column(self, name):
        """Column `name` of sweep.csv over the designs."""
        return _columns(self.rows, name, self.columns)

    def __len__(self):
        return len(self.rows)


def sweep(study_path, threads=0, output_dir=None, resume=False, plots=True, hdf5=False):
    """A design of experiments over design keys, each design evaluated over
    its duty (cb_sweep_load + cb_sweep_run), as `camboost sweep -c FILE`:
    threads 0 one per core (the rows do not depend on it); with output_dir
    the CLI's files there (cb_sweep_write) and a resumable journal
    DIR/sweep.journal while running; resume=True goes on from it."""
    s = Record("cb_sweep_settings")
    lib.cb_sweep_settings_default(s.ptr)
    err = new_error()
    check(lib.cb_sweep_load(str(study_path).encode(), s.ptr, err.ptr), err)
    s.set("threads", int(threads))
    if resume and output_dir is None:
        raise Error("sweep: resume needs output_dir, the directory of the journal "
                    "(sweep.journal)", status=_native.CB_ERR_INPUT, param="output_dir")
    s.set("resume", 1 if resume else 0)
    with _maybe_output(output_dir, plots, hdf5) as out:
        if out is not None:
            s.set_text("journal", out.path("sweep.journal"))
        r = Record("cb_sweep_result")
        err = new_error()
        check(lib.cb_sweep_run(s.ptr, r.ptr, err.ptr), err)
        try:
            res = SweepResult(r)
            if out is not None:
                res.files = out.write(lib.cb_sweep_write, r)
                res.plots_note = out.warning
                res.effects = _read_csv(out.path("effects.csv"))
        finally:
            lib.cb_sweep_free(r.ptr)
    return res


class OptimizeResult(Result):
    """An optimisation (cb_optimize_run), as `camboost optimize`: a Result
    with the keys of optimize --json (objective, reference_value,
    best_value, best_design: the INI path when written, duty_points,
    constraints, evaluations, free, reference, best, pareto, ...), and
    design (the best design as a Design, None when none is feasible),
    history (one Result per evaluation: history.csv's columns) and files
    (with output_dir). column(name): a history.csv column."""

    def column(self, name):
        return _columns(self.history, name, list(self.history[0]) if self.history else [])


def _optimize_result(r, best_path):
    res = OptimizeResult(_native.record_to_dict(_native.table_find("optimize_summary"), r.addr,
                                                Result))
    res["best_design"] = best_path if r.get("found") else None
    res["duty_points"] = _records("duty_point", r.at("settings.duty.point"),
                                  r.get("settings.duty.n"))
    res["constraints"] = _records("optimize_constraint", r.at("constraints"),
                                  r.get("nconstraints"))
    # the free keys' table is made by the library's JSON writer (reference
    # and best values read from the designs): taken from it
    res["free"] = _to_result(_native.json_of(lib.cb_optimize_json_add, r.ptr, None)["free"])
    et = _native.table_find("evaluation")
    res["reference"] = _native.record_to_dict(et, r.at("reference"), Result)
    if r.get("found"):
        res["best"] = _native.record_to_dict(et, r.at("best_eval"), Result)
    if r.get("npareto") > 0:
        res["pareto"] = _records("optimize_pareto", r.at("pareto"), r.get("npareto"))
    res.design = _design_at(r.at("best")) if r.get("found") else None
    # history.csv: the choice then the free keys' values after `combo`
    rsize = _native.sizeof("cb_param_range")
    names = [_native.View("cb_param_range", r.at("settings.choice") + q * rsize).get("name")
             for q in range(r.get("settings.nchoices"))]
    names += [_native.View("cb_param_range", r.at("settings.free") + q * rsize).get("name")
              for q in range(r.get("settings.nfree"))]
    nch = r.get("settings.nchoices")
    ht = _native.table_find("optimize_history")
    esize = _native.table_at(ht).record_size
    res.history = []
    for i in range(r.get("nhistory")):
        addr = r.get("history") + i * esize
        ev = _native.View("cb_optimize_eval", addr)
        row = Result()
        for key, value in _flat(ht, addr).items():
            row[key] = value
            if key == "combo":
                for q, name in enumerate(names):
                    row[name] = ev.get("choice", q) if q < nch else ev.get("x", q - nch)
        res.history.append(row)
    res.files = []
    return res


def optimize(study_path, output_dir=None, threads=0, plots=True, p1=None, q1=None):
    """Optimise a design over its duty (cb_optimize_load + cb_optimize_run)
    as `camboost optimize -c FILE`; with output_dir the CLI's files there
    (best.ini, history.csv, ..., compare/ with the side-by-side maps on the
    grid p1 = (from_bar, to_bar, n), q1 = (from_lpm, to_lpm, n), default
    the map's, on `threads` threads). A run without a feasible design is a
    result (found False, message says why), not an Error."""
    s = Record("cb_optimize_settings")
    s.set("threads", int(threads))
    for axis, grid, scale in (("map_p1", p1, _BAR), ("map_q1", q1, _LPM)):
        if grid is not None:
            lo, hi, n = grid
            s.set(axis + ".from", float(lo) * scale)
            s.set(axis + ".to", float(hi) * scale)
            s.set(axis + ".n", int(n))
    err = new_error()
    check(lib.cb_optimize_load(str(study_path).encode(), s.ptr, err.ptr), err)
    with _maybe_output(output_dir, plots) as out:
        r = Record("cb_optimize_result")
        err = new_error()
        check(lib.cb_optimize_run(s.ptr, r.ptr, err.ptr), err)
        try:
            files = out.write(lib.cb_optimize_write, r) if out is not None else []
            res = _optimize_result(r, out.path("best.ini") if out is not None else None)
            res.files = files
        finally:
            lib.cb_optimize_free(r.ptr)
    return res


class CalibrateResult(Result):
    """A calibration (cb_calibrate_run), as `camboost calibrate`: a Result
    with the keys of calibrate --json (fitted {"SECTION.KEY": {value,
    std_error, initial, unit, min, max, at_bound}}, status, cost_before,
    cost_after, table1, correlation, loo, ...; calibrated_design when
    written), and estimates {"SECTION.KEY": (value, std_error)}, design
    (the calibrated Design) and files (with output_dir)."""


_LOO = {"refit": 0, "linear": 1, "none": 2}  # cb_calibrate_loo_mode


def _calibrate(design, measured_csv, fit, output_dir=None, loo="refit", max_iterations=50,
               step_deg=1.0, threads=0, skip_bad=False, plots=True):
    """Fit design keys to bench data (cb_calibrate_run), as `camboost
    calibrate --measured FILE --fit KEYS`: fit a list of "SECTION.KEY"
    names (or one comma-separated text); loo "refit", "linear" or
    "none"; with output_dir the CLI's files there. A CalibrateResult
    (fitted, estimates, statistics, the calibrated design)."""
    if loo not in _LOO:
        raise Error("calibrate: loo '%s' is not refit, linear or none" % loo,
                    status=_native.CB_ERR_INPUT, param="calibrate.loo")
    s = Record("cb_calibrate_settings")
    lib.cb_calibrate_settings_default(s.ptr)
    fit_text = fit if isinstance(fit, str) else ",".join(fit)
    measured = ctypes.create_string_buffer(str(measured_csv).encode())
    fits = ctypes.create_string_buffer(fit_text.encode())
    s.set("measured", ctypes.addressof(measured))
    s.set("fit", ctypes.addressof(fits))
    s.set("loo", _LOO[loo])
    s.set("max_iterations", int(max_iterations))
    s.set("step", float(step_deg) * _DEG)
    s.set("threads", int(threads))
    s.set("skip_bad", 1 if skip_bad else 0)
    r = Record("cb_calibrate")
    err = new_error()
    check(lib.cb_calibrate_run(design.addr, s.ptr, r.ptr, err.ptr), err)
    try:
        pt = _native.table_find("calibrate_param")
        psize = _native.table_at(pt).record_size
        fitted = Result()
        for i in range(r.get("nparams")):
            addr = r.get("params") + i * psize
            # the key of `fitted` is the CSV's name column (not in the JSON record)
            fitted[_flat(pt, addr)["name"]] = _native.record_to_dict(pt, addr, Result)
        res = CalibrateResult(fitted=fitted)
        res.update(_native.record_to_dict(_native.table_find("calibrate"), r.addr, Result))
        res.estimates = {k: (v["value"], v["std_error"]) for k, v in fitted.items()}
        res.design = _design_at(r.at("design"))
        res.files = []
        with _maybe_output(output_dir, plots) as out:
            if out is not None:
                res.files = out.write(lib.cb_calibrate_write, r)
                res["calibrated_design"] = out.path("calibrated.ini")
    finally:
        lib.cb_calibrate_free(r.ptr)
    return res


class CompareResult(Result):
    """A bench comparison (cb_compare_study), as `camboost compare`: a
    Result with the keys of compare --json (table 1: pressure_error_pct,
    flow_error_pct; points: every bench point, "compare_point" rows;
    skipped), rows (= points) and files (with output_dir)."""


def _compare(design, measured_csv, output_dir=None, skip_bad=False, step_deg=1.0, threads=0,
             lossless=False, plots=True):
    """Simulate every bench point of measured_csv at its measured inputs
    and compare (eq. 15, table 1; cb_compare_study), as `camboost
    compare --measured FILE`; with output_dir compare.csv and the
    pictures of figs. 19-20 there. A CompareResult."""
    m = design.model(step_deg)
    s = Record("cb_compare_settings")
    lib.cb_compare_settings_default(s.ptr)
    measured = ctypes.create_string_buffer(str(measured_csv).encode())
    s.set("measured", ctypes.addressof(measured))
    s.set("skip_bad", 1 if skip_bad else 0)
    s.set("threads", int(threads))
    if lossless:
        s.set("losses", 0)
    r = Record("cb_compare")
    err = new_error()
    check(lib.cb_compare_study(m.ptr, s.ptr, None, r.ptr, err.ptr), err)
    try:
        res = CompareResult(_native.record_to_dict(_native.table_find("compare"), r.addr, Result))
        res.rows = res["points"]
        res.files = []
        with _maybe_output(output_dir, plots) as out:
            if out is not None:
                res.files = out.write(lib.cb_compare_write, r)
    finally:
        lib.cb_compare_free(r.ptr)
    return res


class DiffResult(Result):
    """Two designs compared (cb_diff_run), as `camboost diff A B --json`:
    a Result with params (the differing keys: param, unit, a, b as the
    design files hold them), designs {"a", "b"} (the key numbers side by
    side, "diff_design" table) and, with maps, map (the efficiency
    difference B - A over the grid, "diff_summary"); cells (with maps: one
    Result per grid point, diff_map.csv's rows) and files (with
    output_dir)."""


def _diff(a, b, output_dir=None, maps=None, p1=None, q1=None, threads=0, step_deg=1.0,
          plots=True):
    """Compare this design (A) with `other` (B) (cb_diff_run), as
    `camboost diff A B`: maps (default: when output_dir is given) on
    the grid p1 = (from_bar, to_bar, n), q1 = (from_lpm, to_lpm, n);
    with output_dir the CLI's files there. A DiffResult."""
    if not isinstance(b, Design):
        raise Error("diff: the other design is not a camboost.Design", status=_native.CB_ERR_INPUT,
                    param="other")
    s = Record("cb_diff_settings")
    lib.cb_diff_settings_default(s.ptr)
    maps = output_dir is not None if maps is None else bool(maps)
    s.set("maps", 1 if maps else 0)
    for axis, grid, scale in (("map.p1", p1, _BAR), ("map.q1", q1, _LPM)):
        if grid is not None:
            lo, hi, n = grid
            s.set(axis + ".from", float(lo) * scale)
            s.set(axis + ".to", float(hi) * scale)
            s.set(axis + ".n", int(n))
    s.set("map.threads", int(threads))
    s.set("step", float(step_deg) * _DEG)
    r = Record("cb_diff")
    err = new_error()
    check(lib.cb_diff_run(a.addr, b.addr, s.ptr, r.ptr, err.ptr), err)
    try:
        dsize = _native.table_at(_native.table_find("diff_design")).record_size
        res = DiffResult(params=_records("diff_param", r.get("params"), r.get("nparams")))
        res["designs"] = Result(a=_records("diff_design", r.at("design"), 1)[0],
                                b=_records("diff_design", r.at("design") + dsize, 1)[0])
        res.cells = []
        if r.get("has_maps"):
            res["map"] = _native.record_to_dict(_native.table_find("diff_summary"), r.addr, Result)
            res.cells = _records("diff_map", r.get("cells"), r.get("ncells"))
        res.files = []
        with _maybe_output(output_dir, plots) as out:
            if out is not None:
                res.files = out.write(lib.cb_diff_write, r)
    finally:
        lib.cb_diff_free(r.ptr)
    return res


Design.evaluate = _evaluate
Design.calibrate = _calibrate
Design.compare = _compare
Design.diff = _diff
