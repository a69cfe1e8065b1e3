"""Uploaded test logs: CSV metric,value or JSON; a bad file names its line."""

import pytest

from requirements_db.test_logs import TestLogError, parse_test_log


def test_it_reads_a_csv_log():
    text = "metric,value,unit\nivm60_s,6.21,s\nbraking_distance_m,38.5,m\n"
    assert parse_test_log(text, "log.csv") == {"ivm60_s": 6.21, "braking_distance_m": 38.5}


def test_it_reads_a_json_log():
    assert parse_test_log('{"metrics": {"mpge": 101}}', "log.json") == {"mpge": 101.0}
    assert parse_test_log('{"ivm60_s": 6.0}') == {"ivm60_s": 6.0}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("metric,value\nivm60_s,fast\n", "line 2: ivm60_s: 'fast' is not a number"),
        ("metric,value\nivm60_s,6\nmoon_s,1\n", "line 3: unknown metric 'moon_s'"),
        ("name,number\nivm60_s,6\n", "line 1: header must name the columns metric and value"),
        ("metric,value\nivm60_s,6\nivm60_s,7\n", "line 3: ivm60_s given twice"),
        ('{"ivm60_s": 6.0,\n "mpge": }', "line 2: not valid JSON"),
    ],
)
def test_it_names_the_line_of_a_bad_log(text, message):
    with pytest.raises(TestLogError) as caught:
        parse_test_log(text)
    assert str(caught.value).startswith(message)
