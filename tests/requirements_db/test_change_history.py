"""Every change of a requirement or test case is recorded: who, when, field old -> new."""

import pytest
from django.contrib.auth.models import AnonymousUser
from django.urls import reverse

from requirements_db.history import HistoryUserMiddleware, acting_as, history_of
from requirements_db.models import ChangeRecord, Requirement
from tests.members import join

pytestmark = pytest.mark.django_db


def test_it_records_the_creation_with_every_given_field(requirement):
    (record,) = history_of(requirement)
    assert record.action == "created"
    assert record.changes["threshold"] == [None, 6.5]
    assert record.changes["identifier"] == [None, "PSC-PERF-001"]
    assert "parent" not in record.changes  # empty fields are not news
    assert record.changed_by is None


def test_it_records_old_and_new_values_and_who(requirement, django_user_model):
    engineer = join(django_user_model.objects.create_user("engineer"))
    with acting_as(engineer):
        requirement.threshold = 6.0
        requirement.title = "IVM-60"
        requirement.save()
    record = history_of(requirement).first()
    assert record.action == "changed"
    assert record.changes == {
        "title": ["Acceleration IVM to 60 mph", "IVM-60"],
        "threshold": [6.5, 6.0],
    }
    assert record.changed_by == engineer
    assert record.changed_by_name == "engineer"
    assert record.summary() == (
        "threshold: 6.5 -> 6.0\ntitle: 'Acceleration IVM to 60 mph' -> 'IVM-60'"
    )


def test_it_records_nothing_for_a_save_that_changes_nothing(requirement):
    requirement.save()
    assert history_of(requirement).count() == 1


def test_it_records_a_new_parent_by_its_name(requirement):
    parent = Requirement.objects.create(
        identifier="PSC-PERF-000", title="Targets", text="x", category="performance"
    )
    requirement.parent = parent
    requirement.save()
    assert history_of(requirement).first().changes == {"parent": [None, "PSC-PERF-000 Targets"]}


def test_it_records_linked_requirements_from_either_side(requirement, test_case):
    test_case.requirements.add(requirement)
    assert history_of(test_case).first().changes == {"requirements": [[], ["PSC-PERF-001"]]}
    requirement.test_cases.remove(test_case)
    assert history_of(test_case).first().changes == {"requirements": [["PSC-PERF-001"], []]}
    test_case.requirements.set([requirement])
    test_case.requirements.clear()
    assert [r.changes["requirements"] for r in history_of(test_case)[:2]] == [
        [["PSC-PERF-001"], []],
        [[], ["PSC-PERF-001"]],
    ]


def test_it_records_a_deletion(test_case):
    pk = test_case.pk
    test_case.delete()
    record = ChangeRecord.objects.filter(object_id=str(pk), action="deleted").get()
    assert record.changes["identifier"] == ["TC-PERF-001", None]


def test_it_attributes_changes_during_a_request_to_the_signed_in_user(
    requirement, rf, django_user_model
):
    user = join(django_user_model.objects.create_user("reviewer"))

    def view(request):
        requirement.text = "changed in a request"
        requirement.save()
        return None

    request = rf.post("/")
    request.user = user
    HistoryUserMiddleware(view)(request)
    assert history_of(requirement).first().changed_by == user

    request.user = AnonymousUser()
    requirement.text = "changed anonymously"
    HistoryUserMiddleware(lambda r: requirement.save())(request)
    assert history_of(requirement).first().changed_by is None


def test_it_records_an_admin_edit_with_the_admin_user(requirement, admin_client, admin_user):
    url = reverse("admin:requirements_db_requirement_change", args=[requirement.pk])
    response = admin_client.post(
        url,
        {
            "identifier": requirement.identifier,
            "title": requirement.title,
            "text": "edited in the admin",
            "category": "performance",
            "verification_method": "test",
            "vmodel_level": "HIL",
            "metric": "ivm60_s",
            "comparator": "<=",
            "threshold": "6.5",
            "unit": "s",
            "TestCase_requirements-TOTAL_FORMS": "0",
            "TestCase_requirements-INITIAL_FORMS": "0",
        },
    )
    assert response.status_code == 302, response.content[:2000]
    record = history_of(requirement).first()
    assert record.changes == {
        "text": ["IVM-60 at most 6.5 s.", "edited in the admin"],
        "vmodel_level": ["MIL", "HIL"],
    }
    assert (record.changed_by, record.changed_by_name) == (admin_user, "admin")
