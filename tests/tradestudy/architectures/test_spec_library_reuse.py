"""architecture_from_spec shares identical library rows and keeps different ones apart."""

import pytest

from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, Battery, DriveUnit, VehicleBody


@pytest.mark.django_db
def test_it_reuses_identical_body_battery_and_drive_units(spec_document):
    first = architecture_from_spec(spec_document)
    spec_document["name"] = "Same components, other name"
    second = architecture_from_spec(spec_document)

    assert second.pk != first.pk
    assert second.body_id == first.body_id
    assert second.battery_id == first.battery_id
    assert second.front_drive_unit_id == first.front_drive_unit_id
    assert second.rear_drive_unit_id == first.rear_drive_unit_id
    assert (VehicleBody.objects.count(), Battery.objects.count(), DriveUnit.objects.count()) == (
        1,
        1,
        2,
    )


@pytest.mark.django_db
def test_it_keeps_a_differently_rated_unit_of_the_same_name_apart(spec_document):
    architecture_from_spec(spec_document)
    spec_document["name"] = "Dual iDM-190 at 210 kW"
    spec_document["drive_units"][0] = {**spec_document["drive_units"][1], "axle": "front"}
    spec_document["drive_units"][0]["peak_power_kw"] = 210
    spec_document["drive_units"][1]["peak_power_kw"] = 210
    dual = architecture_from_spec(spec_document)

    assert dual.front_drive_unit_id == dual.rear_drive_unit_id
    assert sorted(
        DriveUnit.objects.filter(name="iDM-190").values_list("peak_power_kw", flat=True)
    ) == [
        182.0,
        210.0,
    ]


@pytest.mark.django_db
def test_it_keeps_a_unit_with_other_notes_apart(spec_document):
    architecture_from_spec(spec_document)
    spec_document["name"] = "Annotated"
    spec_document["drive_units"][0]["notes"] = "from the supplier's data sheet"
    annotated = architecture_from_spec(spec_document)

    assert DriveUnit.objects.filter(name="eFAD").count() == 2
    assert annotated.front_drive_unit.notes == "from the supplier's data sheet"


@pytest.mark.django_db
def test_it_replaces_an_architectures_document_in_place(spec_document):
    architecture = architecture_from_spec(spec_document)
    spec_document["controller"] = {"strategy": "TA", "regen": False}
    del spec_document["battery"]
    updated = architecture_from_spec(spec_document, architecture=architecture)

    assert updated.pk == architecture.pk
    assert Architecture.objects.count() == 1
    assert Architecture.objects.get().to_spec() == spec_document
    assert updated.strategy == "TA"
    assert updated.regen is False
