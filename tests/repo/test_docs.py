"""docs/ documents the interface the code has: every item of docs/interface.md's checked tables
that is not marked planned exists as documented.

A checked table follows a ``<!-- interface: NAME -->`` marker; its first column names the items
in code spans and its ``status`` column says ``available`` or ``planned``. Planned items are
not asserted. Completeness is checked where the code has a list to compare with: every
registered method has a parameters row, every key of every derived record and every field
of every claim is documented. Whatever any document (the README, every page of docs/) calls
planned, in prose or in a table, must not exist yet: a registered method, a make target, a
command, a path of the repository or a Python name.
"""

from __future__ import annotations

import ast
import functools
import importlib
import importlib.util
import inspect
import json
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
import registry_cases
from repo_paths import ROOT

DOCS = ROOT / "docs"
INTERFACE = DOCS / "interface.md"
REPORT = ROOT / "generated" / "report"
STATUSES = {"available", "planned"}
MARKER = re.compile(r"<!-- interface: ([a-z-]+) -->")
TABLES = ("commands", "derive-options", "report-options", "kernel-package", "kernel-module", "kernel-parameters",
          "record-keys", "report-files", "claim-fields", "claim-statuses", "python-api", "opensees")


def _cells(line: str) -> list[str]:
    inner = line.strip()[1:-1]
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", inner)]


def parse_tables(text: str) -> dict[str, list[dict]]:
    """``{marker name: [row as {header: cell}]}`` for every marked table."""
    out = {}
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = MARKER.search(line)
        if not m:
            continue
        j = i + 1
        block = []
        while j < len(lines) and lines[j].startswith("|"):
            block.append(lines[j])
            j += 1
        assert len(block) >= 3, f"table {m.group(1)}: a header, a separator and rows"
        header = _cells(block[0])
        assert len(set(header)) == len(header), f"table {m.group(1)}: repeated column in {header}"
        rows = [dict(zip(header, _cells(b))) for b in block[2:]]
        out[m.group(1)] = rows
    return out


