"""boomrisk: exact SDOF window response to sonic booms, and Monte Carlo risk studies."""

__version__ = "0.1.0"

from boomrisk._validation import ParameterError

# The solver and signatures are compiled with numba on first use; import them lazily so
# that commands which do not solve anything (sample, aggregate, plot) start quickly.
_LAZY = {
    "DMF": "boomrisk.physics.response",
    "dmf": "boomrisk.physics.response",
    "dmf_signature": "boomrisk.physics.response",
    "response_history": "boomrisk.physics.response",
    "Signature": "boomrisk.physics.signatures",
    "from_breakpoints": "boomrisk.physics.signatures",
    "n_wave": "boomrisk.physics.signatures",
    "sine_pulse": "boomrisk.physics.signatures",
    "Study": "boomrisk.api",
    "StudyResult": "boomrisk.api",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'boomrisk' has no attribute {name!r}")

__all__ = [
    "__version__",
    "DMF",
    "ParameterError",
    "Signature",
    "Study",
    "StudyResult",
    "dmf",
    "dmf_signature",
    "from_breakpoints",
    "n_wave",
    "response_history",
    "sine_pulse",
]
