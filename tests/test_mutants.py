"""tools/mutants.py makes the mutants docs/testing.md reports: each operator once, none in
annotations, and never a change to the working tree."""

from pathlib import Path

from conftest import load_tool

ROOT = Path(__file__).resolve().parents[1]


def test_every_operator_makes_one_mutant_and_annotations_make_none(tmp_path):
    source = '''def f(a: Literal[5] = 3, b=True) -> Literal[9]:
    """Docstring."""
    return -a + 2 if a < b and not b else a ** 2
'''
    file = tmp_path / "m.py"
    file.write_text(source)
    mutants = load_tool("mutants").mutants_of(file)
    found = {(m.line, m.before, m.after) for m in mutants}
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
    for m in mutants:  # each mutant is the whole module with exactly that one change
        compile(m.source, "m.py", "exec")
        assert m.source != source


def test_a_guided_mutant_runs_only_the_tests_that_execute_its_statement(tmp_path):
    tool = load_tool("mutants")
    file = tmp_path / "m.py"
    m = tool.Mutant(file, 5, "a < b", "a <= b", "", range(4, 6))  # a statement on lines 4-5
    stages = [["fast.py"], ["slow.py"]]
    ids = [["fast.py::runs_line_5", "fast.py::runs_line_9"], ["slow.py::runs_line_4"]]
    cover = {"fast.py::runs_line_5": {5}, "fast.py::runs_line_9": {9}, "slow.py::runs_line_4": {4}}
    pool = tool._Pool([tmp_path], stages, [], 60.0, 0, "m", 1, ids, {t: {file: c} for t, c in cover.items()})
    assert pool.stages_for(m) == [["fast.py::runs_line_5"], ["slow.py::runs_line_4"]]
    unrun = tool.Mutant(file, 7, "x", "y", "", range(7, 8))
    assert pool.stages_for(unrun) == []  # no test runs line 7: it survives without a run
    assert tool._Pool([tmp_path], stages, [], 60.0, 0, "m", 1).stages_for(unrun) == stages  # unguided: all
