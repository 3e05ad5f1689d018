"""damperlab from Python: the prepared simulation of libdamperlab.

    import damperlab
    m = damperlab.Model("models/monotube.yaml")
    m.set("bleed.clicks", 20)            # SI, or a string with a unit
    r = m.run(t_end=1.5)                  # numpy arrays by output path
    r["dyno.F"], r.time, r.units["dyno.F"]

The module calls the C library through ctypes (no compiled extension):
the library is found from $DAMPERLAB_LIB, next to this package in an
installed prefix (lib/), or on the linker's path. fit() and diagnose()
run the `damper` command and return its JSON as dicts; sweep() runs the
dyno program one run per task, on any map or a Dask cluster (study.py).
"""

import ctypes
import ctypes.util
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np

__all__ = ["Model", "Result", "Error", "fit", "diagnose", "version",
           "dyno_run", "sweep"]

_INTERP = {"linear": 0, "spline": 1, "smooth": 2}


class Error(Exception):
    """A damperlab error: code (the CLI's exit code) and message."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code
        self.message = message


class _Err(ctypes.Structure):
    _fields_ = [("code", ctypes.c_int), ("msg", ctypes.c_char * 2048)]


class _Stats(ctypes.Structure):
    _fields_ = [
        ("steps", ctypes.c_long),
        ("res_evals", ctypes.c_long),
        ("jac_evals", ctypes.c_long),
        ("events", ctypes.c_long),
        ("t_reached", ctypes.c_double),
        ("n_samples", ctypes.c_size_t),
    ]


_SAMPLE_FN = ctypes.CFUNCTYPE(
    ctypes.c_int,
    ctypes.c_void_p,
    ctypes.c_double,
    ctypes.POINTER(ctypes.c_double),
    ctypes.POINTER(_Err),
)


def _candidates():
    env = os.environ.get("DAMPERLAB_LIB")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    # an installed prefix: PREFIX/lib/python3/dist-packages/damperlab
    for up in ("../../..", "../../../..", "../.."):
        for sub in ("", "x86_64-linux-gnu"):
            yield os.path.normpath(
                os.path.join(here, up, "lib", sub, "libdamperlab.so.0"))
    found = ctypes.util.find_library("damperlab")
    if found:
        yield found


def _load():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("damperlab: libdamperlab not found; set DAMPERLAB_LIB "
                      "to its path (tried: %s)" % ", ".join(tried))


_lib = _load()
_P = ctypes.c_void_p
_I = ctypes.c_int
_D = ctypes.c_double
_S = ctypes.c_size_t
_E = ctypes.POINTER(_Err)
_DP = ctypes.POINTER(ctypes.c_double)
_IP = ctypes.POINTER(ctypes.c_int)


def _fn(name, res, *args):
    f = getattr(_lib, name)
    f.restype = res
    f.argtypes = list(args)
    return f


_open = _fn("dm_sim_open", _I, _P, ctypes.c_char_p,
            ctypes.POINTER(ctypes.c_char_p), _S, ctypes.POINTER(_P), _E)
_open_string = _fn("dm_sim_open_string", _I, _P, ctypes.c_char_p, _S,
                   ctypes.c_char_p, ctypes.c_char_p, ctypes.POINTER(_P), _E)
_close = _fn("dm_sim_close", None, _P)
_clone = _fn("dm_sim_clone", _I, _P, ctypes.POINTER(_P), _E)
_param = _fn("dm_sim_param", _I, _P, ctypes.c_char_p, _IP, _E)
_input = _fn("dm_sim_input", _I, _P, ctypes.c_char_p, _IP, _E)
_output = _fn("dm_sim_output", _I, _P, ctypes.c_char_p, _IP, _E)
_n_model_outputs = _fn("dm_sim_n_model_outputs", _S, _P)
_param_unit = _fn("dm_sim_param_unit", ctypes.c_char_p, _P, _I)
_input_unit = _fn("dm_sim_input_unit", ctypes.c_char_p, _P, _I)
_output_name = _fn("dm_sim_output_name", ctypes.c_char_p, _P, _I)
_output_unit = _fn("dm_sim_output_unit", ctypes.c_char_p, _P, _I)
_set = _fn("dm_sim_set", _I, _P, _I, _D, _E)
_set_text = _fn("dm_sim_set_text", _I, _P, _I, ctypes.c_char_p, _E)
_get = _fn("dm_sim_get", _D, _P, _I)
_set_input = _fn("dm_sim_set_input", _I, _P, _I, _DP, _DP, _S, _I, _D, _E)
_set_input_sine = _fn("dm_sim_set_input_sine", _I, _P, _I, _D, _D, _D, _D,
                      _E)
_set_input_value = _fn("dm_sim_set_input_value", _I, _P, _I, _D, _D, _D, _E)
_set_time = _fn("dm_sim_set_time", _I, _P, _D, _D, _D, _E)
_get_time = _fn("dm_sim_get_time", None, _P, _DP, _DP, _DP)
_set_tol = _fn("dm_sim_set_tolerances", _I, _P, _D, _D, _E)
_run = _fn("dm_sim_run", _I, _P, _IP, _S, _SAMPLE_FN, _P,
           ctypes.POINTER(_Stats), _E)
_start = _fn("dm_sim_start", _I, _P, _D, _E)
_step = _fn("dm_sim_step", _I, _P, _D, _E)
_read = _fn("dm_sim_read", _I, _P, _IP, _S, _DP, _E)
_time = _fn("dm_sim_time", _D, _P)
_reset = _fn("dm_sim_reset", None, _P)
_types = ctypes.cast(_lib.dm_builtin_register, _P)


def version():
    """The library's version string."""
    f = _fn("dm_version", ctypes.c_char_p)
    return f().decode()


