"""The areas' dependencies point one way: control, planning and perception know nothing of the
behaviour, and perception nothing of the twin (its benches take frames from the caller)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RULES = {
    "control": ("trolleybot.behaviour",),
    "planning": ("trolleybot.behaviour",),
    "perception": ("trolleybot.behaviour", "trolleybot.sim"),
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


@pytest.mark.parametrize("area", sorted(RULES))
def test_an_area_imports_nothing_from_the_areas_above_it(area):
    files = sorted((ROOT / area).rglob("*.py"))
    assert files, f"no modules found in {area}/"
    bad = [(str(f.relative_to(ROOT)), name) for f in files for name in sorted(_imports(f)) if name.startswith(RULES[area])]
    assert bad == [], bad


def test_the_executive_is_a_short_coordinator():
    lines = (ROOT / "behaviour" / "executive.py").read_text().count("\n")
    assert lines < 250, lines


def test_a_module_over_400_lines_says_why_at_its_top():
    long = []
    for area in ("trolleybot", "perception", "planning", "control", "behaviour", "sim", "viewer"):
        for f in (ROOT / area).rglob("*.py"):
            text = f.read_text()
            doc = ast.get_docstring(ast.parse(text)) or ""
            if text.count("\n") > 400 and "over 400 lines" not in doc:
                long.append(str(f.relative_to(ROOT)))
    assert long == [], f"modules over 400 lines without a sentence saying why: {long}"
