"""Template context every page needs: where plotly.js is served from."""

from evstudy.web.finders import plotly_static_path


def web(request):
    return {"plotly_js": plotly_static_path()}
