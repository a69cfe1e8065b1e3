"""The Celery app is configured from the Django settings."""

from django.conf import settings

from evstudy import celery_app


def test_it_takes_its_configuration_from_settings():
    assert celery_app.main == "evstudy"
    assert celery_app.conf.broker_url == settings.CELERY_BROKER_URL
    assert celery_app.conf.task_acks_late is True
    assert celery_app.conf.task_reject_on_worker_lost is True
    assert celery_app.conf.worker_prefetch_multiplier == 1
    assert celery_app.conf.task_serializer == "json"
    assert celery_app.conf.accept_content == ["json"]


def test_it_never_runs_tasks_eagerly():
    # Without REDIS_URL the in-process runner takes the runs; a Celery "eager" call would
    # run them inside the request instead.
    assert celery_app.conf.task_always_eager is False
    if settings.REDIS_URL is None:
        assert celery_app.conf.broker_url == "memory://"
    else:
        assert celery_app.conf.broker_url == settings.REDIS_URL


def test_it_routes_simulations_to_their_own_queue():
    route = celery_app.amqp.router.route({}, "tradestudy.tasks.run_simulation")
    assert route["queue"].name == "simulations"


def test_it_keeps_messages_invisible_longer_than_a_run_may_last():
    options = celery_app.conf.broker_transport_options
    assert options["visibility_timeout"] > celery_app.conf.task_time_limit
    assert celery_app.conf.task_soft_time_limit < celery_app.conf.task_time_limit
