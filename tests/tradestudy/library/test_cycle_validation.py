"""Drive cycles refuse decreasing time, negative speed and mismatched series, naming the field."""

import pytest
from django.core.exceptions import ValidationError

from tradestudy.models import DriveCycle

# full_clean() checks the name is unique, which needs the database.
pytestmark = pytest.mark.django_db


def errors_of(cycle):
    with pytest.raises(ValidationError) as caught:
        cycle.full_clean()
    return caught.value.message_dict


def test_it_refuses_time_that_goes_backwards():
    cycle = DriveCycle(name="bad", time_s=[0, 1, 2, 1.5], speed_mps=[0, 1, 2, 3])
    assert errors_of(cycle) == {"time_s": ["must be strictly increasing (sample 3: 1.5 after 2)"]}


def test_it_refuses_a_repeated_time():
    cycle = DriveCycle(name="bad", time_s=[0, 1, 1], speed_mps=[0, 1, 2])
    assert list(errors_of(cycle)) == ["time_s"]


def test_it_refuses_a_negative_speed():
    cycle = DriveCycle(name="bad", time_s=[0, 1, 2], speed_mps=[0, -0.5, 2])
    assert errors_of(cycle) == {"speed_mps": ["must be >= 0 (sample 1: -0.5 m/s)"]}


def test_it_refuses_series_of_different_lengths():
    cycle = DriveCycle(name="bad", time_s=[0, 1, 2], speed_mps=[0, 1])
    assert errors_of(cycle) == {"speed_mps": ["has 2 samples, time_s has 3"]}


def test_it_refuses_a_grade_outside_the_unit_range():
    cycle = DriveCycle(name="bad", time_s=[0, 1], speed_mps=[0, 1], grade=[0, 1.0])
    assert list(errors_of(cycle)) == ["grade"]


def test_it_refuses_text_in_a_series():
    cycle = DriveCycle(name="bad", time_s=[0, "1"], speed_mps=[0, 1])
    assert errors_of(cycle) == {"time_s": ["sample 1 is not a number ('1')"]}


def test_it_accepts_a_valid_cycle_and_measures_it():
    cycle = DriveCycle(name="ramp", time_s=[0, 10, 20], speed_mps=[0, 10, 10])
    cycle.full_clean()
    assert cycle.duration_s == 20.0
    assert cycle.distance_m == 150.0
