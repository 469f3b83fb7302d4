"""``glidecli claims``: every quantitative statement of the report, computed and judged.

One module per section of the report holds its claims: the quoted statement, the analysis that
computes the numbers behind it (from the solver, with the figure parameters of the spec) and
the verdict (holds, holds with a stated condition, or does not hold), together.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import import_module
from typing import TYPE_CHECKING, Any

from .. import SECTION_MODULES

if TYPE_CHECKING:
    from ..spec import FigureSpec, Spec

HOLDS, CONDITIONAL, FAILS = "holds", "holds with a condition", "does not hold"


@dataclass(frozen=True)
class Finding:
    computed: str
    verdict: str
    condition: str = ""


@dataclass(frozen=True)
class Claim:
    key: str
    section: str
    statement: str          # the report's words
    evaluate: Callable[[Spec], Finding]        # (spec) -> Finding


def fig_params(spec: Spec, number: int) -> FigureSpec:
    """The validated FigureSpec of figure ``number`` (:func:`glidecli.checks.validated_figure`,
    as every command validates it)."""
    from ..checks import validated_figure

    return validated_figure(spec, number)


def check_inputs(spec: Spec, number: int) -> Any:
    """The validation inputs of figure ``number``'s check (the frozen value
    its check declares, :func:`glidecli.checks.checked`), validated as verify validates them."""
    from ..checks import checked

    return checked(fig_params(spec, number)).inputs


def all_claims() -> list[Claim]:
    """Every claim, in the order of the report's sections."""
    return [c for name in SECTION_MODULES
            for c in import_module(f"glidecli.statements.{name}").CLAIMS]


def evaluate_all(spec: Spec, on_done: Callable[[Claim], object] | None = None,
                 skipped: list[Claim] | None = None) -> list[tuple[Claim, Finding]]:
    """[(Claim, Finding)] for every claim whose figures the spec declares; the others are
    appended to ``skipped`` (a list) when given.  ``on_done(claim)`` after each (progress)."""
    from ..spec import UndeclaredFigure

    results = []
    for claim in all_claims():
        try:
            results.append((claim, claim.evaluate(spec)))
        except UndeclaredFigure:
            if skipped is not None:
                skipped.append(claim)
        if on_done:
            on_done(claim)
    return results


CSV_HEAD = ("claim", "section", "statement", "computed", "verdict", "condition")
MARKDOWN_HEAD = ("claim", "Sec.", "the report says", "computed", "verdict", "condition")


def render(results: Sequence[tuple[Claim, Finding]], fmt: str = "text",
           width: int | None = None) -> str:
    """The claims table as text, markdown or CSV (the last two by :mod:`glidecli.writers.tables`,
    its escaping and dialect); the text on lines of at most ``width`` characters when given (a
    terminal's: wrapped at spaces by :func:`glidecli.writers.tables.wrap`, each claim's
    continuation lines indented)."""
    from ..writers import tables

    if fmt == "csv":
        return tables.csv_text(CSV_HEAD, [(c.key, c.section, c.statement, f.computed, f.verdict,
                                           f.condition) for c, f in results])
    if fmt == "markdown":
        return tables.markdown(MARKDOWN_HEAD, [(c.key, c.section, f"“{c.statement}”", f.computed,
                                                f.verdict, f.condition) for c, f in results])
    lines: list[str] = []
    for c, f in results:
        claim = [(f"[{f.verdict}] {c.key} (Sec. {c.section}): \"{c.statement}\"", "    "),
                 (f"    computed: {f.computed}", "      ")]
        if f.condition:
            claim.append((f"    condition: {f.condition}", "      "))
        for line, indent in claim:
            lines += [line] if width is None else tables.wrap(line, width, indent)
    return "\n".join(lines) + "\n"
