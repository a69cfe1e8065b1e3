"""The REST API's shared parts: token authentication, pagination, filters, errors, URLs.

Each app keeps its own serializers and viewsets in ``<app>/api/``; this package joins them
under /api/v1/.
"""
