#!/usr/bin/python3
"""Validates every JSON document motobalance writes against its schema in docs/schemas/.

Runs each command and mode that writes JSON, validates the documents and the golden
reproduction.json files, checks that every schema tag the sources write has a schema, and checks
that the validator rejects broken documents (so a schema that accepts anything fails here).
Usage: check_json_outputs.py CLI SOURCE_DIR WORK_DIR
"""

import copy
import json
import pathlib
import re
import shutil
import subprocess
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor

try:
    import jsonschema
except ImportError:
    print(
        "JsonSchemas: the Python module jsonschema is missing; install the test dependencies with "
        "scripts/deps.sh test (Debian package python3-jsonschema, used by /usr/bin/python3)",
        file=sys.stderr,
    )
    sys.exit(1)

SCHEMAS = {
    "motobalance.model/1": "model.schema.json",
    "motobalance.design/1": "design.schema.json",
    "motobalance.simulation/1": "simulation.schema.json",
    "motobalance.reproduction/1": "reproduction.schema.json",
    "motobalance.verdict/1": "verdict.schema.json",
    "motobalance.run/1": "run.schema.json",
    "motobalance.telemetry/1": "telemetry.schema.json",
    "motobalance.identify/1": "identify.schema.json",
    "motobalance.hinfsyn/1": "hinfsyn.schema.json",
    "motobalance.identified/1": "identified.schema.json",
    "motobalance.robust/1": "robust.schema.json",
}

# Marks a key to remove in the negative checks.
DELETE = object()

K_LQR1 = "-6758.2,-698,-10"
LQG_NOISE = "--Qn 1e-5,1e-4,1e-4 --Rn 1e-7 --x0 0.05,0.1,0 --e0 0.1,0.1,0.1 --window 4"

# (name, arguments, expected tag); the document is the standard output.
PRINTED = [
    ("model", "model --json", "motobalance.model/1"),
    ("model-model-table", "model --robot robots/thesis-printed.toml --json", "motobalance.model/1"),
    ("model-heavy", "model --robot robots/heavy-wheel.toml --json", "motobalance.model/1"),
    ("design-pid", "design pid --Kp -256 --Ki -733 --Kd -22.4 --json", "motobalance.design/1"),
    ("design-pd-ts", "design pid --Kp -2209 --Kd -70 --Tf 0.001 --window 3 --ts 0.01 --json",
     "motobalance.design/1"),
    ("design-place", "design place --poles -9.67+0.14i,-9.67-0.14i,-350 --json", "motobalance.design/1"),
    ("design-place-ts", "design place --poles -9.835,-9.816,-0.6475 --robot robots/thesis-printed.toml "
     "--ts 0.01 --json", "motobalance.design/1"),
    ("design-lqr", "design lqr --Q 1,1,1 --R 0.01 --json", "motobalance.design/1"),
    ("design-hinfsyn", "design hinfsyn --plant tests/schemas/hinf_plant.toml --json", "motobalance.hinfsyn/1"),
    ("design-mixsyn", "design mixsyn --w1 0.5,20,2 --w2 0.05 --json", "motobalance.hinfsyn/1"),
    ("design-lqr-bryson-ts", "design lqr --bryson-x-max 0.1,2,300 --bryson-u-max 12 --ts 0.01 --json",
     "motobalance.design/1"),
    ("design-observer-given", f"design observer --K {K_LQR1} --factor 10 --json", "motobalance.design/1"),
    ("design-observer-lqr-ts", "design observer --Q 1,1,1 --R 0.01 --factor 5 --ts 0.01 --json",
     "motobalance.design/1"),
    ("design-observer-place", "design observer --controller-poles -9.835,-9.816,-0.6475 --factor 8 "
     "--robot robots/thesis-printed.toml --json", "motobalance.design/1"),
    ("design-kalman", "design kalman --Qn 1e-5,1e-4,1e-4 --Rn 1e-7 --json", "motobalance.design/1"),
    ("design-kalman-model-table", "design kalman --Qn 1e-2,1e-2,1e-2 --Rn 1e-9 "
     "--robot robots/thesis-printed.toml --json", "motobalance.design/1"),
    ("design-lqg-lqr", f"design lqg --Q 100,0.25,1e-5 --R 0.000069 {LQG_NOISE} --json", "motobalance.design/1"),
    ("design-lqg-given-ts", f"design lqg --K {K_LQR1} {LQG_NOISE} --ts 0.01 --json", "motobalance.design/1"),
    ("simulate-impulse", f"simulate --K {K_LQR1} --json", "motobalance.simulation/1"),
    ("simulate-initial", f"simulate --K {K_LQR1} --initial --x0 0.05,0,0 --json", "motobalance.simulation/1"),
    ("simulate-pid", "simulate --Kp -256 --Ki -733 --Kd -22.4 --window 3 --json", "motobalance.simulation/1"),
    ("simulate-ts", f"simulate --K {K_LQR1} --initial --x0 0.05,0,0 --ts 0.01 --json", "motobalance.simulation/1"),
    ("simulate-pid-ts", "simulate --Kp -256 --Ki -733 --Kd -22.4 --window 3 --ts 0.01 --json",
     "motobalance.simulation/1"),
    ("run-balances", "run --design lqr.case2 --theta-deg 2 --horizon 2 --json", "motobalance.run/1"),
    ("run-falls-kit", "run --design lqr.case2 --gains continuous --theta-deg 11 --horizon 2 --profile kit "
     "--seed 3 --json", "motobalance.run/1"),
    ("telemetry", "telemetry tests/schemas/telemetry_capture.txt --json", "motobalance.telemetry/1"),
    ("robust-kit", "robust --design lqr.case3 --boxes 40 --mc 8 --horizon 1 --threads 1 --json",
     "motobalance.robust/1"),
    ("telemetry-experiment", "telemetry tests/schemas/telemetry_experiment_capture.txt --json",
     "motobalance.telemetry/1"),
]


