// Draws every chart of a page from the specs in <script id="chart-specs" type="application/json">.
// A spec: {id, title, layout, traces: [plotly traces], fetch: [{url, traces: [{x, y, name, ...}]}]}
// where fetched traces name series of /api/v1/runs/<uuid>/series/ (x defaults to time_s). Per-step
// series have one value fewer than the samples, so x is cut to the length of y.
(function () {
  "use strict";
  var config = { responsive: true, displaylogo: false };

  function seriesOf(body) {
    var part = body.parts && body.parts[0];
    return part ? part.series : {};
  }

  function fetched(spec) {
    return Promise.all((spec.fetch || []).map(function (source) {
      return fetch(source.url, { credentials: "same-origin", headers: { Accept: "application/json" } })
        .then(function (response) {
          if (!response.ok) { throw new Error(source.url + ": HTTP " + response.status); }
          return response.json();
        })
        .then(function (body) {
          var series = seriesOf(body);
          return source.traces.map(function (trace) {
            var y = series[trace.y] || [];
            var x = (series[trace.x || "time_s"] || []).slice(0, y.length);
            var scale = trace.scale || 1;
            var out = Object.assign({ type: "scatter", mode: "lines" }, trace);
            delete out.scale;
            out.x = x;
            out.y = scale === 1 ? y : y.map(function (v) { return v === null ? null : v * scale; });
            return out;
          });
        });
    })).then(function (lists) { return [].concat.apply([], lists); });
  }

  function draw(spec) {
    var div = document.getElementById(spec.id);
    if (!div) { return Promise.resolve(); }
    return fetched(spec).then(function (extra) {
      var traces = (spec.traces || []).concat(extra);
      var layout = Object.assign({ title: { text: spec.title }, margin: { t: 50, r: 20 },
                                    legend: { orientation: "h", x: 0, y: -0.22, yanchor: "top" } }, spec.layout || {});
      return Plotly.newPlot(div, traces, layout, config);
    }).then(function () {
      div.setAttribute("data-rendered", "true");
    }).catch(function (error) {
      div.setAttribute("data-rendered", "error");
      div.textContent = "Chart could not be drawn: " + error.message;
    });
  }

  document.addEventListener("DOMContentLoaded", function () {
    var node = document.getElementById("chart-specs");
    if (!node) { return; }
    var specs = JSON.parse(node.textContent);
    Promise.all(specs.map(draw)).then(function () {
      document.body.setAttribute("data-charts", "done");
    });
  });
})();
