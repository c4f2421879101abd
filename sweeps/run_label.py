"""The label reproduce.sh gives a complete training run, from its card.json:
<experiment>_<reward>_<term|hold>_seed<N> (term: early termination on reaching the target);
fishrl-figures pools labels that differ only in _seed<N>. Exits 1, printing nothing, for a job
whose status.json does not say complete (a job stopped by a signal writes a card too).
    python sweeps/run_label.py RUN_DIR
"""

import json
import sys
from pathlib import Path

from fishrl.runs import read_status

run = Path(sys.argv[1])
if read_status(run).get("status") != "complete":
    sys.exit(1)
card = json.loads((run / "card.json").read_text())
term = "term" if card["terminate_on_target"] else "hold"
print(f"{card['experiment']}_{card['reward']}_{term}_seed{card['seed']}")
