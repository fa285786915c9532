"""RoboBK: software for a low-cost assistive feeding arm.

The robot's behaviour is a Petri net declared as data (``models/feeding.net.yaml``);
:mod:`petri` checks and executes it, this package binds it to the arm.
"""

__version__ = "0.1.0"
