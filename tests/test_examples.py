"""The docstring examples of the main entry points run and print what they say (issue 21.5)."""

import doctest

import pytest

import boomrisk as br
from boomrisk.physics import flight


@pytest.mark.parametrize("function", [br.dmf, br.response_history, flight.carlson_boom], ids=lambda f: f.__name__)
def test_the_docstring_example_runs_and_prints_what_it_says(function):
    assert ">>>" in function.__doc__
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(function, function.__name__, globs={}):
        runner.run(test)
    assert runner.failures == 0 and runner.tries > 0, (runner.failures, runner.tries)
