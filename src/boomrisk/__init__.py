"""boomrisk: exact SDOF window response to sonic booms, and Monte Carlo risk studies."""

__version__ = "0.1.0"

from boomrisk._validation import ParameterError
from boomrisk.response import DMF, dmf, dmf_signature, response_history
from boomrisk.signatures import Signature, from_breakpoints, n_wave, sine_pulse

__all__ = [
    "__version__",
    "DMF",
    "ParameterError",
    "Signature",
    "dmf",
    "dmf_signature",
    "from_breakpoints",
    "n_wave",
    "response_history",
    "sine_pulse",
]
