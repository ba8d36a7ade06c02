"""The report's pages: an index (REPORT.md), one page per part, the claims in full.

Assembled only from stored scene results (never by running anything), in
scene order; the same stored results give the same bytes.

- ``REPORT.md``: the headline counts, the parts with their sections, the paper's
  figures, and one line per claim (its status and the first sentence of its
  evidence), each linking to its full entry;
- one page per part (:data:`PARTS`: the paper, the methods, the design space,
  structures, advice): each scene's provenance, tables, figures and files, and
  the claims it makes;
- ``claims.md``: every claim with its evidence, criterion, negative control and
  check, as paragraphs (a table cell of 2,000 characters reads as nobody's);
- ``errata`` are on the paper's page.

A scene belongs to the part of its module (:data:`PART_OF_MODULE`); a scene of a
module not listed there goes to the methods.
"""

from __future__ import annotations

import re
from pathlib import Path

from postint.presentation.markdown import cell, inline, table
from postint.report.claims import checks, diagnostic, missing

TITLE = 'Reproduction of "Spurious resonances in numerical time integration methods for linear dynamics"'

_BADGE = {"reproduced": "reproduced", "interpreted": "interpreted", "erratum": "ERRATUM",
          "not-reproduced": "NOT REPRODUCED"}

def _badge(c: dict) -> str:
    """A claim's status as printed; a claim met but not diagnostic of the method says so."""
    b = _BADGE[c["status"]]
    if c["status"] in ("reproduced", "interpreted") and not diagnostic(c):
        b += " (not diagnostic)"
    return b


#: the parts: (page stem, title, what it holds)
PARTS = (
    ("paper", "The paper", "its equations, Tables 1 and 2, Figures 1-6 and section 5, each against the derivation; "
     "the errata of the paper's text as supplied"),
    ("methods", "The methods", "every registered method beside the paper's: the methods table, stability, dissipation, "
     "stiff and extreme cases, error against run time"),
    ("design", "The design space", "interpolants x quadrature rules: the grid of members and the families' exact answers"),
    ("structures", "Structures", "direct integration of structures with non-proportional damping: cost per step"),
    ("advice", "Advice", "the choice of method and step for a structure and its load, validated by simulation"),
)
DEFAULT_PART = "methods"

#: the part of each scene module, by its name under postint.report.scenes (a package of scenes: the package's)
PART_OF_MODULE = {
    "equations": "paper", "frequency": "paper", "section5": "paper", "printed": "paper",
    "methods": "methods", "stability": "methods", "dissipative": "methods", "stiff": "methods",
    "work_precision": "methods", "pade": "methods",
    "design_space": "design", "design_families": "design",
    "direct": "structures",
    "advise": "advice",
}

#: the page of the claims in full
CLAIMS_PAGE = "claims.md"

#: characters of a claim's evidence shown on the index
SUMMARY_CHARS = 180

#: a scene's table with more rows, or characters, than these is folded into a <details> block on its page
FOLD_ROWS, FOLD_CHARS = 20, 12000


def part_of(scene) -> str:
    """The page stem of the part a scene belongs to: its module's, or for a module inside a package
    of scenes (``postint.report.scenes.section5.figures``) that package's."""
    module = scene.module
    inside = module.removeprefix("postint.report.scenes.")
    stem = inside.split(".", 1)[0] if inside != module else module.rsplit(".", 1)[-1]
    return PART_OF_MODULE.get(stem, DEFAULT_PART)


def page_names() -> list[str]:
    """Every page the report writes besides ``REPORT.md``, in order."""
    return [f"{stem}.md" for stem, _, _ in PARTS] + [CLAIMS_PAGE]


def pages(scenes: list, stored: dict, claims: list[dict], errata: list, problems: list[str]) -> dict[str, str]:
    """``{file name: text}`` of every page: ``REPORT.md``, the parts' pages and ``claims.md``.

    Parameters
    ----------
    scenes : every known Scene, in report order.
    stored : scene name -> stored result (scenes never run are absent).
    claims : the collected claims (:func:`postint.report.claims.collect`), each with its ``scene``
        known through ``stored``.
    errata : ``postint.reference.errata.ERRATA`` entries.
    problems : messages to show at the top (failed scenes, duplicate ids).
    """
    home = _claim_homes(scenes, stored)
    out = {"REPORT.md": index_md(scenes, stored, claims, errata, problems, home)}
    for stem, title, what in PARTS:
        out[f"{stem}.md"] = part_md(stem, title, what, scenes, stored, claims, errata, home)
    out[CLAIMS_PAGE] = claims_md(claims, scenes, home)
    return out


