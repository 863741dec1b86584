"""The compiled kernels' two forms (trackstab_exact.core.jit): the ahead-of-time modules give
bitwise the numbers of numba's JIT, and a process that has them does not import numba."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

import pytest

from trackstab_exact.core import jit

pytestmark = pytest.mark.skipif(not jit.AOT, reason="numba not available or TRACKSTAB_NO_AOT set")

#: a fixed workload through every compiled entry point (rows, points, double-double, branch
#: points), its numbers pickled to argv[1]; argv[2] == "aot" asserts the modules are loaded
WORK = r'''
import importlib, pickle, sys
from fractions import Fraction
import numpy as np
import trackstab_exact as ts
from trackstab_exact.core import jit
sl = importlib.import_module("trackstab_exact.instability.slices")
pk = importlib.import_module("trackstab_exact.equivalent_flexibility.point_kernel")
pkdd = importlib.import_module("trackstab_exact.equivalent_flexibility.point_kernel_dd")
bpn = importlib.import_module("trackstab_exact.instability.bp_newton")
out = {}
for case, eta, alphas in (("case4", "1e-6", ("0.3", "0.4471")), ("case1", "1e-10", ("0.1535",))):
    P = ts.TrackParams.preset(case).with_damping(eta)
    for a in alphas:
        out[(case, a, "slice")] = sl._slice_job((P, Fraction(a), 0.15))
        K, Kq, Ka = ts.flexibility(P, float(a), np.linspace(0.01, 3, 200), derivative="both", rtol=1e-6)
        out[(case, a, "rows")] = (K, Kq, Ka)
        for q in (0.003, 0.05, 0.4, 1.7):
            for rtol in (1e-5, 1e-15):
                v = ts.flexibility_point(P, float(a), q, rtol=rtol)
                out[(case, a, q, rtol)] = (v.K, v.Kq, v.Ka, v.rel_error, v.tier, v.poles)
    T = sl.d3_table(P)
    out[(case, "bp")] = bpn.bp_newton(T, 0.3, [0.1 + 0.2j, -0.3j], [0.2 + 1e-3j, 0.5j])
if sys.argv[2] == "aot":
    mods = [jit.load_aot(n, m.SOURCES) for n, m in (("point_kernel", pk), ("point_kernel_dd", pkdd),
                                                     ("bp_newton", bpn))]
    assert all(m is not None for m in mods), "ahead-of-time modules not built"
    assert "numba" not in sys.modules, "numba was imported"
pickle.dump(out, open(sys.argv[1], "wb"))
'''


def _run(path, mode):
    env = dict(os.environ)
    env.pop("TRACKSTAB_NO_AOT", None)
    if mode == "jit":
        env["TRACKSTAB_NO_AOT"] = "1"
    subprocess.run([sys.executable, "-c", WORK, str(path), mode], env=env, check=True,
                   capture_output=True, text=True)
    with open(path, "rb") as fh:
        return pickle.load(fh)


def _same(x, y) -> bool:
    """Bitwise equality of nested results (arrays by their bytes, floats by repr: NaN == NaN)."""
    if isinstance(x, (tuple, list)):
        return type(x) is type(y) and len(x) == len(y) and all(_same(a, b) for a, b in zip(x, y))
    if hasattr(x, "__dataclass_fields__"):
        return type(x) is type(y) and _same(tuple(vars(x).values()), tuple(vars(y).values()))
    if hasattr(x, "dtype"):
        return x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes()
    return repr(x) == repr(y)


def test_aot_modules_give_the_jit_numbers_without_numba(tmp_path):
    jitted = _run(tmp_path / "jit.pkl", "jit")
    built = _run(tmp_path / "build.pkl", "build")  # builds the modules where they are missing
    from trackstab_exact.equivalent_flexibility import point_kernel
    if not os.path.exists(jit.aot_path("point_kernel", point_kernel.SOURCES)):
        pytest.skip("the ahead-of-time module could not be built here (see its .failed file)")
    aot = _run(tmp_path / "aot.pkl", "aot")
    assert jitted.keys() == aot.keys() == built.keys() and len(aot) == 3 * 10 + 2
    bad = [k for k in jitted if not (_same(jitted[k], aot[k]) and _same(jitted[k], built[k]))]
    assert not bad, bad


def test_aot_path_depends_on_the_sources(tmp_path):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("x = 1\n")
    b.write_text("x = 2\n")
    assert jit.aot_path("k", [a]) != jit.aot_path("k", [b])
    assert jit.aot_path("k", [a]) == jit.aot_path("k", [a])
    assert os.path.basename(jit.aot_path("k", [a])).startswith("_k_aot.")


def test_aot_module_keeps_numpys_error_model(tmp_path):
    """A division by zero gives inf in the exported code as in numba's JIT (error_model="numpy"),
    not ZeroDivisionError (pycc's default): the kernels rely on it."""
    (tmp_path / "fdiv.py").write_text("def f(x, y):\n    return x / y\n")
    code = (f"import sys; sys.path.insert(0, {str(tmp_path)!r}); import fdiv\n"
            "from trackstab_exact.core import jit\n"
            "k = jit.compiled(fdiv.f); k(1.0, 2.0)\n"
            "assert jit.build_aot('fdiv', {'f': k}, [fdiv.__file__])\n"
            "print(jit.load_aot('fdiv', [fdiv.__file__]).f(1.0, 0.0), k(1.0, 0.0))\n")
    env = dict(os.environ, TRACKSTAB_NUMBA_CACHE=str(tmp_path / "cache"))
    env.pop("TRACKSTAB_NO_AOT", None)
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if p.returncode != 0 and "assert jit.build_aot" in p.stderr:
        pytest.skip("no C compiler for numba.pycc here")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["inf", "inf"]
