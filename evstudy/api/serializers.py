"""Serializer pieces every app's API uses."""

from __future__ import annotations

import copy

from django.core.exceptions import ValidationError as DjangoValidationError
from rest_framework import serializers

from .exceptions import validation_error_body


class ModelCleanSerializer(serializers.ModelSerializer):
    """A ModelSerializer that also runs the model's ``full_clean()``.

    DRF validates fields but not ``Model.clean()``; running it here makes the API refuse what
    the admin refuses (spec bounds, cycle series, all-or-nothing criteria), with the same
    field names, before anything is written.
    """

    def validate(self, attrs):
        attrs = super().validate(attrs)
        model = self.Meta.model
        many = {f.name for f in model._meta.many_to_many}
        plain = {name: value for name, value in attrs.items() if name not in many}
        if self.instance is not None:
            instance = copy.copy(self.instance)
            for name, value in plain.items():
                setattr(instance, name, value)
        else:
            instance = model(**plain)
        try:
            # Uniqueness is checked by the serializer's own validators.
            instance.full_clean(validate_unique=False, validate_constraints=False)
        except DjangoValidationError as exc:
            raise serializers.ValidationError(validation_error_body(exc)) from None
        return attrs
