"""The home page: the way into every other page."""

from django.contrib.auth.decorators import login_required
from django.shortcuts import render

from requirements_db.models import Requirement
from tradestudy.models import Architecture, RiskMatrix, Study, TradeOffMatrix


@login_required
def home(request):
    return render(
        request,
        "web/home.html",
        {
            "architectures": Architecture.objects.count(),
            "studies": Study.objects.order_by("-created_at")[:5],
            "requirements": Requirement.objects.count(),
            "risk_matrices": RiskMatrix.objects.all(),
            "trade_off_matrices": TradeOffMatrix.objects.all(),
        },
    )
