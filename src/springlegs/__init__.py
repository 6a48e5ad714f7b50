"""springlegs: SLIP and two-segment spring legs (constant and "J"-curve knee spring).

Apex-to-apex steps, steps-to-fall grids and apex return maps for the paper
"Influence of 'J'-Curve Spring Stiffness on Running Speeds of Segmented Legs
during High-Speed Locomotion". How its methods are read is docs/methods.md; the
"spec §N" references in the docstrings are the sections of that page.
"""

from .falls import FALL_NAMES, Fall, fall_name
from .models import MODELS, LegModel, leg
from .simulate import Grid, Integrator, apex_step, grid_at_speed, steps_to_fall

__version__ = "0.1.0"

__all__ = [
    "FALL_NAMES",
    "Fall",
    "fall_name",
    "MODELS",
    "LegModel",
    "leg",
    "Grid",
    "Integrator",
    "apex_step",
    "grid_at_speed",
    "steps_to_fall",
    "__version__",
]