def spans(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


@pytest.fixture(scope="module")
def tables():
    return parse_tables(INTERFACE.read_text(encoding="utf-8"))


def available(rows):
    return [r for r in rows if r["status"] == "available"]


def first_span(row) -> str:
    (key, cell), *_ = row.items()
    s = spans(cell)
    assert s, f"no code span in the first cell: {row}"
    return s[0]


# ---------------------------------------------------------------- the pages themselves


def test_docs_pages_and_links_exist():
    for page in ("README.md", "interface.md", "adding-a-method.md"):
        assert (DOCS / page).is_file(), page
    for page in DOCS.glob("*.md"):
        for target in re.findall(r"\]\(([^)#]+\.md)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            assert (DOCS / target).is_file(), f"{page.name} links to a missing {target}"


def test_every_checked_table_is_there_with_a_status(tables):
    assert set(tables) == set(TABLES)
    for name, rows in tables.items():
        assert rows, name
        for r in rows:
            assert r.get("status") in STATUSES, (name, r)


def test_repository_points_to_docs_and_its_links_stay_inside():
    """README and Makefile point to docs/; every relative link of the Markdown documents names a
    file of this repository (nothing outside it, which a user of a clone does not have)."""
    import re

    for rel in ("README.md", "Makefile"):
        assert "docs/" in (ROOT / rel).read_text(encoding="utf-8"), rel
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", doc.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+:", target):  # a URL
                continue
            path = (doc.parent / target).resolve()
            assert path.is_relative_to(ROOT) and path.exists(), (doc.name, target)


# ---------------------------------------------------------------- commands


def test_commands_are_make_targets_with_their_variables(tables):
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    for row in available(tables["commands"]):
        (cmd,) = spans(row["command"])
        target = cmd.split()[1]
        assert re.search(rf"^{re.escape(target)}:", makefile, re.M), f"no Makefile target {target}"
        for var in spans(row["variables"]):
            assert f"$({var})" in makefile, f"{cmd}: the Makefile does not pass {var}"


def test_a_forced_report_re_runs_scenes_not_the_derivation():
    """``make report FORCE=1`` passes --force to the scenes only: its derive step re-derives what is
    stale, never everything (a 1.5 s scene must not wait for every method's derivation)."""
    import shutil

    if shutil.which("make") is None:
        pytest.skip("no make")
    out = subprocess.run(["make", "-n", "report", "FORCE=1", "SCENE=fig1"], cwd=ROOT, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    derive = [ln for ln in out.stdout.splitlines() if "-m derivations.derive" in ln]
    report = [ln for ln in out.stdout.splitlines() if "-m postint.report" in ln]
    assert derive and report, out.stdout
    assert not any("--force" in ln for ln in derive), derive
    assert all("--force" in ln and "--scene fig1" in ln for ln in report), report


@pytest.mark.parametrize("table,module", [("derive-options", "derivations.derive"),
                                          ("report-options", "postint.report")])
def test_command_line_options(tables, table, module):
    out = subprocess.run([sys.executable, "-m", module, "--help"], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    for row in available(tables[table]):
        assert re.search(re.escape(first_span(row)) + r"(?![\w-])", out.stdout), (module, row)


# ---------------------------------------------------------------- kernels


def _signature(text: str):
    """``name(args)`` -> (name, ast.arguments)."""
    fn = ast.parse(f"def {text}: pass").body[0]
    return fn.name, fn.args


def check_signature(fn, text: str, method_params=None) -> None:
    """``fn`` has the documented arguments: positional ones in order, keyword-only ones, defaults.

    ``**params`` documents the method's parameters (``method_params``: exactly those extra
    keyword-only arguments) or, without ``method_params``, a ``**kwargs`` of ``fn``."""
    _, args = _signature(text)
    actual = inspect.signature(fn).parameters
    P = inspect.Parameter
    pos = [a.arg for a in args.posonlyargs + args.args]
    assert pos == [n for n, p in actual.items() if p.kind in (P.POSITIONAL_ONLY, P.POSITIONAL_OR_KEYWORD)], text
    for a, d in zip(args.args[len(args.args) - len(args.defaults):], args.defaults):
        assert actual[a.arg].default == ast.literal_eval(d), (text, a.arg)
    for a, d in zip(args.kwonlyargs, args.kw_defaults):
        assert a.arg in actual and actual[a.arg].kind == P.KEYWORD_ONLY, (text, a.arg)
        want = P.empty if d is None else ast.literal_eval(d)
        assert actual[a.arg].default == want, (text, a.arg, actual[a.arg].default)
    extra = [n for n, p in actual.items() if p.kind == P.KEYWORD_ONLY and n not in {a.arg for a in args.kwonlyargs}]
    if args.kwarg is None:
        assert not extra and not any(p.kind == P.VAR_KEYWORD for p in actual.values()), (text, extra)
    elif method_params is not None:
        assert sorted(extra) == sorted(method_params), (text, extra, method_params)
    else:
        assert any(p.kind == P.VAR_KEYWORD for p in actual.values()), text


def test_kernel_package(tables):
    import postint_kernels

    for row in available(tables["kernel-package"]):
        assert hasattr(postint_kernels, first_span(row))
    assert postint_kernels.METHODS == tuple(sorted(registry_cases.names()))


@pytest.mark.parametrize("method", registry_cases.names())
def test_kernel_module_names_and_signatures(tables, method):
    mod = importlib.import_module(f"postint_kernels.{method}")
    for row in available(tables["kernel-module"]):
        text = first_span(row)
        name = text.split("(")[0]
        assert name in mod.__all__ and hasattr(mod, name), (method, name)
        if "(" in text:
            check_signature(getattr(mod, name), text, method_params=list(mod.PARAMS))


def _documented_parameters(cell: str) -> dict[str, float]:
    out = {}
    for s in spans(cell):
        name, _, default = s.partition("=")
        out[name] = float(Fraction(default))
    return out


def test_every_registered_method_has_its_parameters_documented(tables):
    rows = {first_span(r): r for r in tables["kernel-parameters"]}
    for method in registry_cases.names():
        assert method in rows, f"docs/interface.md: no parameters row for the registered method {method!r}"
        assert rows[method]["status"] == "available", method
    for name, row in rows.items():
        if row["status"] != "available":
            continue
        mod = importlib.import_module(f"postint_kernels.{name}")
        assert _documented_parameters(row["parameters"]) == mod.PARAMS, name
        assert mod.PARAMS == registry_cases.defaults(name), name


def test_every_module_s_opensees_integrator_is_documented(tables):
    """The OpenSees table names each registered module once, with its ``OPENSEES`` integrator and arguments."""
    seen = {}
    for row in available(tables["opensees"]):
        for name in spans(row["module"]):
            assert name not in seen, f"docs/interface.md: {name} in two rows of the OpenSees table"
            seen[name] = row
    assert set(seen) == set(registry_cases.names()), sorted(set(registry_cases.names()) ^ set(seen))
    for name, row in seen.items():
        link = importlib.import_module(f"postint_kernels.{name}").OPENSEES
        if row["OpenSees"] == "none":
            assert link is None, name
            continue
        assert link is not None, f"{name}: documented as OpenSees' {row['OpenSees']}, but OPENSEES is None"
        assert spans(row["OpenSees"]) == [link["integrator"]], name
        assert tuple(spans(row["arguments (OpenSees' order)"])) == link["args"], name


# ---------------------------------------------------------------- records


def test_record_keys(tables):
    documented = {k for r in tables["record-keys"] for k in spans(r["key"])}
    scope = {"every record": lambda rec: True, "methods with parameters": lambda rec: bool(rec["parameters"]),
             "records without a closed-form eps": lambda rec: rec["resonance_eps"] is None,
             "methods that have one": lambda rec: bool(rec.get("reparametrisations")),
             "methods with history": lambda rec: any("_" in q for q in rec["states"]),
             "producer `pade`": lambda rec: rec["producer"] == "pade"}
    assert {r["in"] for r in tables["record-keys"]} <= set(scope)
    for method in registry_cases.names():
        rec = registry_cases.record(method)
        required = {k for r in available(tables["record-keys"]) for k in spans(r["key"]) if scope[r["in"]](rec)}
        assert required <= set(rec), (method, sorted(required - set(rec)))
        assert set(rec) <= documented, f"{method}: undocumented record keys {sorted(set(rec) - documented)}"


# ---------------------------------------------------------------- report


def test_claim_statuses_are_the_code_s(tables):
    from postint.report.scene import STATUSES as CODE

    assert {first_span(r) for r in available(tables["claim-statuses"])} == set(CODE)


def test_claim_fields_are_what_claims_validates(tables):
    from postint.report.claims import validate

    rows = available(tables["claim-fields"])
    claim = {first_span(r): "x" for r in rows if r["required"] == "yes"}
    claim.update(id="eq10", status="reproduced")
    validate(claim)  # the documented required fields make a valid claim
    # an optional field with a value of its type: a dict of numbers, or a bool for the flags
    sample = {"diagnostic": False}
    for r in rows:
        if r["required"] == "no":
            validate({**claim, first_span(r): sample.get(first_span(r), {"value": 1.0})})


@pytest.mark.skipif(not (REPORT / "claims.json").exists(), reason="no generated/report (run make report)")
def test_report_files_and_claims_follow_the_docs(tables):
    for row in available(tables["report-files"]):
        name = first_span(row)
        if name == "*.png":
            pngs = [p.name for p in REPORT.glob("*.png")]
            for part in [f"fig{k}" for k in range(1, 7)] + ["work"]:
                assert any(part in p for p in pngs), part
        else:
            assert (REPORT / name).is_file(), name
    fields = {first_span(r): r for r in tables["claim-fields"]}
    statuses = {first_span(r) for r in available(tables["claim-statuses"])}
    required = {f for f, r in fields.items() if r["status"] == "available" and r["required"] == "yes"}
    for c in json.loads((REPORT / "claims.json").read_text()):
        assert set(c) <= set(fields), sorted(set(c) - set(fields))
        assert required <= set(c), (c["id"], sorted(required - set(c)))
        assert c["status"] in statuses, c


# ---------------------------------------------------------------- Python modules


def test_python_modules(tables):
    for row in available(tables["python-api"]):
        module = first_span({"m": row["module"]})
        text = spans(row["function"])[0]
        mod = importlib.import_module(module)
        name = text.split("(")[0]
        assert hasattr(mod, name), (module, name)
        check_signature(getattr(mod, name), text)


# ---------------------------------------------------------------- "planned" and "available" are true

#: the Markdown documents a newcomer reads: the README and every page under docs/
DOCUMENTS = [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]


def _resolves(dotted: str) -> bool:
    """Whether ``a.b.c`` names an importable module or an attribute of one."""
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for name in parts[i:]:
            if not hasattr(obj, name):
                return False
            obj = getattr(obj, name)
        return True
    return False


@functools.cache
def _help(module: str) -> str:
    out = subprocess.run([sys.executable, "-m", module, "--help"], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, (module, out.stderr)
    return out.stdout


def _exists(table: str, row: dict) -> bool:
    """Whether the item of a checked table's row exists in the code (whatever its status says)."""
    import postint_kernels

    name = first_span(row)
    if table == "commands":
        return bool(re.search(rf"^{re.escape(name.split()[1])}:", (ROOT / "Makefile").read_text(), re.M))
    if table in ("derive-options", "report-options"):
        module = {"derive-options": "derivations.derive", "report-options": "postint.report"}[table]
        return bool(re.search(re.escape(name) + r"(?![\w-])", _help(module)))
    if table == "kernel-package":
        return hasattr(postint_kernels, name)
    if table == "kernel-module":
        attr = name.split("(")[0]
        return any(hasattr(importlib.import_module(f"postint_kernels.{m}"), attr) for m in postint_kernels.METHODS)
    if table == "kernel-parameters":
        return name in postint_kernels.METHODS
    if table == "opensees":
        return all(m in postint_kernels.METHODS for m in spans(row["module"]))
    if table == "record-keys":
        return any(k in registry_cases.record(m) for m in registry_cases.names() for k in spans(row["key"]))
    if table == "report-files":
        return (name == "*.png" and any(REPORT.glob("*.png"))) or (REPORT / name).is_file()
    if table == "claim-fields":
        claims = json.loads((REPORT / "claims.json").read_text()) if (REPORT / "claims.json").exists() else []
        return any(name in c for c in claims)
    if table == "claim-statuses":
        from postint.report.scene import STATUSES as CODE

        return name in CODE
    if table == "python-api":
        return _resolves(f"{first_span({'m': row['module']})}.{spans(row['function'])[0].split('(')[0]}")
    raise AssertionError(f"no existence check for table {table!r}")


def test_nothing_marked_planned_exists(tables):
    """A row marked planned names something the code does not have yet (else it is available)."""
    built = [(name, first_span(r)) for name, rows in tables.items() for r in rows
             if r["status"] == "planned" and _exists(name, r)]
    assert not built, f"docs/interface.md marks these planned, but they exist: {built}"


def test_every_table_row_marked_available_exists(tables):
    """The converse, for every table at once (the tests above also check signatures and values)."""
    absent = [(name, first_span(r)) for name, rows in tables.items() for r in available(rows) if not _exists(name, r)]
    assert not absent, f"docs/interface.md marks these available, but they do not exist: {absent}"


def _paragraphs(text: str):
    """The prose paragraphs of a Markdown text (code blocks and tables left out), with their first line."""
    para, start, fence = [], 0, False
    for i, line in enumerate(text.splitlines() + [""], 1):
        if line.startswith("```"):
            fence = not fence
            continue
        if fence or line.startswith("|"):
            continue
        if line.strip():
            if not para:
                start = i
            para.append(line)
        elif para:
            yield start, " ".join(para)
            para = []


_DOTTED = re.compile(r"^(postint|postint_kernels|derivations)(\.[A-Za-z_]\w*)+$|^(postint|postint_kernels)$")


def test_prose_planned_and_available_are_true():
    """Prose that calls a Python name (a code span such as `postint.design`) planned must not find it
    importable; prose that calls it available must. A newcomer believes either word."""
    wrong = []
    for doc in DOCUMENTS:
        for line, para in _paragraphs(doc.read_text(encoding="utf-8")):
            for sentence in re.split(r"(?<=[.;:])\s+", para):
                words = set(re.findall(r"[a-z]+", sentence.lower()))
                names = [s for s in spans(sentence) if _DOTTED.match(s)]
                if "planned" in words:
                    wrong += [(doc.name, line, n, "planned, but exists") for n in names if _resolves(n)]
                if "available" in words:
                    wrong += [(doc.name, line, n, "available, but missing") for n in names if not _resolves(n)]
    assert not wrong, wrong


def test_prose_check_catches_a_planned_module_that_exists(tmp_path):
    """The check above is not vacuous: the sentence it would have caught before is caught."""
    sentence = "the public Python modules (`postint.mdof`, and the planned `postint.design`, `postint.advise`)"
    names = [s for s in spans(sentence) if _DOTTED.match(s)]
    assert [n for n in names if _resolves(n)] == ["postint.mdof", "postint.design", "postint.advise"]
    assert not _resolves("postint.no_such_module") and not _resolves("postint.mdof.no_such_function")



# ---------------------------------------------------------------- "planned" that exists, of every kind


def _make_targets() -> set[str]:
    return set(re.findall(r"^([A-Za-z][\w.-]*):", (ROOT / "Makefile").read_text(encoding="utf-8"), re.M))


def _cli_commands() -> set[str]:
    from postint.cli import COMMANDS

    return set(COMMANDS)


#: a code span that names a path of the repository: it starts with one of its top-level folders
_PATH = re.compile(r"^(src|docs|tests|derivations|generated|\.ci)/[\w./-]*$")


def thing_exists(span: str) -> bool | None:
    """Whether a code span names something the repository has: a registered method (`pade_33`),
    a make target (`make card`, `make report SCENE=fig3`), a module run by `python -m`, a
    subcommand of the `postint` command, a path (`src/postint/numeric/direct/`) or a Python
    name (`postint.mdof`); None where the span names none of these kinds (a formula, a value)."""
    words = span.split()
    if not words:
        return None
    if words[0] == "make" and len(words) > 1:
        return words[1] in _make_targets()
    if words[:2] == ["python", "-m"] and len(words) > 2:
        return importlib.util.find_spec(words[2]) is not None if _DOTTED.match(words[2]) else None
    if words[0] == "postint" and len(words) > 1 and not words[1].startswith("-"):
        return words[1] in _cli_commands()
    if len(words) > 1:
        return None
    if _PATH.match(span):
        return (ROOT / span).exists()
    if _DOTTED.match(span):
        return _resolves(span)
    if re.fullmatch(r"[a-z][a-z0-9_]*", span) and span in registry_cases.names():
        return True
    return None


def _table_rows(text: str):
    """``(line, cells)`` of every Markdown table row of a text (separator rows left out)."""
    for i, line in enumerate(text.splitlines(), 1):
        if line.startswith("|") and not re.fullmatch(r"[|\s:-]+", line):
            yield i, _cells(line)


def stale_planned(text: str) -> list[tuple[int, str]]:
    """``(line, span)`` of everything a text calls planned that exists: in prose, any span of a
    sentence that says "planned"; in a table, the item (the first cell's first span) of a row
    with a cell "planned"."""
    out = []
    for line, para in _paragraphs(text):
        for sentence in re.split(r"(?<=[.;:])\s+", para):
            if "planned" in re.findall(r"[a-z]+", sentence.lower()):
                out += [(line, s) for s in spans(sentence) if thing_exists(s)]
    for line, cells in _table_rows(text):
        if "planned" in (c.strip("*_ ").lower() for c in cells[1:]):
            item = spans(cells[0])[:1]
            out += [(line, s) for s in item if thing_exists(s)]
    return out


def test_nothing_a_document_calls_planned_exists():
    """Neither prose nor any table of the README and docs/ calls planned a registered method, a make
    target, a command, a path or a Python name that exists (docs/interface.md's checked tables are
    tested row by row above; this reads every document, and the tables that carry no marker)."""
    stale = [(doc.relative_to(ROOT).as_posix(), line, s) for doc in DOCUMENTS
             for line, s in stale_planned(doc.read_text(encoding="utf-8"))]
    assert not stale, f"called planned, but they exist: {stale}"


@pytest.mark.parametrize("text,caught", [
    ("The [5/5] step `pade_44` is planned.", ["pade_44"]),
    ("A `make lint` target is planned; `make card` is not there.", ["make lint"]),
    ("`postint card` (planned) writes a card.", ["postint card"]),
    ("The solver moves to `src/postint/numeric/direct/` (planned).", ["src/postint/numeric/direct/"]),
    ("The planned `postint.numeric.direct.solver` module.", ["postint.numeric.direct.solver"]),
    ("| `pade_33` | none | the [3/3] step | planned |", ["pade_33"]),
    ("| `pade_66` | none | the [6/6] step | planned |", []),
    ("The [6/6] step `pade_66` and `python -m postint.nowhere` are planned.", []),
    ("`pade_44` is available; a `make card` target is planned.", []),
])
def test_the_planned_check_catches_each_kind(text, caught):
    """The check is not vacuous: a stale "planned" of each kind is caught, a true one is not."""
    assert [s for _, s in stale_planned(text)] == caught


# ---------------------------------------------------------------- code blocks run as shown


def code_blocks(path: Path) -> list[tuple[int, str, str]]:
    """``(line, language, code)`` of every fenced block of a Markdown file."""
    out, lang, start, body = [], None, 0, []
    for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if lang is None and line.startswith("```"):
            lang, start, body = line[3:].strip() or "text", i, []
        elif lang is not None and line.startswith("```"):
            out.append((start, lang, "\n".join(body) + "\n"))
            lang = None
        elif lang is not None:
            body.append(line)
    assert lang is None, f"{path.name}: a code block opened at line {start} is not closed"
    return out


def is_fragment(code: str) -> bool:
    """A block that says so on its first line (``# fragment: why``) is part of something larger."""
    first = next((ln for ln in code.splitlines() if ln.strip()), "")
    return first.strip().lower().startswith("# fragment")


PYTHON_BLOCKS = [pytest.param(doc, line, code, id=f"{doc.relative_to(ROOT)}:{line}")
                 for doc in DOCUMENTS for line, lang, code in code_blocks(doc)
                 if lang.split()[0] in ("python", "py") and not is_fragment(code)]
SHELL_BLOCKS = [pytest.param(doc, line, code, id=f"{doc.relative_to(ROOT)}:{line}")
                for doc in DOCUMENTS for line, lang, code in code_blocks(doc) if lang.split()[0] in ("sh", "bash", "shell")]


def test_every_code_block_is_python_or_shell_and_complete_ones_are_found():
    for doc in DOCUMENTS:
        for line, lang, _code in code_blocks(doc):
            assert lang.split()[0] in ("python", "py", "sh", "bash", "shell", "text"), (doc.name, line, lang)
    assert PYTHON_BLOCKS and SHELL_BLOCKS


@pytest.mark.parametrize("doc,line,code", PYTHON_BLOCKS)
def test_python_block_runs_as_shown(doc, line, code, tmp_path):
    """A complete Python block of the README or docs/ runs in a fresh interpreter, as a reader would
    paste it at the repository's root: here a folder that links to the root's entries, so that what
    a block writes (a card's folder) stays out of the checkout."""
    for entry in ROOT.iterdir():
        if entry.name not in (".git", ".venv"):
            (tmp_path / entry.name).symlink_to(entry)
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, f"{doc.relative_to(ROOT)}:{line} does not run as shown:\n{out.stderr[-3000:]}"


def _command_lines(code: str):
    for ln in code.replace("\\\n", " ").splitlines():
        ln = ln.split(" #", 1)[0].strip()
        if ln and not ln.startswith("#"):
            yield ln


@pytest.mark.parametrize("doc,line,code", SHELL_BLOCKS)
def test_shell_block_names_real_commands(doc, line, code):
    """Every command of a shell block exists as written: a Makefile target with the variables it
    passes, or ``python -m MODULE`` with options its ``--help`` lists (the commands themselves are
    run by the tests of each command; many take minutes)."""
    import shlex

    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    where = f"{doc.relative_to(ROOT)}:{line}"
    for ln in _command_lines(code):
        words = shlex.split(ln)
        if words[0] == "make":
            for w in words[1:]:
                if "=" in w:
                    assert f"$({w.split('=')[0]})" in makefile, (where, ln, w)
                else:
                    assert re.search(rf"^{re.escape(w)}:", makefile, re.M), (where, ln, f"no target {w}")
        elif words[:2] == ["python", "-m"]:
            helptext = _help(words[2])
            for w in words[3:]:
                if w.startswith("--"):
                    assert re.search(re.escape(w.split("=")[0]) + r"(?![\w-])", helptext), (where, ln, w)
        elif words[0] == "postint":  # the console script: postint.cli, its subcommand's --help
            sub = [w for w in words[1:2] if not w.startswith("-")]
            out = subprocess.run([sys.executable, "-m", "postint.cli", *sub, "--help"], cwd=ROOT, capture_output=True,
                                 text=True, timeout=120)
            assert out.returncode == 0, (where, ln, out.stderr)
            for w in words[2:]:
                if w.startswith("--"):
                    assert re.search(re.escape(w.split("=")[0]) + r"(?![\w-])", out.stdout), (where, ln, w)
        elif words[0] == "pip":
            continue
        else:
            raise AssertionError(f"{where}: unknown command {ln!r} (make, python -m, postint or pip)")