def report_md(scenes: list, stored: dict, claims: list[dict], errata: list, problems: list[str]) -> str:
    """The text of REPORT.md (the index; :func:`pages` gives every page)."""
    return index_md(scenes, stored, claims, errata, problems, _claim_homes(scenes, stored))


def all_text(out_dir: Path) -> str:
    """The text of REPORT.md and of every page beside it, in order (for readers that search the whole report)."""
    out_dir = Path(out_dir)
    parts = []
    for name in ["REPORT.md", *page_names()]:
        p = out_dir / name
        if p.exists():
            parts.append(p.read_text(encoding="utf-8"))
    return "\n".join(parts)


# ---------------------------------------------------------------- the index


def _headline(claims: list[dict]) -> str:
    counts = {s: sum(c["status"] == s for c in claims) for s in _BADGE}
    groups = checks(claims)
    # a claim whose check is another claim's counts once: the verdicts rest on the distinct checks behind them
    met = [c for c in claims if c["status"] in ("reproduced", "interpreted")]
    held = {c["check"] for c in met if diagnostic(c)}
    # a claim met by another method as well holds, but its check cannot tell the method apart: counted apart
    weak = [c for c in met if not diagnostic(c)]
    weak_txt = ""
    if weak:
        weak_checks = {c["check"] for c in weak} - held
        weak_txt = (f"; {len(weak)} of the claims met are not diagnostic of the method (another method meets their "
                    f"criterion too: {', '.join(c['id'] for c in weak)}) and rest on {len(weak_checks)} further "
                    "checks, not counted above")
    n_met = counts["reproduced"] + counts["interpreted"]
    return (f"**{len(claims)} claims resting on {len(groups)} distinct checks; the {n_met - len(weak)} reproduced and "
            f"interpreted claims diagnostic of the method rest on {len(held)} of them: {counts['reproduced']} "
            f"reproduced, {counts['interpreted']} interpreted (reproduced under a stated reading of an ambiguous "
            f"sentence), {counts['erratum']} errata (the paper's text as supplied is wrong there), "
            f"{counts['not-reproduced']} not reproduced{weak_txt}.**")


def index_md(scenes, stored, claims, errata, problems, home) -> str:
    out = [f"# {TITLE}", ""]
    out.append(
        "Written by `make report` from the generated kernels (`postint_kernels`) and the derived "
        "records (`generated/derived/`); every number is recomputed, none is copied from the paper "
        "except in the columns labelled *paper*. Machine-readable: [`claims.json`](claims.json)."
    )
    out += ["", _headline(claims), ""]
    shared = {k: v for k, v in checks(claims).items() if len(v) > 1}
    if shared:
        out.append("Claims resting on the same measurement count as one check: "
                   + "; ".join(f"`{k}` ({', '.join(v)})" for k, v in sorted(shared.items())) + ".")
        out.append("")
    if problems:
        out.append("> **Problems in this run:**")
        out += [f"> - {cell(p)}" for p in problems]
        out.append("")
    gaps = missing(claims)
    if gaps:
        out += [f"> Items without a claim yet: {', '.join(gaps)}", ""]

    out += ["## Parts", ""]
    for stem, title, what in PARTS:
        mine = [sc for sc in scenes if part_of(sc) == stem]
        n = sum(1 for c in claims if home.get(c["id"], DEFAULT_PART) == stem)
        count = f" ({n} claim{'s' if n != 1 else ''})" if n else ""
        out.append(f"- **[{title}]({stem}.md)**{count}: {what}.")
        if mine:
            out.append("  " + " · ".join(f"[{sc.title}]({stem}.md#{_anchor(sc.title)})" for sc in mine))
    out.append(f"- **[The claims in full]({CLAIMS_PAGE})**: each claim's evidence, criterion (what would make it "
               "fail) and negative control (the same criterion on a case where the claim should not hold, which "
               "must fail there).")
    if errata:
        out.append(f"- **[Errata](paper.md#errata)**: {len(errata)} corrections of the paper's text as supplied "
                   f"({', '.join(e.id for e in errata)}).")
    out.append("")

    figures = _paper_figures(scenes, stored)
    if figures:
        out += ["## The paper's figures, recomputed", ""]
        out.append("| " + " | ".join(f"Figure {n}" for n, _ in figures) + " |")
        out.append("|" + "---|" * len(figures))
        out.append("| " + " | ".join(f'<a href="paper.md#{_anchor(t)}"><img src="{s}.png" width="150" alt="{s}"></a>'
                                     for _, (s, t) in figures) + " |")
        out.append("")

    out += ["## Claims", ""]
    out.append(f"One line each; the id links to the claim in full ([{CLAIMS_PAGE}]({CLAIMS_PAGE})), the part to "
               "its section.")
    out.append("")
    titles = {stem: title for stem, title, _ in PARTS}
    rows = []
    for c in claims:
        stem = home.get(c["id"], DEFAULT_PART)
        rows.append([f"[`{c['id']}`]({CLAIMS_PAGE}#{_claim_anchor(c['id'])})", _badge(c),
                     f"[{titles[stem]}]({stem}.md)", summary(c["detail"])])
    out.append(_raw_table(["claim", "status", "part", "evidence (first sentence)"], rows))
    return _end(out)


