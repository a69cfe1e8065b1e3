"""The home page: the way into every other page, with what the user's projects hold; and
/favicon.ico."""

from django.contrib.auth.decorators import login_required
from django.shortcuts import redirect, render
from django.templatetags.static import static
from django.views.decorators.cache import cache_control

from evstudy.projects import access
from evstudy.projects.views import projects_with_roles
from requirements_db.models import Requirement
from tradestudy.models import Architecture, RiskMatrix, Study, TradeOffMatrix


@login_required
def home(request):
    user = request.user
    return render(
        request,
        "web/home.html",
        {
            "architectures": access.visible(Architecture.objects.all(), user).count(),
            "studies": access.visible(Study.objects.all(), user).order_by("-created_at")[:5],
            "requirements": access.visible(Requirement.objects.all(), user).count(),
            "risk_matrices": access.visible(RiskMatrix.objects.all(), user),
            "trade_off_matrices": access.visible(TradeOffMatrix.objects.all(), user),
            "projects": projects_with_roles(user),
        },
    )


@cache_control(public=True, max_age=86_400)
def favicon(request):
    """The icon of browsers that ask for /favicon.ico instead of reading the page's icon link."""
    return redirect(static("web/favicon.svg"))
