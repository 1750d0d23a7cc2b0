#!/usr/bin/python3
"""The work-precision table of docs/solvers.md: each problem of tests/ivp/ (problems.csv)
under blockflow's solvers (bench/ivp_bench, in its own process) and SciPy's solve_ivp
(BDF, Radau, LSODA on the stiff ones, DOP853 and LSODA on the non-stiff ones, none on the
DAE), measured in the same run: the end
values' significant correct digits, steps, evaluations, Jacobians and wall time, at rtol
1e-4, 1e-6, 1e-8 and 1e-10. Then the issue's goals (#23): on each stiff problem, the fastest
run with at least 6 digits of cvode against SciPy's fastest; cvode against rosenbrock23 at
each rtol <= 1e-6; and a chain of 1000 lags with a stiff one under cvode.

SciPy integrates the diagram's own ODE block: its expressions, read from the XML and
evaluated by Python (muParser's ^ as **), with no Jacobian given (SciPy forms it by
differences; blockflow's ODE block gives its exact partials). Wall times: median of 3 runs (one for a run over 2 s).

Usage: bench/work_precision.py BUILD_BIN_DIR   (scripts/bench runs it)"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import numpy as np
from scipy.integrate import solve_ivp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IVP = os.path.join(ROOT, "tests", "ivp")
TOLERANCES = [1e-4, 1e-6, 1e-8, 1e-10]
BLOCKFLOW_SOLVERS = {"stiff": ["cvode", "ida", "rosenbrock23"],
                     "robustness": ["cvode", "rosenbrock23"], "dae": ["ida", "cvode"],
                     "nonstiff": ["dopri5", "cvode_adams"]}
# SciPy integrates ODEs only: the DAE is left to blockflow.
SCIPY_METHODS = {"stiff": ["BDF", "Radau", "LSODA"], "robustness": ["BDF", "Radau", "LSODA"],
                 "dae": [], "nonstiff": ["DOP853", "LSODA"]}


def problems():
    with open(os.path.join(IVP, "problems.csv")) as f:
        rows = [line for line in f if line.strip() and not line.startswith("#")]
    for row in csv.DictReader(rows):
        row["atol_per_rtol"] = float(row["atol_per_rtol"])
        row["floor"] = float(row["floor"])
        row["reference"] = [float(v) for v in row["reference"].split()]
        yield row


def digits(values, p):
    worst = max(abs(v - r) / max(abs(r), p["floor"]) for v, r in zip(values, p["reference"]))
    return -math.log10(worst) if worst > 0 else 16.0


def python_expression(text):
    return text.replace("^", "**")


def scipy_problem(path):
    """The diagram's ODE block as f(t, x), its x(0) and stop time."""
    root = ET.parse(path).getroot()
    env = {name: getattr(math, name) for name in ("sin", "cos", "exp", "sqrt", "log", "tan")}
    for parameter in root.iter("parameter"):
        env[parameter.get("name")] = eval(python_expression(parameter.get("value")), dict(env))
    stop = float(eval(python_expression(root.find("simulation").get("stop")), dict(env)))
    block = next(b for b in root.iter("block") if b.get("type") == "ODE")
    n = int(block.get("states"))
    x0 = [float(eval(python_expression(v), dict(env))) for v in block.get("initial").split(",")]
    expressions = [python_expression(e.strip()) for e in block.get("derivatives").split(";")]
    source = "def f(t, x):\n    %s = x\n    return [%s]\n" % (
        ", ".join("x%d" % (i + 1) for i in range(n)) + ",", ", ".join(expressions))
    scope = dict(env)
    exec(source, scope)
    return scope["f"], np.array(x0), stop


