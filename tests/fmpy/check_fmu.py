"""fmpy checks of one FMU: validation, and a simulation of its fixed scenario
compared with the committed regression reference.

usage: python check_fmu.py <file.fmu> <id>_in.csv <id>_ref.csv <tolerance>

<id>_in.csv and <id>_ref.csv sit beside the FMU crate (tests/data/), written
by `cargo xtask references` (fmu_glue::reference_csv): the inputs file holds
`time` and, per communication point, the parameters (set as start values)
and the inputs (held constant); the reference holds `time` and every output.
Columns are `name` for a scalar and `name[i]` for an array element (flat,
row-major, from 0). A value passes when |fmpy - reference| <= tolerance *
the largest magnitude of its variable in the reference (the rule of the
native test, so a small quantity is held to the same relative accuracy as a
large one). Exits non-zero, with the reasons, on any validation problem,
any value outside the tolerance, or outputs that are not the reference's.
"""

import csv
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


def read_table(path):
    """Header and rows (floats) of a reference CSV."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, np.array([[float(x) for x in r] for r in body], dtype=np.float64)


def variable_of(column):
    return column.split("[", 1)[0]


def grouped(header):
    """Variable names in column order, each with the indices of its columns."""
    groups = {}
    for j, h in enumerate(header):
        groups.setdefault(variable_of(h), []).append(j)
    return groups


def main() -> int:
    fmu, in_path, ref_path, tol = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    failures = []

    problems = validate_fmu(fmu)
    print(f"{fmu}: fmpy validate_fmu: {len(problems)} problem(s)")
    for p in problems:
        print(f"  problem: {p}")
        failures.append(f"validation: {p}")

    md = read_model_description(fmu)
    variables = {v.name: v for v in md.modelVariables}

    in_header, in_rows = read_table(in_path)
    times = in_rows[:, 0]
    step = times[1] - times[0]
    steps = len(times) - 1
    parameters = {}
    inputs = []
    for name, cols in grouped(in_header).items():
        if name == "time":
            continue
        v = variables.get(name)
        if v is None:
            failures.append(f"{in_path}: '{name}' is not a variable of the FMU")
        elif v.causality == "parameter":
            parameters[name] = float(in_rows[0, cols[0]])
        else:
            inputs.append((name, cols))

    # Constant inputs, one row at every communication point t_m = 0 + m * step
    # (computed as fmpy computes them): fmpy's linear interpolation then has
    # weight exactly 1 on the row's value, so the FMU sees the values bit for
    # bit (two rows at 0 and stop would give w0 * v + w1 * v != v).
    dtype = [("time", np.float64)]
    for name, cols in inputs:
        dtype.append((name, np.float64, (len(cols),)) if len(cols) > 1 else (name, np.float64))
    rows = []
    for m in range(steps + 1):
        row = [0.0 + m * step]
        for name, cols in inputs:
            values = in_rows[m, cols]
            row.append(values if len(cols) > 1 else values[0])
        rows.append(tuple(row))
    signals = np.array(rows, dtype=dtype)

    ref_header, ref_rows = read_table(ref_path)
    ref_groups = grouped(ref_header)
    outputs = [n for n in ref_groups if n != "time"]
    fmu_outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    if sorted(outputs) != sorted(fmu_outputs):
        failures.append(
            f"the FMU's outputs {sorted(fmu_outputs)} are not the reference's {sorted(outputs)}"
        )
    outputs = [n for n in outputs if n in variables]
    result = simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=steps * step,
        output_interval=step,
        start_values=parameters,
        input=signals if inputs else None,
        output=outputs,
        validate=True,
    )

    max_rel = 0.0
    if len(result) != len(ref_rows):
        failures.append(f"fmpy recorded {len(result)} rows, the reference has {len(ref_rows)}")
    for name in outputs:
        want = ref_rows[:, ref_groups[name]]
        got = np.asarray(result[name], dtype=np.float64).reshape(len(result), -1)
        if got.shape != want.shape:
            failures.append(f"{name}: fmpy shape {got.shape}, reference {want.shape}")
            continue
        scale = float(np.abs(want).max(initial=0.0))
        diff = np.abs(got - want)
        if scale > 0.0:
            max_rel = max(max_rel, float(diff.max(initial=0.0)) / scale)
        bad = diff > tol * scale
        if bad.any():
            r, c = np.argwhere(bad)[0]
            failures.append(
                f"{name}[row {r}, element {c}]: fmpy {float(got[r, c])!r} vs reference {float(want[r, c])!r} "
                f"({int(bad.sum())} values outside {tol:g} of the largest magnitude {scale:.3e})"
            )
    print(
        f"{fmu}: {len(outputs)} outputs x {len(ref_rows)} communication points against "
        f"{ref_path}: max |fmpy - reference| / largest magnitude = {max_rel:.3e} "
        f"(tolerance {tol:g})"
    )
    for f in failures:
        print(f"FAIL: {f}")
    if failures:
        print("if the change is meant, run `cargo xtask references` and say why in the commit")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
