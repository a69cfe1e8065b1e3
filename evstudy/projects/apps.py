"""App configuration of projects and memberships."""

from django.apps import AppConfig


class ProjectsConfig(AppConfig):
    name = "evstudy.projects"
    label = "projects"
    verbose_name = "Projects"
    default_auto_field = "django.db.models.BigAutoField"
