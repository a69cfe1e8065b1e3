"""The tradestudy API: each feature's serializers and viewsets live in ``<feature>/api.py``;
:mod:`tradestudy.api.common` holds what they share, :mod:`tradestudy.api.routes` lists them."""
