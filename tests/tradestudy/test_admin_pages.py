"""Every model has a working admin; the admin shows field errors and the spec document."""

import pytest
from django.apps import apps
from django.contrib import admin
from django.core.management import call_command
from django.urls import reverse

from tradestudy.models import Architecture, VehicleBody

pytestmark = pytest.mark.django_db

APP_LABELS = ("tradestudy", "requirements_db", "api")


def registered_models():
    return [m for m in admin.site._registry if m._meta.app_label in APP_LABELS]


def test_it_registers_every_model_of_both_apps():
    models = [m for label in APP_LABELS for m in apps.get_app_config(label).get_models()]
    assert sorted(m.__name__ for m in registered_models()) == sorted(m.__name__ for m in models)


def test_it_serves_the_list_add_and_change_pages(admin_client, admin_user, rf):
    call_command("load_reference_data", verbosity=0)
    request = rf.get("/")
    request.user = admin_user
    for model in registered_models():
        opts = model._meta
        changelist = reverse(f"admin:{opts.app_label}_{opts.model_name}_changelist")
        assert admin_client.get(changelist).status_code == 200, changelist
        model_admin = admin.site._registry[model]
        if model_admin.has_add_permission(request):
            add = reverse(f"admin:{opts.app_label}_{opts.model_name}_add")
            assert admin_client.get(add).status_code == 200, add
        row = model.objects.first()
        if row is not None:
            change = reverse(f"admin:{opts.app_label}_{opts.model_name}_change", args=[row.pk])
            assert admin_client.get(change).status_code == 200, change


def test_it_shows_a_negative_mass_as_an_error_on_the_mass_field(admin_client):
    response = admin_client.post(
        reverse("admin:tradestudy_vehiclebody_add"),
        {
            "name": "heavy",
            "mass_kg": "-5",
            "drag_coefficient": "0.3",
            "frontal_area_m2": "2.5",
            "rolling_resistance_coefficient": "0.01",
            "extra": "{}",
        },
    )
    assert response.status_code == 200
    assert response.context["adminform"].form.errors == {
        "mass_kg": ["mass_kg must be > 0 (got -5)"]
    }
    assert VehicleBody.objects.count() == 0


def test_it_shows_the_spec_document_of_an_architecture(admin_client):
    call_command("load_reference_data", verbosity=0)
    architecture = Architecture.objects.get(name="Architecture 1 - eFAD + iDM-190 AWD")
    response = admin_client.get(
        reverse("admin:tradestudy_architecture_change", args=[architecture.pk])
    )
    assert b"vehicle-spec/1" in response.content
    assert b"Cascadia Motion iDM-190" in response.content