def _check(rc, err):
    if rc:
        raise Error(rc, err.msg.decode("utf-8", "replace"))


class Result:
    """A run's samples: time and one numpy array per output path."""

    def __init__(self, time, values, names, units, stats, partial=None):
        self.time = time
        self._values = dict(zip(names, values))
        self.names = list(names)
        self.units = dict(zip(names, units))
        self.stats = stats
        self.partial = partial  # the error message if the run stopped early

    def __getitem__(self, path):
        return self._values[path]

    def __contains__(self, path):
        return path in self._values

    def __iter__(self):
        return iter(self.names)

    def __repr__(self):
        return "Result(%d samples, %s)" % (len(self.time),
                                          ", ".join(self.names))


class Model:
    """A model read once and run many times (dm_sim)."""

    def __init__(self, path=None, text=None, set=None, directory=None,
                 name=None, _handle=None):
        self._h = _P()
        self._params, self._inputs, self._outputs = {}, {}, {}
        if _handle is not None:
            self._h = _handle
            return
        err = _Err()
        if (path is None) == (text is None):
            raise ValueError("give a model path or its text, not both")
        if text is not None:
            raw = text.encode()
            rc = _open_string(_types, raw, len(raw),
                              (name or "<string>").encode(),
                              directory.encode() if directory else None,
                              ctypes.byref(self._h), ctypes.byref(err))
            _check(rc, err)
            if set:
                for k, v in set.items():
                    self.set(k, v)
            return
        sets = ["%s=%s" % (k, v) for k, v in (set or {}).items()]
        arr = (ctypes.c_char_p * max(1, len(sets)))(
            *[s.encode() for s in sets])
        rc = _open(_types, os.fspath(path).encode(), arr, len(sets),
                   ctypes.byref(self._h), ctypes.byref(err))
        _check(rc, err)

    def close(self):
        if self._h:
            _close(self._h)
            self._h = _P()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()

    def _handle(self, table, fn, path):
        h = table.get(path)
        if h is None:
            err, out = _Err(), ctypes.c_int()
            _check(fn(self._h, path.encode(), ctypes.byref(out),
                      ctypes.byref(err)), err)
            h = table[path] = out.value
        return h

    # parameters
    def set(self, path, value):
        """Sets a parameter: a number in SI or a string with a unit."""
        h = self._handle(self._params, _param, path)
        err = _Err()
        if isinstance(value, str):
            rc = _set_text(self._h, h, value.encode(), ctypes.byref(err))
        else:
            rc = _set(self._h, h, float(value), ctypes.byref(err))
        _check(rc, err)

    def get(self, path):
        return _get(self._h, self._handle(self._params, _param, path))

    def unit(self, path):
        """The SI unit of a parameter."""
        h = self._handle(self._params, _param, path)
        return _param_unit(self._h, h).decode()

    __getitem__ = get
    __setitem__ = set

    # inputs
    def drive(self, path, t, v, interp="spline", noise=0.0):
        """Drives an input (a declared input's name or comp.param of a
        signal parameter) with samples (SI): interp linear, spline or
        smooth (a smoothing spline whose residual is `noise`, estimated
        when 0)."""
        h = self._handle(self._inputs, _input, path)
        t = np.ascontiguousarray(t, dtype=np.float64)
        v = np.ascontiguousarray(v, dtype=np.float64)
        if t.shape != v.shape or t.ndim != 1:
            raise ValueError("t and v must be 1-D arrays of the same length")
        if interp not in _INTERP:
            raise ValueError("interp must be linear, spline or smooth")
        err = _Err()
        _check(_set_input(self._h, h, t.ctypes.data_as(_DP),
                          v.ctypes.data_as(_DP), len(t), _INTERP[interp],
                          float(noise), ctypes.byref(err)), err)

    def drive_sine(self, path, amplitude, frequency, phase=0.0, offset=0.0):
        h = self._handle(self._inputs, _input, path)
        err = _Err()
        _check(_set_input_sine(self._h, h, amplitude, frequency, phase,
                               offset, ctypes.byref(err)), err)

    def drive_value(self, path, t_ref, value, rate=0.0):
        """An input held at value with a rate from t_ref on (co-simulation)."""
        h = self._handle(self._inputs, _input, path)
        err = _Err()
        _check(_set_input_value(self._h, h, t_ref, value, rate,
                                ctypes.byref(err)), err)

    # outputs and runs
    def _outs(self, outputs):
        if outputs is None:
            n = _n_model_outputs(self._h)
            return list(range(n)), [
                _output_name(self._h, i).decode() for i in range(n)]
        names = [outputs] if isinstance(outputs, str) else list(outputs)
        return [self._handle(self._outputs, _output, p) for p in names], names

    def run(self, t_end=None, t_start=None, dt=None, outputs=None,
            rtol=None, atol=None, check=True):
        """Runs from t_start to t_end with samples every dt (the model's
        solver section by default); returns a Result. A failing run raises
        Error unless check=False (then the samples before it are returned,
        with result.partial holding the message)."""
        a, b, c = _D(), _D(), _D()
        _get_time(self._h, ctypes.byref(a), ctypes.byref(b), ctypes.byref(c))
        err = _Err()
        _check(_set_time(self._h, a.value if t_start is None else t_start,
                         b.value if t_end is None else t_end,
                         c.value if dt is None else dt, ctypes.byref(err)),
               err)
        if rtol is not None or atol is not None:
            _check(_set_tol(self._h, rtol or 1e-6, atol or 1e-6,
                            ctypes.byref(err)), err)
        hs, names = self._outs(outputs)
        n = len(hs)
        rows = []

        def keep(user, t, values, e):
            rows.append([t] + [values[i] for i in range(n)])
            return 0

        cb = _SAMPLE_FN(keep)
        st = _Stats()
        harr = (ctypes.c_int * max(1, n))(*hs)
        rc = _run(self._h, harr, n, cb, None, ctypes.byref(st),
                  ctypes.byref(err))
        if rc and check:
            _check(rc, err)
        data = np.array(rows, dtype=np.float64).reshape(-1, n + 1)
        units = [_output_unit(self._h, h).decode() for h in hs]
        stats = {f: getattr(st, f) for f, _ in _Stats._fields_}
        return Result(data[:, 0].copy(), [data[:, 1 + i].copy()
                                          for i in range(n)],
                      names, units, stats,
                      err.msg.decode() if rc else None)

    # co-simulation
    def start(self, t0=0.0):
        err = _Err()
        _check(_start(self._h, t0, ctypes.byref(err)), err)

    def step(self, t):
        err = _Err()
        _check(_step(self._h, t, ctypes.byref(err)), err)

    def read(self, outputs):
        hs, names = self._outs(outputs)
        vals = (ctypes.c_double * max(1, len(hs)))()
        harr = (ctypes.c_int * max(1, len(hs)))(*hs)
        err = _Err()
        _check(_read(self._h, harr, len(hs), vals, ctypes.byref(err)), err)
        out = [vals[i] for i in range(len(hs))]
        return out[0] if isinstance(outputs, str) else dict(zip(names, out))

    @property
    def time(self):
        return _time(self._h)

    def reset(self):
        _reset(self._h)

    def clone(self):
        """A copy with the same values and inputs, for another thread."""
        h, err = _P(), _Err()
        _check(_clone(self._h, ctypes.byref(h), ctypes.byref(err)), err)
        m = Model(_handle=h)
        m._params = dict(self._params)
        m._inputs = dict(self._inputs)
        m._outputs = dict(self._outputs)
        return m


