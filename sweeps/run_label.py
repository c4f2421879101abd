"""The label reproduce.sh gives a complete training run, from its card.json:
<experiment>[_<obs>]_<reward>_<term|hold>_seed<N> (term: early termination on reaching the target;
the observation only where the experiment's name does not say it, e.g. debug_pixels, never for
obs=state); fishrl-figures pools labels that differ only in _seed<N>. Exits 1, printing nothing, for a job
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
experiment = card["experiment"]
if card["obs"] != "state" and card["obs"] not in experiment:
    experiment += f"_{card['obs']}"
print(f"{experiment}_{card['reward']}_{term}_seed{card['seed']}")
