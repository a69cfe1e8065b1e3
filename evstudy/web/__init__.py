"""The browser pages' shell: base template, login, the stylesheet and scripts, the vendored
plotly.js and the server-timing header. The pages themselves live in their apps."""
