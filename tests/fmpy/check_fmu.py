"""fmpy checks of one FMU: validation and a simulation compared with the
native (in-process) reference run of the same unit.

usage: python check_fmu.py <file.fmu> <reference.json> [tolerance]

reference.json is written by the FMU crate's describe binary
(`--reference`): scenario (step, steps, parameters, constant inputs) and the
native outputs at every communication point. Exits non-zero, with the
reasons, on any validation problem or any output that differs by more than
tolerance * max(1, |native|) (default 1e-12).
"""

import json
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


def main() -> int:
    fmu, ref_path = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-12
    failures = []

    problems = validate_fmu(fmu)
    print(f"{fmu}: fmpy validate_fmu: {len(problems)} problem(s)")
    for p in problems:
        print(f"  problem: {p}")
        failures.append(f"validation: {p}")

    with open(ref_path) as f:
        ref = json.load(f)

    md = read_model_description(fmu)
    variables = {v.name: v for v in md.modelVariables}

    # Constant inputs, one row at every communication point t_m = 0 + m * step
    # (computed as fmpy computes them): fmpy's linear interpolation then has
    # weight exactly 1 on the row's value, so the FMU sees the values bit for
    # bit (two rows at 0 and stop would give w0 * v + w1 * v != v).
    dtype = [("time", np.float64)]
    for name, values in ref["inputs"].items():
        n = len(values)
        dtype.append((name, np.float64, (n,)) if n > 1 else (name, np.float64))
    rows = []
    for t in [0.0 + m * ref["step"] for m in range(ref["steps"] + 1)]:
        row = [t]
        for name, values in ref["inputs"].items():
            row.append(np.array(values) if len(values) > 1 else values[0])
        rows.append(tuple(row))
    signals = np.array(rows, dtype=dtype)

    outputs = list(ref["outputs"].keys())
    result = simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=ref["stop_time"],
        output_interval=ref["step"],
        start_values=ref["parameters"],
        input=signals if ref["inputs"] else None,
        output=outputs,
        validate=True,
    )

    max_abs = 0.0
    max_rel = 0.0
    n_rows = ref["steps"] + 1
    if len(result) != n_rows:
        failures.append(f"fmpy recorded {len(result)} rows, the reference has {n_rows}")
    for name in outputs:
        native = np.array(ref["outputs"][name], dtype=np.float64)
        if variables[name].type == "Boolean":
            native = native.astype(bool).astype(np.float64)
        got = np.asarray(result[name], dtype=np.float64).reshape(len(result), -1)
        if got.shape != native.shape:
            failures.append(f"{name}: fmpy shape {got.shape}, native {native.shape}")
            continue
        diff = np.abs(got - native)
        scale = np.maximum(1.0, np.abs(native))
        max_abs = max(max_abs, float(diff.max(initial=0.0)))
        max_rel = max(max_rel, float((diff / scale).max(initial=0.0)))
        bad = diff > tol * scale
        if bad.any():
            r, c = np.argwhere(bad)[0]
            failures.append(
                f"{name}[row {r}, element {c}]: fmpy {got[r, c]!r} vs native {native[r, c]!r}"
            )
    print(
        f"{fmu}: {len(outputs)} outputs x {n_rows} communication points: "
        f"max |fmpy - native| = {max_abs:.3e}, max relative = {max_rel:.3e} (tolerance {tol:g})"
    )
    for f in failures:
        print(f"FAIL: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