def summary(text: str, limit: int = SUMMARY_CHARS) -> str:
    """The first sentence of a claim's evidence, at most ``limit`` characters (cut at a word), one line."""
    flat = " ".join(str(text).split())
    first = flat
    for m in re.finditer(r"(?<=[.;])\s(?=[A-Z`])", flat):
        if not _ABBREVIATION.search(flat[: m.start()]):
            first = flat[: m.start()]
            break
    if len(first) > limit:
        first = first[:limit].rsplit(" ", 1)[0].rstrip(",;:") + " ..."
    if first.count("$") % 2:  # a cut through math: leave the math out
        first = first[: first.rfind("$")].rstrip() + " ..."
    return first


#: words whose full stop does not end a sentence
_ABBREVIATION = re.compile(r"(?:\b(?:eqs?|Eqs?|figs?|Figs?|e\.g|i\.e|cf|vs|no|No|ca|resp))\.$")


def _paper_figures(scenes, stored) -> list:
    """``[(n, (stem, scene title))]`` for the figures whose stems start with ``fig1`` ... ``fig6``."""
    found = {}
    for sc in scenes:
        res = stored.get(sc.name)
        for stem in (res or {}).get("figures", []):
            m = re.match(r"fig([1-6])(?!\d)", stem)
            if m and int(m.group(1)) not in found:
                found[int(m.group(1))] = (stem, sc.title)
    return sorted(found.items())


# ---------------------------------------------------------------- a part's page


def part_md(stem, title, what, scenes, stored, claims, errata, home) -> str:
    mine = [sc for sc in scenes if part_of(sc) == stem]
    out = [f"# {title}", "", f"[Index](REPORT.md) · part of the {TITLE[:1].lower() + TITLE[1:]}.", "",
           f"{what[:1].upper() + what[1:]}.", ""]
    if mine or (stem == "paper" and errata):
        out += ["Contents: " + " · ".join(
            [f"[{sc.title}](#{_anchor(sc.title)})" for sc in mine]
            + (["[Errata](#errata)"] if stem == "paper" and errata else [])), ""]
    if not mine:
        out += ["*No scene of this part has run.*", ""]
    for sc in mine:
        out += section_md(sc, stored.get(sc.name), claims)
    if stem == "paper":
        out += ["## Errata", ""]
        if errata:
            out.append("Where the paper's text as supplied is wrong (a slip of the print and one of the text rendering "
                       "read alike: the evidence says what is right, not where the slip arose). Each correction is "
                       "established by a check independent of the derivation it is compared with.")
            out.append("")
            out.append(table(["erratum", "item", "printed", "correct", "evidence"],
                             [[e.id, e.item, e.printed, e.correct, e.evidence] for e in errata]))
        else:
            out += ["None found.", ""]
    return _end(out)


def section_md(sc, res: dict | None, claims: list[dict], link_claims: str = CLAIMS_PAGE, *,
               local: bool = False) -> list[str]:
    """The lines of one scene's section: provenance, tables, figures, files, its claims."""
    out = [f"## {sc.title}", ""]
    if res is None:
        return out + [f"*Scene `{sc.name}` has not run yet (`make report SCENE={sc.name}`).*", ""]
    out += [provenance_line(sc, res, local=local), ""]
    for heading, md in res.get("tables", []):
        out += [f"### {heading}", ""]
        rows = sum(1 for ln in md.splitlines() if ln.startswith("|")) - 2
        if rows > FOLD_ROWS or len(md) > FOLD_CHARS:  # folded: the page stays readable, the table a click away
            out += ["<details>", f"<summary>{max(rows, 0)} rows (click to show)</summary>", "",
                    md.rstrip("\n"), "", "</details>", ""]
        else:
            out += [md.rstrip("\n"), ""]
    captions = res.get("captions", {})
    for stem in res.get("figures", []):
        out += [f"![{stem}]({stem}.png)", ""]
        if stem in captions:
            out += [f"*{inline(captions[stem])}*", ""]
    files = res.get("files", [])
    if files:
        out += ["Data: " + ", ".join(f"[`{f}`]({f})" for f in files), ""]
    ids = [c["id"] for c in res.get("claims", [])]
    if ids:
        status = {c["id"]: c["status"] for c in claims}
        status.update({c["id"]: c["status"] for c in res.get("claims", []) if c["id"] not in status})
        out += ["Claims: " + ", ".join(f"[`{i}`]({link_claims}#{_claim_anchor(i)}) ({_BADGE[status[i]]})"
                                       for i in ids), ""]
    out += [f"<sub>scene `{sc.name}`, inputs `{res.get('inputs', '')[:12]}`</sub>", ""]
    return out