def run_commands(cli, source, work):
    """Runs every command; returns [(name, path of the document, expected tag)]."""
    jobs = []  # (name, argv, stdout file or None, [(document, tag)])
    for name, args, tag in PRINTED:
        out = work / f"{name}.json"
        jobs.append((name, args.split(), out, [(out, tag)]))
    for robot in sorted((source / "robots").glob("*.toml")):
        name = f"reproduce-{robot.stem}"
        folder, file = work / name, work / f"{name}.json"
        jobs.append((name, ["reproduce", "--robot", str(robot.relative_to(source)), "--out", str(folder),
                            "--json", str(file), "--no-figures"], None,
                     [(file, "motobalance.reproduction/1"), (folder / "reproduction.json",
                                                             "motobalance.reproduction/1")]))
    # The verdict under both profiles, on short runs: the ideal profile on the whole thesis study
    # and a robot file, the kit profile on a small study with a Monte Carlo and the report folder.
    small_study = str((pathlib.Path(__file__).parent / "verdict_study.toml").resolve())
    for name, extra in [
        ("verdict-ideal", ["--robot", "robots/heavy-wheel.toml", "--horizon", "3"]),
        ("verdict-kit", ["--study", small_study, "--profile", "kit", "--horizon", "3", "--seeds", "2",
                         "--monte-carlo", "8", "--out", str(work / "verdict-kit"), "--no-figures"]),
    ]:
        file = work / f"{name}.json"
        docs = [(file, "motobalance.verdict/1")]
        if "--out" in extra:
            docs.append((work / "verdict-kit" / "verdict.json", "motobalance.verdict/1"))
        jobs.append((name, ["verdict", "--threads", "1", "--json", str(file)] + extra, None, docs))

    # identify on three committed logs of the kit's experiments (made by `motobalance
    # simulate-experiment --experiment wheel --seed 1`, `--experiment release --theta0 1 --seed 2` and
    # `--experiment balance --design lqr.case2 --theta0 1 --seed 3`), its robot file written into the
    # work folder.
    identified = work / "identify.json"
    jobs.append(("identify", ["identify", "tests/schemas/identify_wheel_log.txt",
                              "tests/schemas/identify_release_log.txt", "tests/schemas/identify_balance_log.txt",
                              "--out", str(work / "identified.toml"),
                              "--date", "2026-12-24", "--json"], identified,
                 [(identified, "motobalance.identify/1")]))

    def run(job):
        name, argv, stdout_file, _ = job
        r = subprocess.run([cli] + argv, cwd=source, capture_output=True, text=True)
        if r.returncode != 0:
            return f"{name}: `motobalance {' '.join(argv)}` exited with {r.returncode}:\n{r.stderr}"
        if stdout_file is not None:
            stdout_file.write_text(r.stdout)
        return None

    with ThreadPoolExecutor(max_workers=2) as pool:
        failures = [f for f in pool.map(run, jobs) if f]
    # The verdict on the robot file that identification wrote, beside the kit (it needs the
    # identification's outputs, so it runs after them): identified.json in its report folder.
    chapter = work / "verdict-identified"
    later = [("verdict-identified", ["verdict", "--robot", str(work / "identified.toml"), "--identification",
                                     str(identified), "--study", small_study, "--profile", "kit", "--horizon", "2",
                                     "--seeds", "2", "--no-scenarios", "--threads", "2", "--no-figures", "--out",
                                     str(chapter)], None,
              [(chapter / "identified.json", "motobalance.identified/1"),
               (chapter / "verdict.json", "motobalance.verdict/1")])]
    if not failures:
        failures = [f for f in map(run, later) if f]
    jobs += later
    documents = [(name, path, tag) for name, _, _, docs in jobs for path, tag in docs]
    return failures, documents


