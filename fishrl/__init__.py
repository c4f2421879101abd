"""fishrl: a soft robotic fish driven by SCP muscles, steered from images by deep RL.

Reproduction of Rajendran & Zhang (2022), Front. Robot. AI 8:809427.
"""

__version__ = "0.2.0"