# ---------------------------------------------------------------- the claims in full


def claims_md(claims: list[dict], scenes, home) -> str:
    titles = {stem: title for stem, title, _ in PARTS}
    out = ["# The claims in full", "", "[Index](REPORT.md)", "",
           "Each claim states its evidence (what was compared, with the measured numbers), its criterion (what "
           "would make it fail) and its negative control: the same criterion applied to a method or case where the "
           "claim should not hold, which must fail there. Claims sharing a check rest on one measurement.", ""]
    for c in claims:
        stem = home.get(c["id"], DEFAULT_PART)
        out += [f"## {c['id']}", "", f"**{_badge(c)}** · [{titles[stem]}]({stem}.md) · check "
                f"`{c.get('check', c['id'])}`", ""]
        out += [f"**Evidence.** {_para(c['detail'])}", ""]
        if c.get("criterion"):
            out += [f"**Criterion.** {_para(c['criterion'])}", ""]
        if c.get("control"):
            out += [f"**Negative control.** {_para(c['control'])}", ""]
    return _end(out)


def _para(text) -> str:
    """A paragraph of running text: :func:`inline`, its line breaks kept as Markdown line breaks."""
    return inline(text).replace("\n", "  \n")


# ---------------------------------------------------------------- shared


def _claim_homes(scenes, stored) -> dict[str, str]:
    """claim id -> the page stem of the part whose scene made it."""
    out = {}
    for sc in scenes:
        for c in (stored.get(sc.name) or {}).get("claims", []):
            out.setdefault(c["id"], part_of(sc))
    return out


def _raw_table(header: list[str], rows: list[list[str]]) -> str:
    """A table whose cells are Markdown already (links): only ``|`` and newlines are escaped."""
    esc = lambda t: str(t).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(esc(c) if i else c for i, c in enumerate(row)) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _end(lines: list[str]) -> str:
    return "\n".join(lines).rstrip("\n") + "\n"


def provenance_line(scene, res: dict, *, local: bool = False) -> str:
    """Where and when the numbers of a scene's section were measured, from its stored provenance
    (``local``: a measurement of this machine in ``local/``, not the reference machine's)."""
    prov = res.get("provenance")
    verb = "Measured" if scene.machine_dependent else "Computed"
    if not prov:
        return (f"> {verb} on a machine not recorded (a result stored before provenance was kept; "
                f"`make report SCENE={scene.name} FORCE=1` re-runs it here).")
    m, v = prov.get("machine", {}), prov.get("versions", {})
    libs = ", ".join(f"{name} {v[key]}" for key, name in _LIBRARY_NAMES if v.get(key))
    backend = {"c": "C", "numpy": "numpy"}.get(m.get("kernel_backend", ""), m.get("kernel_backend", "?"))
    compiler = f" ({m['compiler']})" if backend == "C" and m.get("compiler") else ""
    where = (f"> {verb} on {m.get('cpu', '?')}, {m.get('cores', '?')} cores ({m.get('arch', '?')}, "
             f"{m.get('system', '?')}), {prov.get('date', '?')}; {libs}; kernels on the {backend} backend{compiler}.")
    if scene.machine_dependent:
        start, end = prov.get("load_average"), prov.get("load_average_end")
        if start is not None and end is not None:
            where += f" Load average (1 min) {start:g} at the start, {end:g} at the end, on {m.get('cores', '?')} cores."
        where += (" Wall times: re-measured when the machine changes; this machine's, not committed." if local else
                  " Wall times: re-measured when the machine changes; these are the reference machine's, a run "
                  "elsewhere writes its own to `local/` (not committed).")
    return inline(where.replace("\n", " "))


#: stored version keys and how the provenance line names them
_LIBRARY_NAMES = (("python", "Python"), ("numpy", "numpy"), ("scipy", "scipy"), ("sympy", "SymPy"),
                  ("mpmath", "mpmath"), ("matplotlib", "matplotlib"))


def _anchor(title: str) -> str:
    """GitHub's heading anchor: lower case, spaces to '-', punctuation dropped."""
    keep = []
    for ch in title.lower():
        if ch.isalnum() or ch in "-_":
            keep.append(ch)
        elif ch == " ":
            keep.append("-")
    return "".join(keep)


def _claim_anchor(cid: str) -> str:
    return _anchor(cid)
