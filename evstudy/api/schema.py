"""OpenAPI description of the token authentication (loaded by the app's ready())."""

from drf_spectacular.extensions import OpenApiAuthenticationExtension


class TokenAuthenticationScheme(OpenApiAuthenticationExtension):
    target_class = "evstudy.api.authentication.TokenAuthentication"
    name = "tokenAuth"

    def get_security_definition(self, auto_schema):
        return {
            "type": "apiKey",
            "in": "header",
            "name": "Authorization",
            "description": "`Token <key>`; make a key with `manage.py create_api_token USERNAME`",
        }


# Error bodies: field -> messages (DRF validation errors, nested for list items), or
# ``detail`` for the rest; a 401 also names ``Authorization`` (evstudy.api.exceptions).
ERROR_SCHEMA = {
    "type": "object",
    "description": "`detail`, or each offending field (or header) with its messages",
    "properties": {"detail": {"type": "string"}},
    "additionalProperties": True,
}
ERROR_REF = {"$ref": "#/components/schemas/Error"}
# A CSV download's error is CSV too: field,message rows (evstudy.api.renderers).
ERROR_BODIES = {"text/csv": {"type": "string"}}
ERROR_DESCRIPTIONS = {
    "400": "a parameter or a field of the body is refused; the body names it",
    "401": "no valid `Authorization: Token <key>` header",
    "403": "your role in the object's project does not allow it (the body names the role)",
    "404": "no such object or page, or an unknown ?format=",
    "409": "other rows depend on it; the body names them",
    "415": "the body's Content-Type is not one the operation reads",
    "422": "the Idempotency-Key was used with a different request",
}


def _error_codes(path: str, method: str, operation: dict) -> list[str]:
    if not operation.get("security") or {} in operation["security"]:
        return []
    codes = ["401"]
    parameters = operation.get("parameters", [])
    if "requestBody" in operation or any(p["in"] in ("query", "header") for p in parameters):
        codes.append("400")
    # Any URL answers 404 for an object or page that does not exist or an unknown ?format=.
    codes.append("404")
    if "requestBody" in operation:
        codes.append("415")
    if method != "get":
        codes.append("403")  # the project roles: writes need the editor role or better
    if method == "delete":
        codes.append("409")
    if any(p["in"] == "header" and p["name"] == "Idempotency-Key" for p in parameters):
        codes.append("422")
    return codes


def document_error_responses(result, generator, request, public):
    """drf-spectacular postprocessing hook: every operation lists the errors it can answer."""
    components = result.setdefault("components", {}).setdefault("schemas", {})
    components["Error"] = ERROR_SCHEMA
    for path, methods in result.get("paths", {}).items():
        for method, operation in methods.items():
            responses = operation.setdefault("responses", {})
            media_types = {"application/json"}
            for response in responses.values():
                media_types.update(response.get("content", {}))
            for code in _error_codes(path, method, operation):
                responses.setdefault(
                    code,
                    {
                        "description": ERROR_DESCRIPTIONS[code],
                        "content": {
                            media: {"schema": ERROR_BODIES.get(media, ERROR_REF)}
                            for media in sorted(media_types)
                        },
                    },
                )
    return result
