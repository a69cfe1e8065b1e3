"""API tokens, stored as a SHA-256 digest of the key.

Keys are 40 random hex characters (160 bits), so a fast hash is enough: there is nothing to
brute-force that a slow password hash would protect. The clear key is shown once, when made.
"""

from __future__ import annotations

import hashlib
import secrets

from django.conf import settings
from django.db import models

KEY_BYTES = 20
PREFIX_LENGTH = 8


def digest(key: str) -> str:
    """The stored form of a key."""
    return hashlib.sha256(key.encode("utf-8")).hexdigest()


class TokenManager(models.Manager):
    def issue(self, user, name: str = "") -> tuple[Token, str]:
        """A new token for ``user``; returns the row and the clear key (not stored)."""
        key = secrets.token_hex(KEY_BYTES)
        token = self.create(user=user, name=name, prefix=key[:PREFIX_LENGTH], digest=digest(key))
        return token, key


class Token(models.Model):
    """One API key of a user; a user may hold several (one per script or CI job)."""

    user = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.CASCADE, related_name="api_tokens"
    )
    name = models.CharField(max_length=100, blank=True, help_text="what the key is for")
    prefix = models.CharField(max_length=PREFIX_LENGTH, help_text="first characters of the key")
    digest = models.CharField(max_length=64, unique=True, editable=False)
    created_at = models.DateTimeField(auto_now_add=True)
    last_used_at = models.DateTimeField(null=True, blank=True)

    objects = TokenManager()

    class Meta:
        ordering = ["user", "-created_at"]

    def __str__(self) -> str:
        return f"{self.user} {self.prefix}... {self.name}".rstrip()
