"""The Celery app is configured from the Django settings."""

from django.conf import settings

from evstudy import celery_app


def test_it_takes_its_configuration_from_settings():
    assert celery_app.main == "evstudy"
    assert celery_app.conf.broker_url == settings.CELERY_BROKER_URL
    assert celery_app.conf.task_always_eager is settings.CELERY_TASK_ALWAYS_EAGER


def test_it_runs_tasks_in_process_without_redis():
    if settings.REDIS_URL is None:
        assert celery_app.conf.task_always_eager is True
        assert celery_app.conf.broker_url == "memory://"
    else:
        assert celery_app.conf.task_always_eager is False
        assert celery_app.conf.broker_url == settings.REDIS_URL
