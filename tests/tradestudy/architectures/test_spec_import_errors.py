"""A bad vehicle-spec/1 document is refused naming the field, and nothing is written."""

import pytest
from django.core.exceptions import ValidationError

from simcore.errors import SpecError
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, Battery, DriveUnit, VehicleBody


def _nothing_written():
    return (
        Architecture.objects.count(),
        VehicleBody.objects.count(),
        Battery.objects.count(),
        DriveUnit.objects.count(),
    ) == (0, 0, 0, 0)


@pytest.mark.django_db
@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d["body"].update(mass_kg=-5), "body.mass_kg"),
        (lambda d: d["drive_units"][1].update(gear_ratio=0), "drive_units[1].gear_ratio"),
        (lambda d: d["battery"].update(initial_soc=1.5), "battery.initial_soc"),
        (lambda d: d["body"].update(colour="red"), "body.colour"),
        (lambda d: d["controller"].update(strategy="XX"), "controller.strategy"),
        (lambda d: d.update(drive_units=[]), "drive_units"),
    ],
)
def test_it_refuses_a_bad_document_naming_the_field(spec_document, change, field):
    change(spec_document)
    with pytest.raises(SpecError) as caught:
        architecture_from_spec(spec_document)
    assert caught.value.field == field
    assert _nothing_written()


@pytest.mark.django_db
def test_it_writes_nothing_when_the_name_is_taken(spec_document):
    architecture_from_spec(spec_document)
    spec_document["body"]["mass_kg"] = 3000
    with pytest.raises(ValidationError) as caught:
        architecture_from_spec(spec_document)
    assert caught.value.message_dict == {
        "name": ["Architecture with this name already exists in the project."]
    }
    # The new body was rolled back with the architecture.
    assert VehicleBody.objects.count() == 1
