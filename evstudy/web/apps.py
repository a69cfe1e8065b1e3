from django.apps import AppConfig


class WebConfig(AppConfig):
    name = "evstudy.web"
    label = "web"
    verbose_name = "Browser pages"
