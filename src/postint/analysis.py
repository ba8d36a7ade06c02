"""Accuracy and frequency-domain analysis of a derived scheme (issue 3).

Placeholder until issue 3 lands: ``analyse`` returns the record keys of
CONTRACT.md beyond A, B and samples; ``tex`` their LaTeX.
"""

from __future__ import annotations


def analyse(d) -> dict:
    return {}


def tex(d, results: dict) -> str:
    return ""
