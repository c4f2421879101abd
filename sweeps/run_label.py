"""The label reproduce.sh gives a training run, from its card.json: <experiment>_<reward>_<term|hold>_seed<N>
(term: early termination on reaching the target). fishrl-figures pools labels that differ only in _seed<N>.
    python sweeps/run_label.py RUN_DIR/card.json
"""

import json
import sys

card = json.load(open(sys.argv[1]))
term = "term" if card["terminate_on_target"] else "hold"
print(f"{card['experiment']}_{card['reward']}_{term}_seed{card['seed']}")
