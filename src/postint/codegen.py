"""Codegen of the kernel package ``postint_kernels`` (issue 4).

Placeholder until issue 4 lands.
"""

from __future__ import annotations


def method_files(d, record: dict) -> dict[str, str]:
    return {}


def package_files(methods: dict) -> dict[str, str]:
    return {}
