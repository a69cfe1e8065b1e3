"""``manage.py run_sweep [NAME ...] [--force]``: run sweeps in this process (no worker needed).

Without names it runs every sweep that was never submitted (the shipped examples after
``load_reference_data``), so running it twice runs nothing the second time; ``--force`` runs
the named (or all) sweeps again, replacing their runs.
"""

from django.core.management.base import BaseCommand, CommandError
from django.db.models import ProtectedError

from tradestudy.models import Sweep
from tradestudy.sweeps.services import run_sweep_inline


class Command(BaseCommand):
    help = "Run sweeps in-process: the named ones, or those never submitted."

    def add_arguments(self, parser):
        parser.add_argument("names", nargs="*", help="sweep names (default: never submitted)")
        parser.add_argument("--force", action="store_true", help="run again, replacing runs")

    def handle(self, *args, names: list[str], force: bool, **options):
        sweeps = Sweep.objects.select_related("architecture").order_by("name")
        if names:
            sweeps = sweeps.filter(name__in=names)
            missing = sorted(set(names) - set(sweeps.values_list("name", flat=True)))
            if missing:
                raise CommandError(f"no sweep named {missing[0]!r}")
        elif not force:
            sweeps = sweeps.filter(submitted_at__isnull=True)
        for sweep in sweeps:
            if sweep.runs.exists():
                if not force:
                    self.stdout.write(f"{sweep.name}: submitted already (--force runs it again)")
                    continue
                try:
                    sweep.runs.all().delete()
                except ProtectedError:
                    raise CommandError(
                        f"{sweep.name}: its runs are evidence of verifications; not replaced"
                    ) from None
            runs, failed = run_sweep_inline(sweep)
            sweep.refresh_from_db()
            self.stdout.write(
                f"{sweep.name}: {sweep.points} points, {runs} runs ({failed} failed), "
                f"{sweep.wall_time_s or 0:.1f} s"
            )
