"""What ``make derive`` writes for one method, in order: derive, check, analyse, emit.

``method_files`` returns ``{path relative to generated/: text}``; the driver in
``derivations/derive.py`` writes them. Everything is exact until codegen.
"""

from __future__ import annotations

from postint import codegen
from postint.symbolic import analysis
from postint.symbolic.checks import run_checks
from postint.symbolic.methods import derive
from postint.symbolic.records import json_text, scheme_record, scheme_tex


def method_files(definition) -> dict[str, str]:
    """The record (JSON and TeX) and the kernel module (Python and C) of one registry definition."""
    d = derive(definition)
    run_checks(d)  # exact; raises DerivationCheckError before anything is written
    record = scheme_record(d)
    results = analysis.analyse(d)  # accuracy and frequency-domain measures (section 4)
    record.update(results)
    files = {
        f"derived/{d.name}.json": json_text(record),
        f"derived/{d.name}.tex": scheme_tex(d) + analysis.tex(d, results),
    }
    files.update(codegen.method_files(d, record))  # postint_kernels/<name>.py and .c
    return files


def package_files(methods: dict) -> dict[str, str]:
    """Files shared by all methods (the kernel package's ``__init__`` and runtime)."""
    return codegen.package_files(methods)
