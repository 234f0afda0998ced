"""The docstring rule of the physics and study layers (docs/_docstrings.py, also checked by the docs build)."""

import sys

from conftest import REPO

sys.path.insert(0, str(REPO / "docs"))

from _docstrings import missing_sections, public_functions  # noqa: E402


def test_every_public_physics_and_study_function_has_parameters_and_returns():
    assert len(list(public_functions())) > 150  # the rule reaches them (a walk that finds none would pass)
    assert missing_sections() == []


def test_the_rule_reads_numpydoc_headers():
    from _docstrings import sections

    def documented(a):
        """One line.

        Parameters
        ----------
        a : int
            A number.

        Returns
        -------
        int
            The same.
        """
        return a

    assert sections(documented.__doc__) == {"Parameters", "Returns"}
    assert sections("Only prose.\n\nReturns\n---\nint") == set()  # a rule shorter than its title is no header
    assert sections(None) == set()
