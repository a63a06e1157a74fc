"""The README's Python examples run as written (their output folders moved to a temporary one)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
EXAMPLES = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)


def test_the_readme_has_python_examples():
    assert EXAMPLES


@pytest.mark.parametrize("k", range(len(EXAMPLES)))
def test_a_readme_example_runs(tmp_path, k, capsys):
    code = EXAMPLES[k].replace('"runs/', f'"{tmp_path}/')
    exec(compile(code, f"README example {k + 1}", "exec"), {})
    assert capsys.readouterr().out.strip()  # each example prints what it shows
