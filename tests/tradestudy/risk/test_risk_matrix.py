"""Risk matrices in the database: RPN per rating, totals, ranking, preferred architecture."""

import pytest
from django.core.exceptions import ValidationError
from django.db import IntegrityError, transaction

from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import RiskCase, RiskMatrix, RiskRating
from tradestudy.risk.services import risk_summary

pytestmark = pytest.mark.django_db


@pytest.fixture
def candidates(spec_document):
    out = []
    for name in ("arch A", "arch B", "arch C"):
        spec_document["name"] = name
        out.append(architecture_from_spec(spec_document))
    return out


@pytest.fixture
def matrix(candidates):
    matrix = RiskMatrix.objects.create(name="selection")
    matrix.architectures.set(candidates)
    a, b, c = candidates
    table = {
        "cost": {a: (5, 4, 2), b: (5, 3, 2), c: (5, 7, 2)},
        "thermal": {a: (6, 3, 4), b: (6, 6, 4), c: (6, 3, 4)},
        "software": {a: (6, 6, 4), b: (6, 2, 3), c: (6, 5, 4)},
    }
    for order, (name, ratings) in enumerate(table.items()):
        case = RiskCase.objects.create(matrix=matrix, name=name, order=order)
        for arch, (s, o, d) in ratings.items():
            RiskRating.objects.create(
                risk_case=case, architecture=arch, severity=s, occurrence=o, detection=d
            )
    return matrix


def test_it_computes_rpn_totals_ranking_and_the_preferred_architecture(matrix, candidates):
    a, b, c = candidates
    summary = risk_summary(matrix)
    assert summary.totals == {a: 40 + 72 + 144, b: 30 + 144 + 36, c: 70 + 72 + 120}
    assert [(r.architecture, r.rank) for r in summary.ranking] == [(b, 1), (a, 2), (c, 3)]
    assert summary.preferred == b
    assert summary.missing == []
    cost = RiskCase.objects.get(name="cost")
    assert summary.rpn[(cost.id, c.id)] == 70


def test_it_leaves_an_architecture_with_an_unrated_case_out_of_the_ranking(matrix, candidates):
    a, b, c = candidates
    RiskRating.objects.filter(architecture=b, risk_case__name="thermal").delete()
    summary = risk_summary(matrix)
    assert [(case.name, arch) for case, arch in summary.missing] == [("thermal", b)]
    assert set(summary.totals) == {a, c}
    assert summary.preferred == a


@pytest.mark.parametrize("field", ["severity", "occurrence", "detection"])
@pytest.mark.parametrize("value", [0, 11])
def test_it_refuses_a_rating_outside_1_10(matrix, candidates, field, value):
    rating = RiskRating.objects.filter(architecture=candidates[0]).first()
    setattr(rating, field, value)
    with pytest.raises(ValidationError) as caught:
        rating.full_clean()
    assert list(caught.value.message_dict) == [field]


def test_it_cannot_store_a_rating_outside_1_10(matrix, candidates):
    with pytest.raises(IntegrityError), transaction.atomic():
        RiskRating.objects.filter(architecture=candidates[0]).update(detection=11)


def test_it_refuses_a_second_rating_of_the_same_case_and_architecture(matrix, candidates):
    case = RiskCase.objects.get(name="cost")
    duplicate = RiskRating(
        risk_case=case, architecture=candidates[0], severity=1, occurrence=1, detection=1
    )
    with pytest.raises(ValidationError):
        duplicate.full_clean()
