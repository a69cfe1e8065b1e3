"""The project roles on every endpoint of the API."""