def timed(run):
    times, result = [], None
    for _ in range(3):
        began = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - began)
        if times[-1] > 2:
            break
    return result, sorted(times)[len(times) // 2]


def blockflow_run(bin_dir, path, solver, rtol, atol):
    out = subprocess.run([os.path.join(bin_dir, "ivp_bench"), path, solver, repr(rtol), repr(atol)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        return None
    steps, rejected, evaluations, jacobians, seconds, last = out.stdout.strip().split(",")
    return {"steps": int(steps), "evaluations": int(evaluations), "jacobians": int(jacobians),
            "seconds": float(seconds), "values": [float(v) for v in last.split()]}


def scipy_run(f, x0, stop, method, rtol, atol):
    def run():
        return solve_ivp(f, (0.0, stop), x0, method=method, rtol=rtol, atol=atol)
    try:
        solution, seconds = timed(run)
    except Exception:  # noqa: BLE001 - a method that fails is a row that says so
        return None
    if not solution.success:
        return None
    return {"steps": solution.t.size - 1, "evaluations": solution.nfev, "jacobians": solution.njev,
            "seconds": seconds, "values": list(solution.y[:, -1])}


def lag_chain(bin_dir):
    """1000 lags of 1 s behind a lag of 1e-6 s, a unit step through them, under cvode."""
    body = ['<block type="Step" name="u" time="0"/>',
            '<block type="TransferFunction" name="stiff" denominator="1e-6, 1"/>',
            '<connect from="u" to="stiff"/>']
    previous = "stiff"
    for i in range(1, 1001):
        body.append('<block type="TransferFunction" name="lag%d"/>' % i)
        body.append('<connect from="%s" to="lag%d"/>' % (previous, i))
        previous = "lag%d" % i
    text = ('<?xml version="1.0"?>\n<diagram name="chain" format="1">\n'
            '<simulation stop="1500" solver="cvode" rtol="1e-6" atol="1e-9"/>\n%s\n'
            '<log signal="%s" name="y"/>\n</diagram>\n' % ("\n".join(body), previous))
    with tempfile.NamedTemporaryFile("w", suffix=".xml", delete=False) as f:
        f.write(text)
    try:
        return blockflow_run(bin_dir, f.name, "cvode", 1e-6, 1e-9)
    finally:
        os.unlink(f.name)


def main():
    bin_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin")
    print("%-10s %-14s %6s %7s %9s %12s %9s %11s" %
          ("problem", "solver", "rtol", "digits", "steps", "evaluations", "Jacobians", "time [ms]"))
    results = {}
    for p in problems():
        path = os.path.join(IVP, p["file"])
        name = p["file"][:-4]
        f, x0, stop = scipy_problem(path) if SCIPY_METHODS[p["kind"]] else (None, None, None)
        runs = [("blockflow " + s, lambda r, a, s=s: blockflow_run(bin_dir, path, s, r, a))
                for s in BLOCKFLOW_SOLVERS[p["kind"]]]
        runs += [("scipy " + m, lambda r, a, m=m: scipy_run(f, x0, stop, m, r, a))
                 for m in SCIPY_METHODS[p["kind"]]]
        for label, run in runs:
            for rtol in TOLERANCES:
                r = run(rtol, rtol * p["atol_per_rtol"])
                solver = label.split(" ", 1)[1]
                if r is None:
                    print("%-10s %-14s %6.0e %7s" % (name, solver, rtol, "failed"))
                    continue
                r["digits"] = digits(r["values"], p)
                results[(name, label, rtol)] = r
                print("%-10s %-14s %6.0e %7.2f %9d %12d %9d %11.2f" %
                      (name, solver, rtol, r["digits"], r["steps"], r["evaluations"],
                       r["jacobians"], r["seconds"] * 1e3))
        sys.stdout.flush()

    print("\nGoals on the stiff problems (#23): the fastest run with >= 6 digits, cvode against"
          " SciPy's fastest (target: 10x or more)")
    for p in problems():
        if p["kind"] != "stiff":
            continue
        name = p["file"][:-4]

        def fastest(prefix):
            good = [(r["seconds"], label, rtol) for (n, label, rtol), r in results.items()
                    if n == name and label.startswith(prefix) and r["digits"] >= 6]
            return min(good) if good else None
        ours, theirs = fastest("blockflow cvode"), fastest("scipy ")
        if ours is None or theirs is None:
            print("  %-8s cvode %s, SciPy %s: no ratio" %
                  (name, "ok" if ours else "never 6 digits", "ok" if theirs else "never 6 digits"))
            continue
        print("  %-8s cvode %.2f ms (rtol %.0e), SciPy %s %.2f ms (rtol %.0e): %.1fx" %
              (name, ours[0] * 1e3, ours[2], theirs[1].split()[1], theirs[0] * 1e3, theirs[2],
               theirs[0] / ours[0]))
    print("cvode's time over rosenbrock23's at the same rtol (target: <= 1 at rtol <= 1e-6)")
    for p in problems():
        if p["kind"] != "stiff":
            continue
        name = p["file"][:-4]
        ratios = []
        for rtol in TOLERANCES[1:]:
            a = results.get((name, "blockflow cvode", rtol))
            b = results.get((name, "blockflow rosenbrock23", rtol))
            ratios.append("%.0e: %s" % (rtol, "%.2f" % (a["seconds"] / b["seconds"]) if a and b else "-"))
        print("  %-8s %s" % (name, ", ".join(ratios)))
    chain = lag_chain(bin_dir)
    print("1000 lags and a stiff one under cvode, 1500 s at rtol 1e-6: %s (target < 500 ms)" %
          ("%.1f ms, %d steps, %d evaluations, %d Jacobians" %
           (chain["seconds"] * 1e3, chain["steps"], chain["evaluations"], chain["jacobians"])
           if chain else "failed"))


if __name__ == "__main__":
    main()
