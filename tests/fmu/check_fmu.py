"""An FMU archive against the rules of FMI 2.0 that a Co-Simulation FMU
with binaries for 64-bit Linux must follow (the standard's sections 2.2
and 2.3, 4.3): the archive (deflate, forward slashes, the binary named
after the modelIdentifier), modelDescription.xml (required attributes,
element order, units defined before use, unique names and value
references, legal causality/variability/initial combinations, start
values where required and only there, ModelStructure listing exactly the
outputs) and the GUID the binary checks (resources/damperlab.yaml).

    python3 check_fmu.py FILE.fmu [EXPECTED_INPUT ...]

Prints one line per failed rule and exits 1 if any failed."""
import re
import sys
import xml.etree.ElementTree as ET
import zipfile

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


def main():
    path = sys.argv[1]
    z = zipfile.ZipFile(path)
    names = z.namelist()
    for info in z.infolist():
        check("\\" not in info.filename, f"{info.filename}: backslash")
        if not info.filename.endswith("/"):
            check(info.compress_type == zipfile.ZIP_DEFLATED,
                  f"{info.filename}: not deflated")
    check(z.testzip() is None, "a corrupt member")
    check("modelDescription.xml" in names, "no modelDescription.xml")
    root = ET.fromstring(z.read("modelDescription.xml"))
    check(root.tag == "fmiModelDescription", f"root element {root.tag}")
    check(root.get("fmiVersion") == "2.0",
          f"fmiVersion {root.get('fmiVersion')}")
    check(root.get("modelName"), "no modelName")
    guid = root.get("guid") or ""
    check(re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-"
                       r"[0-9a-f]{12}\}", guid), f"guid '{guid}'")
    check(root.get("variableNamingConvention", "flat") in
          ("flat", "structured"), "variableNamingConvention")

    # element order of the schema (fmi2ModelDescription.xsd)
    order = ["ModelExchange", "CoSimulation", "UnitDefinitions",
             "TypeDefinitions", "LogCategories", "DefaultExperiment",
             "VendorAnnotations", "ModelVariables", "ModelStructure"]
    tags = [c.tag for c in root]
    check(all(t in order for t in tags), f"unknown elements {tags}")
    check(tags == sorted(tags, key=order.index), f"element order {tags}")
    check(tags.count("ModelVariables") == 1 and
          tags.count("ModelStructure") == 1,
          "ModelVariables and ModelStructure must appear once")
    check("ModelExchange" not in tags, "a Model Exchange element")

    cs = root.find("CoSimulation")
    if not check(cs is not None, "no CoSimulation element"):
        return
    mid = cs.get("modelIdentifier") or ""
    check(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", mid),
          f"modelIdentifier '{mid}' is not a C identifier")
    check(f"binaries/linux64/{mid}.so" in names,
          f"no binaries/linux64/{mid}.so")
    for flag in ("needsExecutionTool", "canHandleVariableCommunicationStepSize",
                 "canInterpolateInputs", "canRunAsynchronuously",
                 "canBeInstantiatedOnlyOncePerProcess",
                 "canNotUseMemoryManagementFunctions", "canGetAndSetFMUstate",
                 "canSerializeFMUstate", "providesDirectionalDerivative"):
        check(cs.get(flag, "false") in ("true", "false"), f"{flag}")
    check(cs.get("canGetAndSetFMUstate") == "false" and
          cs.get("canSerializeFMUstate") == "false",
          "FMU state functions declared")
    check(cs.get("canBeInstantiatedOnlyOncePerProcess") == "false",
          "only one instance per process")
    check(re.fullmatch(r"\d+", cs.get("maxOutputDerivativeOrder", "0")),
          "maxOutputDerivativeOrder")

    units = {}
    ud = root.find("UnitDefinitions")
    if ud is not None:
        check(len(ud) > 0, "an empty UnitDefinitions")
        for u in ud:
            n = u.get("name")
            check(n and n not in units, f"unit '{n}' twice or unnamed")
            units[n] = u
            for b in u.findall("BaseUnit"):
                for k, v in b.attrib.items():
                    if k in ("factor", "offset"):
                        float(v)
                    else:
                        check(k in ("kg", "m", "s", "A", "K", "mol", "cd",
                                    "rad") and re.fullmatch(r"-?\d+", v),
                              f"unit {n}: BaseUnit {k}={v}")
            dn = [d.get("name") for d in u.findall("DisplayUnit")]
            check(len(dn) == len(set(dn)), f"unit {n}: display units twice")
    lc = root.find("LogCategories")
    if lc is not None:
        cats = [c.get("name") for c in lc]
        check(cats and len(cats) == len(set(cats)), "log categories")
    de = root.find("DefaultExperiment")
    if de is not None:
        for k, v in de.attrib.items():
            float(v)
        check(float(de.get("stopTime", "inf")) >=
              float(de.get("startTime", "0")), "stopTime before startTime")

    mv = root.find("ModelVariables")
    variables = list(mv)
    seen_names, seen_vr = set(), set()
    outputs, initial_unknowns, inputs = [], [], []
    allowed = {  # (causality, variability) of the standard's table
        ("parameter", "fixed"), ("parameter", "tunable"),
        ("calculatedParameter", "fixed"), ("calculatedParameter", "tunable"),
        ("input", "discrete"), ("input", "continuous"),
        ("output", "constant"), ("output", "discrete"),
        ("output", "continuous"), ("local", "constant"), ("local", "fixed"),
        ("local", "tunable"), ("local", "discrete"), ("local", "continuous"),
        ("independent", "continuous")}
    for i, sv in enumerate(variables, 1):
        check(sv.tag == "ScalarVariable", f"element {sv.tag}")
        n = sv.get("name")
        check(n and n not in seen_names, f"variable '{n}' twice or unnamed")
        seen_names.add(n)
        check(n and not re.search(r"[\r\n\t]", n), f"'{n}': bad characters")
        types = [c for c in sv if c.tag in
                 ("Real", "Integer", "Boolean", "String", "Enumeration")]
        if not check(len(types) == 1, f"{n}: {len(types)} type elements"):
            continue
        t = types[0]
        vr = sv.get("valueReference")
        check(vr is not None and re.fullmatch(r"\d+", vr),
              f"{n}: valueReference {vr}")
        base = "Integer" if t.tag == "Enumeration" else t.tag
        check((base, vr) not in seen_vr, f"{n}: {base} valueReference {vr} "
              "twice")
        seen_vr.add((base, vr))
        caus = sv.get("causality", "local")
        var = sv.get("variability", "continuous")
        check((caus, var) in allowed, f"{n}: causality {caus} with "
              f"variability {var}")
        check(var != "continuous" or t.tag == "Real",
              f"{n}: a continuous {t.tag}")
        init = sv.get("initial")
        if caus in ("input", "independent"):
            check(init is None, f"{n}: initial on an {caus}")
        if init is None:
            init = {"parameter": "exact", "calculatedParameter": "calculated",
                    "output": "calculated", "local": "calculated"}.get(caus)
            if var == "constant":
                init = "exact"
        has_start = t.get("start") is not None
        if caus == "input" or init in ("exact", "approx"):
            check(has_start, f"{n}: no start value")
        if init == "calculated" or caus == "independent":
            check(not has_start, f"{n}: a start value with initial "
                  f"{init}")
        if has_start and t.tag in ("Real", "Integer"):
            v = float(t.get("start"))
            lo, hi = t.get("min"), t.get("max")
            check(lo is None or v >= float(lo), f"{n}: start below min")
            check(hi is None or v <= float(hi), f"{n}: start above max")
        u = t.get("unit")
        if u is not None:
            check(u in units, f"{n}: unit '{u}' not in UnitDefinitions")
        if caus == "output":
            outputs.append(i)
            if init in ("approx", "calculated"):
                initial_unknowns.append(i)
        if caus == "input":
            inputs.append(n)

    ms = root.find("ModelStructure")
    listed = [int(u.get("index")) for u in ms.findall("Outputs/Unknown")]
    check(listed == outputs, f"ModelStructure/Outputs {listed}, outputs "
          f"{outputs}")
    iu = [int(u.get("index")) for u in ms.findall("InitialUnknowns/Unknown")]
    check(iu == sorted(initial_unknowns),
          f"InitialUnknowns {iu}, expected {initial_unknowns}")
    for el in ms:
        check(len(el) > 0, f"an empty {el.tag}")
    if len(sys.argv) > 2:
        check(inputs == sys.argv[2:], f"inputs {inputs}, expected "
              f"{sys.argv[2:]}")

    # what the binary compares with fmuGUID
    desc = z.read("resources/damperlab.yaml").decode()
    check(f'guid: "{guid}"' in desc, "resources/damperlab.yaml: another guid")
    check("resources/model.yaml" in names, "no resources/model.yaml")


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # a file that does not parse is a failure
        failures.append(f"{type(e).__name__}: {e}")
    for f in failures:
        print(f"FAIL: {sys.argv[1]}: {f}")
    print(f"{'ok' if not failures else 'failed'}: {sys.argv[1]}")
    sys.exit(1 if failures else 0)