def make_validators(schema_dir):
    """One validator per schema tag; the schemas' relative $refs name the files of schema_dir."""
    files = {p.name: json.loads(p.read_text()) for p in sorted(schema_dir.glob("*.schema.json"))}
    for schema in files.values():
        jsonschema.Draft202012Validator.check_schema(schema)
    try:
        # jsonschema >= 4.18: the schemas by file name in a registry (a schema without $id has
        # the empty base URI, so "common.schema.json#/..." resolves to the registered name).
        import referencing
        import referencing.jsonschema

        registry = referencing.Registry().with_resources(
            (name, referencing.Resource.from_contents(schema, referencing.jsonschema.DRAFT202012))
            for name, schema in files.items())
        return {tag: jsonschema.Draft202012Validator(files[file], registry=registry)
                for tag, file in SCHEMAS.items()}
    except ImportError:
        pass
    # Older jsonschema (Debian 12 has 4.10): RefResolver, resolving against each file's URI.
    validators = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for tag, file in SCHEMAS.items():
            path = (schema_dir / file).resolve()
            resolver = jsonschema.RefResolver(base_uri=path.as_uri(), referrer=files[file])
            validators[tag] = jsonschema.Draft202012Validator(files[file], resolver=resolver)
    return validators


def errors_of(validators, tag, doc):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        found = sorted(validators[tag].iter_errors(doc), key=lambda e: list(e.absolute_path))
    out = []
    for e in found[:5]:
        where = "/".join(str(p) for p in e.absolute_path) or "(top)"
        # The deepest cause explains a oneOf/anyOf failure best.
        cause = jsonschema.exceptions.best_match(e.context) if e.context else e
        out.append(f"  at {where}: {cause.message[:300]}")
    return out


def validate(validators, name, path, expected_tag):
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        return [f"{name}: {path}: not a JSON document ({e})"], None
    tag = doc.get("schema") if isinstance(doc, dict) else None
    if tag != expected_tag:
        return [f"{name}: {path}: schema tag {tag!r}, expected {expected_tag!r}"], None
    errs = errors_of(validators, tag, doc)
    return ([f"{name}: {path} does not match {SCHEMAS[tag]}:"] + errs if errs else []), doc


def first(docs, tag, pred=lambda d: True):
    for d in docs.get(tag, []):
        if pred(d):
            return d
    raise LookupError(f"no {tag} document for the negative checks")


