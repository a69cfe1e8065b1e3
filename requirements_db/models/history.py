"""The change history of requirements and test cases: who changed what, when, old -> new."""

from __future__ import annotations

from django.conf import settings
from django.contrib.contenttypes.models import ContentType
from django.db import models

from requirements_db.choices import ChangeAction


class ChangeRecord(models.Model):
    """One save or delete of a tracked row; ``changes`` maps field -> [old, new]."""

    content_type = models.ForeignKey(ContentType, on_delete=models.CASCADE)
    object_id = models.CharField(max_length=64)
    object_repr = models.CharField(max_length=300)
    action = models.CharField(max_length=10, choices=ChangeAction)
    changes = models.JSONField(default=dict)
    changed_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True
    )
    changed_by_name = models.CharField(
        max_length=150, blank=True, help_text="username, or the command that made the change"
    )
    changed_at = models.DateTimeField(auto_now_add=True, db_index=True)

    class Meta:
        ordering = ["-changed_at", "-id"]
        indexes = [models.Index(fields=["content_type", "object_id"])]

    def __str__(self) -> str:
        return f"{self.object_repr} {self.action} by {self.changed_by_name or 'unknown'}"

    def summary(self) -> str:
        """``field: old -> new`` lines, by field name (JSON columns do not keep key order)."""
        return "\n".join(
            f"{name}: {old!r} -> {new!r}" for name, (old, new) in sorted(self.changes.items())
        )
