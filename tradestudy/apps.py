"""App configuration for tradestudy."""

from django.apps import AppConfig


class TradestudyConfig(AppConfig):
    name = "tradestudy"
    verbose_name = "Trade study"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        # The job kinds register themselves with tradestudy.jobs.kinds, and the studies and
        # sweeps connect to tradestudy.jobs.runs.run_finished, when their modules load.
        # Runs first: recovery re-dispatches the kinds in the order they registered.
        from tradestudy.jobs import runs  # noqa: F401, I001
        from tradestudy.calibration import services as calibration  # noqa: F401
        from tradestudy.studies import services as studies  # noqa: F401
        from tradestudy.sweeps import services as sweeps  # noqa: F401
        from tradestudy.validation import services as validation  # noqa: F401