def _damper():
    env = os.environ.get("DAMPERLAB_DAMPER")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for up in ("../../../../bin", "../../../bin", "../../bin"):
        p = os.path.normpath(os.path.join(here, up, "damper"))
        if os.access(p, os.X_OK):
            return p
    p = shutil.which("damper")
    if not p:
        raise Error(1, "the damper command was not found; set "
                       "DAMPERLAB_DAMPER to its path")
    return p


def _command(cmd, model, data, json_name, out, args):
    data = [data] if isinstance(data, (str, os.PathLike)) else list(data)
    own = out is None
    tmp = tempfile.mkdtemp(prefix="damperlab-") if own else None
    out = os.path.join(tmp, "result") if own else os.fspath(out)
    argv = [_damper(), cmd, os.fspath(model)]
    for d in data:
        argv += ["--data", os.fspath(d)]
    argv += ["-o", out] + [str(a) for a in args]
    p = subprocess.run(argv, capture_output=True, text=True)
    path = os.path.join(out, json_name)
    try:
        if not os.path.exists(path):
            raise Error(p.returncode or 8, (p.stderr or p.stdout).strip())
        with open(path) as f:
            result = json.load(f)
        result["_exit_code"] = p.returncode
        result["_stdout"] = p.stdout
        return result
    finally:
        if own:
            shutil.rmtree(tmp, ignore_errors=True)


def fit(model, data, out=None, args=()):
    """`damper fit MODEL --data ...`: returns fit.json as a dict."""
    return _command("fit", model, data, "fit.json", out, args)


def diagnose(model, data, out=None, args=()):
    """`damper diagnose MODEL --data ...`: returns diagnosis.json."""
    return _command("diagnose", model, data, "diagnosis.json", out, args)


from .study import dyno_run, sweep  # noqa: E402  (it uses Model)
