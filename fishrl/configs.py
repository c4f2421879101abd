"""Where the config schemas were: they now live in `fishrl.config`, one module per concept
(`fishrl/config/`). Every name this module gave is re-exported, so `from fishrl.configs import
TrainConfig` keeps working; new code imports `from fishrl.config import ...`."""

from fishrl.config import *  # noqa: F403
from fishrl.config import __all__  # noqa: F401
