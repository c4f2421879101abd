"""The label reproduce.sh gives a complete training run, from its card.json
(`fishrl.cards.card_label`: <experiment>[_<obs>]_<reward>_<term|hold>_seed<N>). Exits 1, printing
nothing, for a job whose status.json does not say complete (a job stopped by a signal writes a card too).
    python sweeps/run_label.py RUN_DIR
"""

import sys
from pathlib import Path

from fishrl.cards import card_label
from fishrl.runs import read_status

run = Path(sys.argv[1])
if read_status(run).get("status") != "complete":
    sys.exit(1)
print(card_label(run))
