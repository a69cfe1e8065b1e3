"""App configuration for tradestudy."""

from django.apps import AppConfig


class TradestudyConfig(AppConfig):
    name = "tradestudy"
    verbose_name = "Trade study"
    default_auto_field = "django.db.models.BigAutoField"
