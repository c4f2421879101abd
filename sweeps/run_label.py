"""The label reproduce.sh gives a complete training run, from its card.json
(`fishrl.run.card.card_label`: <experiment>[_<obs>]_<reward>_<term|hold>_seed<N>). Exits 1, printing
nothing, for a job whose status.json does not say complete (a job stopped by a signal writes a card too).
    python sweeps/run_label.py RUN_DIR
"""

import argparse
from pathlib import Path

from fishrl.errors import RunFileError
from fishrl.run.card import card_label
from fishrl.run.folder import read_status

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("run_dir", type=Path, help="a fishrl-train run folder (with card.json and status.json)")
run = parser.parse_args().run_dir
if read_status(run).get("status") != "complete":
    raise SystemExit(1)
try:
    print(card_label(run))
except RunFileError as err:
    parser.exit(2, f"Error: {err}\n")
