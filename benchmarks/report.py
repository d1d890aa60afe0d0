"""Rows of benchmark figures and their plain-text printing (shared by every benchmark)."""

from __future__ import annotations


def row(figure: str, value, unit: str = "", target: str = "", met: bool | None = None) -> dict:
    """One figure: ``value`` in ``unit`` against ``target`` (``met`` None: for information)."""
    return {"figure": figure, "value": value, "unit": unit, "target": target, "met": met}


def format_value(value) -> str:
    """Four significant digits for floats, anything else as it is."""
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def print_rows(rows: list[dict]) -> None:
    """Print ``rows`` as an aligned text table with the target and whether it was met."""
    width = max(len(r["figure"]) for r in rows)
    for r in rows:
        met = {True: "met", False: "NOT MET", None: "for information"}[r.get("met")]
        target = f"target {r['target']}, {met}" if r.get("target") else met
        value = f"{format_value(r['value'])} {r.get('unit', '')}".strip()
        print(f"{r['figure']:<{width}}  {value:>24}  ({target})")
