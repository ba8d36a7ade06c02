"""What ``make derive`` writes for one method, in order: derive, check, analyse, emit.

``method_files`` returns ``{path relative to generated/: text}``; the driver in
``derivations/derive.py`` writes them. Everything is exact until codegen.
"""

from __future__ import annotations

from . import analysis, codegen
from .checks import run_checks
from .records import json_text, scheme_record, scheme_tex
from .schemes import Scheme, derive


def method_files(scheme: Scheme) -> dict[str, str]:
    d = derive(scheme)
    run_checks(d)  # exact; raises DerivationCheckError before anything is written
    record = scheme_record(d)
    results = analysis.analyse(d)  # issue 3: accuracy and frequency-domain measures
    record.update(results)
    files = {
        f"derived/{d.name}.json": json_text(record),
        f"derived/{d.name}.tex": scheme_tex(d) + analysis.tex(d, results),
    }
    files.update(codegen.method_files(d, record))  # issue 4: postint_kernels/<name>.py
    return files


def package_files(methods: dict) -> dict[str, str]:
    """Files shared by all methods (the kernel package's ``__init__`` and runtime)."""
    return codegen.package_files(methods)
