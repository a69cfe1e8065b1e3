"""Authorization: Token <key>; keys stored hashed; create_api_token prints a new key."""

import hashlib
from io import StringIO

import pytest
from django.contrib.auth import get_user_model
from django.core.management import call_command
from rest_framework.test import APIClient

from evstudy.api.models import Token

pytestmark = pytest.mark.django_db


def create_token(username):
    out, err = StringIO(), StringIO()
    call_command("create_api_token", username, stdout=out, stderr=err)
    return out.getvalue().strip(), err.getvalue()


def test_it_creates_the_user_and_prints_only_the_key():
    key, err = create_token("ci")
    assert len(key) == 40 and "\n" not in key
    assert err == "created user ci\n"
    user = get_user_model().objects.get(username="ci")
    assert not user.has_usable_password()


def test_it_stores_only_a_hash_of_the_key():
    key, _ = create_token("ci")
    token = Token.objects.get()
    assert token.digest == hashlib.sha256(key.encode()).hexdigest()
    assert key not in {token.digest, token.prefix, token.name}
    assert key.startswith(token.prefix)


def test_it_gives_an_existing_user_another_key():
    first, _ = create_token("ci")
    second, err = create_token("ci")
    assert first != second and err == ""
    assert Token.objects.filter(user__username="ci").count() == 2


def test_it_authenticates_a_request_with_the_key():
    key, _ = create_token("ci")
    client = APIClient()
    client.credentials(HTTP_AUTHORIZATION=f"Token {key}")
    assert client.get("/api/v1/runs/").status_code == 200
    assert Token.objects.get().last_used_at is not None


@pytest.mark.parametrize(
    "header", [None, "Token", "Token wrong", "Token a b", "Bearer abc"], ids=repr
)
def test_it_refuses_a_missing_or_wrong_token_naming_the_header(header):
    create_token("ci")
    client = APIClient()
    if header:
        client.credentials(HTTP_AUTHORIZATION=header)
    response = client.get("/api/v1/runs/")
    assert response.status_code == 401
    assert response["WWW-Authenticate"] == "Token"
    assert list(response.json()) == ["detail", "Authorization"]


def test_it_refuses_the_key_of_a_deactivated_user():
    key, _ = create_token("ci")
    get_user_model().objects.filter(username="ci").update(is_active=False)
    client = APIClient()
    client.credentials(HTTP_AUTHORIZATION=f"Token {key}")
    assert client.get("/api/v1/runs/").status_code == 401
