"""Template context every page needs: where plotly.js is served from, and whether the user may
create anything (an editor in some project), asked only by the pages that show it."""

from django.utils.functional import SimpleLazyObject

from evstudy.web.finders import plotly_static_path
from evstudy.web.roles import VIEWER_NOTE, may_create


def web(request):
    user = getattr(request, "user", None)
    return {
        "plotly_js": plotly_static_path(),
        "may_create": SimpleLazyObject(
            lambda: user is not None and user.is_authenticated and may_create(user)
        ),
        "viewer_note": VIEWER_NOTE,
    }
