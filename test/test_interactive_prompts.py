"""data/interactive_prompts: the original project's questions, asked again until the answer is usable."""

import pytest

from sk_tracking.core.params import ParameterError
from sk_tracking.data.interactive_prompts import ask_interactively, parse_count


def scripted(answers):
    """An ``ask`` that gives ``answers`` in turn, and the prompts it was asked."""
    answers = iter(answers)
    asked = []

    def ask(prompt):
        asked.append(prompt)
        return next(answers)
    return ask, asked


def test_interactive_prompts_ask_project_count_and_names_with_retries():
    ask, asked = scripted(['', 'demo', 'two', '2', 'GO', 'GO', 'STOP'])
    said = []
    assert ask_interactively(ask, said.append) == ('demo', ('GO', 'STOP'))
    assert asked[0] == 'What is your project name ? '
    assert 'How many positions do you want to set up ? ' in asked
    assert len(said) == 2  # "two" and the repeated GO


def test_zero_positions_is_asked_again():
    ask, asked = scripted(['demo', '0', '1', 'GO'])
    said = []
    assert ask_interactively(ask, said.append) == ('demo', ('GO',))
    assert asked.count('How many positions do you want to set up ? ') == 2
    assert said == ['Please write a whole number of at least 1']


@pytest.mark.parametrize('answer', ['1.5', 'x', True, 0])
def test_a_count_that_is_not_a_whole_number_of_at_least_one_is_refused_by_name(answer):
    with pytest.raises(ParameterError, match='parameter positions must be'):
        parse_count(answer, 'positions')


def test_a_count_is_read_from_text_or_a_number():
    assert parse_count(' 3 ', 'positions') == 3 and parse_count(2.0, 'positions') == 2
