"""Reusable API test cases: a class per endpoint gets the same list, get, create, update,
delete and authentication tests by naming its URL, model and data.

    class TestBatteries(ListGetTests, CreateTests, UpdateTests, DeleteTests):
        url = "/api/v1/batteries/"
        model = Battery
        ...
"""

from __future__ import annotations

from typing import Any

import pytest
from django.db import models

pytestmark = pytest.mark.django_db


class EndpointTests:
    url: str
    model: type[models.Model]

    def make(self) -> models.Model:
        """One row to read, update or delete."""
        raise NotImplementedError

    def detail_url(self, row: models.Model) -> str:
        return f"{self.url}{row.pk}/"


class ListGetTests(EndpointTests):
    def test_it_lists_with_pagination(self, api):
        self.make()
        response = api.get(self.url)
        assert response.status_code == 200, response.content
        body = response.json()
        assert body["count"] == self.model.objects.count() >= 1
        assert {"next", "previous", "results"} <= set(body)

    def test_it_gets_one(self, api):
        row = self.make()
        response = api.get(self.detail_url(row))
        assert response.status_code == 200, response.content
        assert str(response.json()["id"]) == str(row.pk)

    def test_it_answers_404_for_an_unknown_id(self, api):
        assert api.get(f"{self.url}999999/").status_code == 404

    def test_it_refuses_an_outsider(self, outsider_api):
        row = self.make()
        for url in (self.url, self.detail_url(row)):
            response = outsider_api.get(url)
            assert response.status_code == 401
            assert "Authorization" in response.json()


class CreateTests(EndpointTests):
    def create_data(self) -> dict[str, Any]:
        raise NotImplementedError

    # (field, bad value) and the field the error must name
    bad_create: tuple[str, Any] = ("", None)

    def test_it_creates(self, api):
        before = self.model.objects.count()
        response = api.post(self.url, self.create_data(), format="json")
        assert response.status_code == 201, response.content
        assert self.model.objects.count() == before + 1

    def test_it_names_the_bad_field_and_writes_nothing(self, api):
        field, value = self.bad_create
        before = self.model.objects.count()
        response = api.post(self.url, {**self.create_data(), field: value}, format="json")
        assert response.status_code == 400
        assert field in response.json(), response.json()
        assert self.model.objects.count() == before


class UpdateTests(EndpointTests):
    update_data: dict[str, Any] = {}

    def test_it_updates(self, api):
        row = self.make()
        response = api.patch(self.detail_url(row), self.update_data, format="json")
        assert response.status_code == 200, response.content
        row.refresh_from_db()
        for field, value in self.update_data.items():
            assert getattr(row, field) == value


class DeleteTests(EndpointTests):
    def test_it_deletes(self, api):
        row = self.make()
        assert api.delete(self.detail_url(row)).status_code == 204
        assert not self.model.objects.filter(pk=row.pk).exists()
