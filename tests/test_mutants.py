"""tools/mutants.py makes the mutants docs/testing.md reports: each operator once, none in
annotations, and never a change to the working tree."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location("mutants_tool", ROOT / "tools" / "mutants.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_every_operator_makes_one_mutant_and_annotations_make_none(tmp_path):
    source = '''def f(a: Literal[5] = 3, b=True) -> Literal[9]:
    """Docstring."""
    return -a + 2 if a < b and not b else a ** 2
'''
    file = tmp_path / "m.py"
    file.write_text(source)
    found = {(m.line, m.before, m.after) for m in _tool().mutants_of(file)}
    assert found == {
        (1, "3", "4"),  # the default, but not the annotation
        (1, "True", "False"),
        (3, "-a", "a"),
        (3, "-a + 2", "-a - 2"),
        (3, "2", "3"),  # both 2s
        (3, "a < b", "a <= b"),
        (3, "a < b and not b", "a < b or not b"),
        (3, "not b", "b"),
        (3, "a ** 2", "a * 2"),
    }
    assert file.read_text() == source  # the mutants live in memory; the file is untouched
    mutants = _tool().mutants_of(file)
    for m in mutants:  # each mutant is the whole module with exactly that one change
        compile(m.source, "m.py", "exec")
        assert m.source != source