def negative_checks(validators, docs):
    """Broken variants of valid documents, each of which the schemas must reject."""

    def design_doc(kind):
        return first(docs, "motobalance.design/1", lambda d: d.get("kind") == kind)

    def set_path(doc, path, value):
        d = copy.deepcopy(doc)
        *head, last = path
        target = d
        for p in head:
            target = target[p]
        if value is DELETE:
            del target[last]
        else:
            target[last] = value
        return d

    repro = first(docs, "motobalance.reproduction/1")
    comp = next(i for i, x in enumerate(repro["designs"]) if "printed_poles_observer" in x)
    inferred = next(i for i, x in enumerate(repro["designs"]) if "inferred" in x)
    response = next(iter(repro["designs"][0]["responses"]))
    verdict = first(docs, "motobalance.verdict/1", lambda d: any("monte_carlo" in x for x in d["designs"]))
    mc = next(i for i, x in enumerate(verdict["designs"]) if "monte_carlo" in x)
    robust = first(docs, "motobalance.robust/1", lambda d: any(x["monte_carlo"] for x in d["designs"]))
    sim = first(docs, "motobalance.simulation/1", lambda d: d["excitation"] == "initial")
    model = first(docs, "motobalance.model/1")
    fell = first(docs, "motobalance.run/1", lambda d: d["outcome"] == "fell")
    tele = first(docs, "motobalance.telemetry/1", lambda d: d["scales"]["experiment"] == "none")
    release = first(docs, "motobalance.telemetry/1", lambda d: d["scales"]["experiment"] == "release")
    lqr_ts = first(docs, "motobalance.design/1", lambda d: d.get("kind") == "lqr" and "redesign" in d)
    chapter = first(docs, "motobalance.identified/1")
    cases = [
        ("model without A", model, ["A"], DELETE),
        ("model with a rank as text", model, ["ctrb_rank"], "3"),
        ("model with an unknown key", model, ["extra"], 1),
        ("model with a pole of three parts", model, ["poles", 0], [1.0, 0.0, 0.0]),
        ("robot without V_max", model, ["robot", "V_max"], DELETE),
        ("design with an unknown stability", design_doc("lqr"), ["stability"], "stabl"),
        ("design without responses", design_doc("place"), ["responses"], DELETE),
        ("design with a matrix of texts", design_doc("lqr"), ["K"], [["-1"]]),
        ("design with a key of another kind", design_doc("place"), ["Q"], [[1.0]]),
        ("compensator without printed_poles_variant", design_doc("compensator"), ["printed_poles_variant"],
         DELETE),
        ("kalman without P", design_doc("kalman"), ["P"], DELETE),
        ("redesign with an unknown key", lqr_ts, ["redesign", "gain"], 1),
        ("digital keys without discrete_delay1", lqr_ts, ["discrete_delay1"], DELETE),
        ("initial simulation without x0", sim, ["x0"], DELETE),
        ("simulation with an unknown excitation", sim, ["excitation"], "step"),
        ("settling time as text", repro, ["designs", 0, "responses", response, "settling_time"], "0.5"),
        ("metrics with an unknown key", repro, ["designs", 0, "responses", response, "rise_time"], 0.1),
        ("badly named response", repro, ["designs", 0, "responses", "Impulse theta"],
         repro["designs"][0]["responses"][response]),
        ("design without thesis", repro, ["designs", 0, "thesis"], DELETE),
        ("printed_poles_variant as text", repro, ["designs", comp, "printed_poles_variant"], "true"),
        ("printed_poles_observer without L", repro, ["designs", comp, "printed_poles_observer", "L"], DELETE),
        ("inferred reason as a number", repro, ["designs", inferred, "inferred", "window"], 5),
        ("finding of an unknown kind", repro, ["findings", 0, "kind"], "design.unknown"),
        ("comparison without printed", repro, ["designs", 0, "comparisons", 0, "printed"], DELETE),
        ("verdict with an unknown gains variant", verdict, ["designs", 0, "gains"], "discrete"),
        ("verdict without fall_deg", verdict, ["limits", "fall_deg"], DELETE),
        ("verdict with an unknown outcome", verdict, ["designs", 0, "from_2deg", "outcome"], "upright"),
        ("verdict with a fraction above 1", verdict, ["designs", mc, "monte_carlo", "balanced_fraction"], 1.5),
        ("verdict with an unknown profile", verdict, ["profile"], "real"),
        ("verdict bound without beyond_limit", verdict, ["designs", mc, "monte_carlo", "bound", "beyond_limit"],
         DELETE),
        ("verdict bound above 1", verdict, ["designs", mc, "monte_carlo", "bound", "fraction"], 1.5),
        ("robust bound with a text count", robust, ["designs", 0, "monte_carlo", 0, "bound", "beyond_limit"], "0"),
        ("run without initial_state", fell, ["initial_state"], DELETE),
        ("run that fell without fell_at", fell, ["summary", "fell_at"], None),
        ("run with an unknown outcome", fell, ["outcome"], "upright"),
        ("telemetry without gaps", tele, ["gaps"], DELETE),
        ("telemetry with a sign of 0", tele, ["scales", "tilt_sign"], 0),
        ("telemetry gap without dropped", tele, ["gaps", 0, "dropped"], DELETE),
        ("telemetry with negative missing ticks", tele, ["missing_ticks"], -1),
        ("telemetry of an unknown experiment", release, ["scales", "experiment"], "coast"),
        ("release without catch_mdeg", release, ["scales", "plan", "catch_mdeg"], DELETE),
        ("release with a wheel key", release, ["scales", "plan", "step_mv"], 6000),
        ("plain capture with a plan key", tele, ["scales", "plan", "max_ms"], 2000),
        ("identified chapter without ranking", chapter, ["ranking"], DELETE),
        ("identified group of an unknown status", chapter, ["groups", 0, "status"], "measured"),
        ("identified rank 0", chapter, ["ranking", 0, "identified", "rank"], 0),
    ]
    failures = []
    for name, doc, path, value in cases:
        broken = set_path(doc, path, value)
        if not errors_of(validators, doc["schema"], broken):
            failures.append(f"negative check '{name}': the broken document was accepted")
    return failures, len(cases)


