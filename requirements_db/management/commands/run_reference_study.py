"""``manage.py run_reference_study``: run the reference studies in this process through simcore,
then the PSC logic scenarios the test plan names (requirements_db.verification.verify_scenarios),
and judge the simulated test cases on the runs of the architecture the risk matrix prefers,
which becomes the default project's design of record unless an owner chose one.

Runs that already succeeded for the same spec and simcore version are kept, and a scenario whose
newest verdict is still current is not run again, so a second call only runs what is new;
``--force`` runs everything again.
"""

from django.core.management.base import BaseCommand, CommandError

from evstudy.projects.models import default_project
from evstudy.projects.services import choose_design_of_record
from requirements_db.models import TestCase
from requirements_db.verification import verify_scenarios, verify_with_reference_runs
from tradestudy.models import RiskMatrix, Study
from tradestudy.risk.services import risk_summary
from tradestudy.studies.services import run_study_inline

REFERENCE_STUDIES = ("Reference study", "Strategy comparison, AWD candidates")


class Command(BaseCommand):
    help = "Run the reference studies (load_reference_data first) and store their runs."

    def add_arguments(self, parser):
        parser.add_argument("--force", action="store_true", help="re-run every combination")
        parser.add_argument(
            "--study", action="append", dest="studies", help="study name (repeatable)"
        )

    def handle(self, *args, force: bool, studies: list[str] | None, **options):
        names = studies or list(REFERENCE_STUDIES)
        for name in names:
            study = Study.objects.filter(project=default_project(), name=name).first()
            if study is None:
                raise CommandError(f"no study named {name!r}; run load_reference_data first")
            ran, failed, reused = run_study_inline(study, force=force)
            self.stdout.write(f"{name}: {ran} run, {failed} failed, {reused} already current")
            if failed:
                for run in study.runs.filter(status="failed").order_by("created_at")[:5]:
                    self.stderr.write(f"  {run.architecture} / {run.test}: {run.error}")
        if studies:
            return  # a chosen study only; the scenarios belong to the full reference run
        made = verify_scenarios(
            only_outdated=not force,
            test_cases=TestCase.objects.filter(leg__project=default_project()),
        )
        failed = [v for v in made if v.verdict == "failed"]
        self.stdout.write(f"PSC scenarios: {len(made)} run, {len(failed)} failed")
        for verification in failed:
            self.stderr.write(f"  {verification.test_case.identifier}: {verification.scenario}")
        # The simulated test cases are judged on the architecture the risk matrix prefers: the
        # one the team would build.
        matrix = RiskMatrix.objects.filter(project=default_project()).order_by("id").first()
        preferred = risk_summary(matrix).preferred if matrix is not None else None
        if preferred is not None:
            project = default_project()
            if project.design_of_record_id is None:  # an owner's choice is kept
                choose_design_of_record(project, preferred)
                self.stdout.write(f"Design of record: {preferred.name}")
            project.refresh_from_db()
            design = project.design_of_record or preferred
            judged = verify_with_reference_runs(design, only_outdated=not force)
            passed = sum(v.verdict == "passed" for v in judged)
            self.stdout.write(
                f"Test cases judged on {design.name}: {len(judged)} ({passed} passed)"
            )
