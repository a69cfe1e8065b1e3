"""``manage.py recover_runs``: re-dispatch runs whose attempt was lost; fail those out of
attempts (see tradestudy.jobs for the rule). Safe to run at any time, e.g. from cron."""

from django.core.management.base import BaseCommand

from tradestudy.jobs import transport


class Command(BaseCommand):
    help = "Re-dispatch runs whose worker was lost; mark failed those out of attempts."

    def add_arguments(self, parser):
        parser.add_argument(
            "--queued", action="store_true", help="also re-dispatch every queued run"
        )

    def handle(self, *args, queued: bool, **options):
        found = transport.recover_runs(requeue_queued=queued)
        self.stdout.write(
            f"{len(found['requeued'])} requeued, {len(found['failed'])} failed, "
            f"{len(found['dispatched'])} dispatched"
        )
