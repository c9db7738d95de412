"""An FMU called from Python with its structural parameters at the unit's
limits must answer fmi3Error (or work), never abort the host process
(issue 12, class 1). Run under an address-space limit (`ulimit -v`), so
that what the unit would need exceeds what the process can get.

usage: python check_limits.py <file.fmu> name=value [name=value ...]

Sets each structural parameter in configuration mode, then initializes and
takes one step if every size was accepted. Prints what each call answered
and exits 0 when the Python process is still alive at the end and every
refusal was an fmi3Error (an exception, not a crash).
"""

import sys

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave


def main() -> int:
    fmu = sys.argv[1]
    sizes = [arg.split("=") for arg in sys.argv[2:]]
    md = read_model_description(fmu)
    variables = {v.name: v for v in md.modelVariables}
    messages = []

    def log(_env, status, category, message):
        messages.append(message.decode("utf-8", "replace") if message else "")

    unzipdir = extract(fmu)
    s = FMU3Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="limits",
    )
    s.instantiate(logMessage=log)
    refused = None
    try:
        s.enterConfigurationMode()
        for name, value in sizes:
            s.setUInt64([variables[name].valueReference], [int(value)])
            print(f"{fmu}: fmi3SetUInt64 {name} = {value}: ok")
        s.exitConfigurationMode()
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.doStep(0.0, md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize else 1e-3)
        print(f"{fmu}: initialized and stepped at the limits")
    except FMICallException as e:
        refused = e
        print(f"{fmu}: refused: {e}")
        for m in messages[-3:]:
            print(f"  log: {m}")
    s.freeInstance()
    if refused is not None and refused.status != 3:
        print(f"FAIL: expected fmi3Error (3), got status {refused.status}")
        return 1
    print(f"{fmu}: the Python process lives on")
    return 0


if __name__ == "__main__":
    sys.exit(main())