def tags_in_sources(source):
    """Every "motobalance.<name>/<n>" schema tag the program's sources write."""
    found = set()
    for folder in ("src", "include", "apps"):
        for path in (source / folder).rglob("*.[ch]pp"):
            found.update(re.findall(r'"(motobalance\.[a-z_]+/[0-9]+)"', path.read_text()))
    return found


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    cli, source, work = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), pathlib.Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    work = work.resolve()
    validators = make_validators(source / "docs" / "schemas")
    failures = []

    missing = sorted(tags_in_sources(source) - set(SCHEMAS))
    if missing:
        failures.append(f"schema tags written by the sources without a schema here: {', '.join(missing)}")

    run_failures, documents = run_commands(cli, source, work)
    failures += run_failures
    for golden in sorted((source / "tests" / "golden").glob("*/reproduction.json")):
        documents.append((f"golden {golden.parent.name}", golden, "motobalance.reproduction/1"))

    docs = {}
    checked = 0
    for name, path, tag in documents:
        if not path.exists():
            if not run_failures:
                failures.append(f"{name}: {path} was not written")
            continue
        errs, doc = validate(validators, name, path, tag)
        failures += errs
        if doc is not None:
            docs.setdefault(tag, []).append(doc)
            checked += 1
    unused = sorted(set(SCHEMAS) - set(docs))
    if unused and not failures:
        failures.append(f"no document checked against {', '.join(unused)}")

    negatives = 0
    if not failures:
        neg_failures, negatives = negative_checks(validators, docs)
        failures += neg_failures

    for f in failures:
        print(f, file=sys.stderr)
    print(f"JsonSchemas: {checked} documents validated, {negatives} broken documents rejected, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
