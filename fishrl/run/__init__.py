"""A run's life on disk, each module one job: its folder (`folder`: status, lock, refused links),
the Hydra job around it (`job`: skip, resume or refuse, crash capture), how it stops (`signals`),
its checkpoint (`checkpoint`) and the loop's state in it (`state`), its metrics and trackers
(`tracking`), its card (`card`), the checks before any of it (`preflight`), and how every file
in it is written (`files`: whole or not at all)."""
