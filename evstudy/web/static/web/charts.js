// Draws every chart of a page from the specs in <script id="chart-specs" type="application/json">.
//
// A spec: {id, title, layout, traces: [plotly traces], fetch: [{url, shift_s, start_s, traces}],
//          panels: [{title, weight, yaxis}], columns, shared}
// - fetched traces name series of /api/v1/runs/<uuid>/series/ (x defaults to time_s; "scale"
//   multiplies y, "minus" names a series subtracted from y). Per-step series have one value
//   fewer than the samples, so x is cut to the length of y. A source's "shift_s" is subtracted
//   from x (a test plotted from its pedal step) and points before "start_s" are left out.
// - panels are small multiples: a trace's "panel" is the index of its panel; panels sit in
//   "columns" columns (one on a narrow chart), top to bottom, weighted in height; "shared" is
//   "x" (the default) or "xy", the axes the panels share. layout.xaxis / yaxis apply to every
//   panel, a panel's own yaxis over them.
//
// Every text is escaped before plotly sees it (plotly renders a subset of HTML in titles,
// names, tick labels and hover text), so a name is shown as written and never becomes markup.
// The legend goes right of the plot when the plot keeps its width there, else below it, and
// the chart grows so that the plot keeps its height beside the legend. Each chart downloads as
// PNG, SVG and its drawn data as CSV from the mode bar.
(function () {
  "use strict";
  var NARROW_PX = 600; // a narrower chart puts its panels in one column
  var REDRAW_PX = 60; // a chart this much wider or narrower than when drawn is drawn again
  var PLOT_BESIDE_LEGEND_PX = 440; // the least plot width left of a legend on the right
  var MIN_PLOT_PX = 240; // the least plot height of a chart without panels
  var PANEL_PX = 130; // height per unit of panel weight
  var PANEL_GAP_PX = 34; // between panel rows: the panel's title and the tick labels above
  var TEMPLATES = { hovertemplate: true, texttemplate: true }; // ours, markup meant
  var FORMULA_STARTS = /^[=+\-@\t\r]/; // spreadsheet formulas (as evstudy.exports)

  var loaded = {};

  function seriesOf(url) {
    if (!loaded[url]) {
      loaded[url] = fetch(url, { credentials: "same-origin", headers: { Accept: "application/json" } })
        .then(function (response) {
          if (!response.ok) { throw new Error(url + ": HTTP " + response.status); }
          return response.json();
        })
        .then(function (body) {
          var part = body.parts && body.parts[0];
          return part ? part.series : {};
        });
    }
    return loaded[url];
  }

  function fetchedTrace(source, series, trace) {
    var y = series[trace.y] || [];
    var minus = trace.minus ? series[trace.minus] || [] : null;
    var scale = trace.scale || 1;
    var shift = source.shift_s || 0;
    var start = source.start_s === undefined ? -Infinity : source.start_s;
    var time = series[trace.x || "time_s"] || [];
    var out = Object.assign({ type: "scatter", mode: "lines" }, trace, { x: [], y: [] });
    delete out.scale;
    delete out.minus;
    for (var i = 0; i < y.length && i < time.length; i++) {
      var x = time[i] - shift;
      if (x < start) { continue; }
      var v = y[i];
      if (v !== null && minus) { v = minus[i] === null || minus[i] === undefined ? null : v - minus[i]; }
      out.x.push(x);
      out.y.push(v === null ? null : v * scale);
    }
    return out;
  }

  function fetched(spec) {
    return Promise.all((spec.fetch || []).map(function (source) {
      return seriesOf(source.url).then(function (series) {
        return source.traces.map(function (trace) { return fetchedTrace(source, series, trace); });
      });
    })).then(function (lists) { return [].concat.apply([], lists); });
  }

  // ---------------------------------------------------------------------------------------
  // Text

  function escapeText(text) {
    return text.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
  }

  // A copy of ``value`` with every string escaped but plotly's templates (our own text).
  function escaped(value, key) {
    if (typeof value === "string") { return TEMPLATES[key] ? value : escapeText(value); }
    if (Array.isArray(value)) { return value.map(function (item) { return escaped(item, key); }); }
    if (value && typeof value === "object") {
      var out = {};
      Object.keys(value).forEach(function (k) { out[k] = escaped(value[k], k); });
      return out;
    }
    return value;
  }

  // Escaped text broken into lines of about ``chars`` characters (plotly never wraps a title).
  function wrapped(text, chars) {
    var lines = [""];
    text.split(" ").forEach(function (word) {
      var last = lines.length - 1;
      if (lines[last] && (lines[last] + " " + word).length > chars) { lines.push(word); }
      else { lines[last] = lines[last] ? lines[last] + " " + word : word; }
    });
    return lines;
  }

  function axisTitle(axis) {
    var title = axis && axis.title;
    return (title && (typeof title === "string" ? title : title.text)) || "";
  }

  // ---------------------------------------------------------------------------------------
  // Panels (small multiples)

  function axisName(prefix, k) { return prefix + (k === 1 ? "" : k); }

  function panelled(spec, traces, layout, width) {
    var panels = spec.panels;
    var n = panels.length;
    var columns = width < NARROW_PX ? 1 : Math.max(1, Math.min(spec.columns || 1, n));
    var rows = Math.ceil(n / columns);
    var shared = spec.shared || "x";
    var weights = [];
    for (var r = 0; r < rows; r++) {
      var row = panels.slice(r * columns, (r + 1) * columns);
      weights.push(Math.max.apply(null, row.map(function (p) { return p.weight || 1; })));
    }
    var total = weights.reduce(function (a, b) { return a + b; }, 0);
    var height = Math.round(total * PANEL_PX + (rows - 1) * PANEL_GAP_PX + 130);
    var gap = PANEL_GAP_PX / (height - 130);
    var usable = 1 - gap * (rows - 1);
    var xgap = columns > 1 ? 0.08 : 0;
    var base = { x: layout.xaxis || {}, y: layout.yaxis || {} };
    delete layout.xaxis;
    delete layout.yaxis;
    layout.annotations = (layout.annotations || []).slice();
    var top = 1;
    panels.forEach(function (panel, i) {
      var k = i + 1;
      var r = Math.floor(i / columns);
      var c = i % columns;
      if (c === 0 && r > 0) { top -= (weights[r - 1] / total) * usable + gap; }
      var bottom = Math.max(0, top - (weights[r] / total) * usable);
      var left = c / columns + (c > 0 ? xgap / 2 : 0);
      var right = (c + 1) / columns - (c < columns - 1 ? xgap / 2 : 0);
      var below = i + columns < n; // another panel under this one
      var x = Object.assign({}, base.x, { domain: [left, right], anchor: axisName("y", k) });
      var y = Object.assign({}, base.y, panel.yaxis || {}, { domain: [bottom, top], anchor: axisName("x", k) });
      if (below) {
        delete x.title;
        if (shared.indexOf("x") >= 0) { x.showticklabels = false; }
      }
      if (k > 1 && shared.indexOf("x") >= 0) { x.matches = "x"; }
      if (k > 1 && shared.indexOf("y") >= 0) { y.matches = "y"; }
      if (c > 0 && !panel.yaxis) { delete y.title; }
      layout[axisName("xaxis", k)] = x;
      layout[axisName("yaxis", k)] = y;
      if (panel.title) {
        layout.annotations.push({
          text: panel.title, showarrow: false, font: { size: 12 },
          xref: axisName("x", k) + " domain", yref: axisName("y", k) + " domain",
          x: 0, y: 1, xanchor: "left", yanchor: "bottom",
        });
      }
    });
    traces.forEach(function (trace) {
      var k = (trace.panel || 0) + 1;
      trace.xaxis = axisName("x", k);
      trace.yaxis = axisName("y", k);
    });
    return { height: height, minPlotPx: height - 130 };
  }

  // ---------------------------------------------------------------------------------------
  // Legend

  function legendEntries(traces, layout) {
    var shown = traces.filter(function (t) { return t.showlegend !== false && t.name; });
    if (layout.showlegend === false || (shown.length < 2 && layout.showlegend !== true)) { return null; }
    return shown;
  }

  function placeLegend(traces, layout, width) {
    var shown = legendEntries(traces, layout);
    if (!shown) { return; }
    // about 7 px a character at plotly's 12 px font, and the line sample before the text
    var longest = Math.max.apply(null, shown.map(function (t) { return String(t.name).length; }));
    var legendPx = 7 * longest + 50;
    var place;
    if (width - legendPx >= PLOT_BESIDE_LEGEND_PX) {
      place = { orientation: "v", xref: "container", x: 1, xanchor: "right", y: 1, yanchor: "top" };
    } else {
      place = { orientation: "h", x: 0, xanchor: "left", yref: "container", y: 0, yanchor: "bottom" };
    }
    layout.legend = Object.assign(place, { maxheight: 1 }, layout.legend || {});
  }

  // ---------------------------------------------------------------------------------------
  // Downloads

  function fileName(spec) {
    var slug = String(spec.title || spec.id).toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "");
    return slug || spec.id;
  }

  function csvCell(value) {
    if (value === null || value === undefined) { return ""; }
    if (typeof value !== "string") { return String(value); }
    var text = FORMULA_STARTS.test(value) ? "'" + value : value;
    return /[",\n\r]/.test(text) ? '"' + text.replace(/"/g, '""') + '"' : text;
  }

  function categoryAt(values, i) {
    // a multicategory axis holds one array per level
    if (Array.isArray(values[0])) { return values.map(function (level) { return level[i]; }).join(" / "); }
    return values[i];
  }

  // The drawn data in long form: one row per point of every trace (and its panel).
  function csvOf(spec, traces) {
    var panels = spec.panels || [];
    var layout = spec.layout || {};
    var grid = traces.some(function (t) { return t.z; });
    var header = (panels.length ? ["panel"] : []).concat(
      ["series", axisTitle(layout.xaxis) || "x", axisTitle(layout.yaxis) || "y"], grid ? ["z"] : []);
    var rows = [header];
    traces.forEach(function (trace) {
      var lead = panels.length ? [(panels[trace.panel || 0] || {}).title || ""] : [];
      lead.push(trace.name || "");
      var x = trace.x || [];
      var y = trace.y || [];
      if (trace.z) {
        trace.z.forEach(function (values, j) {
          values.forEach(function (z, i) { rows.push(lead.concat([categoryAt(x, i), categoryAt(y, j), z])); });
        });
        return;
      }
      var length = Array.isArray(x[0]) ? x[0].length : x.length;
      for (var i = 0; i < Math.max(length, y.length); i++) {
        if (x[i] === null && y[i] === null) { continue; } // the gap between two curves
        rows.push(lead.concat([categoryAt(x, i), y[i]], grid ? [""] : []));
      }
    });
    return rows.map(function (row) { return row.map(csvCell).join(","); }).join("\n") + "\n";
  }

  function save(text, name, type) {
    var url = URL.createObjectURL(new Blob([text], { type: type }));
    var link = document.createElement("a");
    link.href = url;
    link.download = name;
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(function () { URL.revokeObjectURL(url); }, 1000);
  }

  function configOf(spec, traces) {
    var name = fileName(spec);
    return {
      responsive: true,
      displaylogo: false,
      modeBarButtonsToRemove: ["select2d", "lasso2d"],
      toImageButtonOptions: { format: "png", filename: name, scale: 2 },
      modeBarButtonsToAdd: [
        {
          name: "download-svg",
          title: "Download plot as an SVG",
          icon: Plotly.Icons["camera-retro"],
          click: function (gd) { Plotly.downloadImage(gd, { format: "svg", filename: name }); },
        },
        {
          name: "download-csv",
          title: "Download data as CSV",
          icon: Plotly.Icons.disk,
          click: function () { save(csvOf(spec, traces), name + ".csv", "text/csv"); },
        },
      ],
    };
  }

  // ---------------------------------------------------------------------------------------

  function layoutOf(spec, traces, width) {
    var layout = Object.assign({}, spec.layout || {});
    layout.margin = Object.assign({ r: 20, b: 50 }, layout.margin || {});
    var size = spec.panels ? panelled(spec, traces, layout, width) : { height: 0, minPlotPx: MIN_PLOT_PX };
    size.height = Math.max(size.height, layout.height || 0);
    delete layout.height; // the div's, below
    placeLegend(traces, layout, width);
    size.layout = layout;
    return size;
  }

  // The chart's height is its div's (plotly takes it from there on every resize).
  function grow(div, px) {
    div.style.height = Math.ceil(px) + "px";
  }

  function heightOf(node) { return node ? node.getBoundingClientRect().height : 0; }

  // The bottom margin a legend below the plot needs: the x axes' tick labels and titles, then
  // the legend (plotly anchors the titles to the legend's top, whatever the ticks take).
  function marginBelow(div) {
    var top = div.getBoundingClientRect().top;
    var plotBottom = div._fullLayout.height - div._fullLayout._size.b;
    var ticks = 0;
    div.querySelectorAll(".xaxislayer-above").forEach(function (layer) {
      var box = layer.getBoundingClientRect();
      if (box.height) { ticks = Math.max(ticks, box.bottom - top - plotBottom); }
    });
    var title = 0;
    div.querySelectorAll("[class^=g-x][class$=title]").forEach(function (node) { title = Math.max(title, heightOf(node)); });
    return Math.ceil(Math.max(ticks, 0) + (title ? title + 14 : 4) + heightOf(div.querySelector(".legend")) + 6);
  }

  function settle(div, minPlotPx) {
    var legend = div._fullLayout.showlegend && div._fullLayout.legend;
    var moved = Promise.resolve();
    if (legend && legend.yref === "container") {
      var margin = marginBelow(div);
      if (Math.abs(margin - div._fullLayout.margin.b) > 1) { moved = Plotly.relayout(div, { "margin.b": margin }); }
    }
    return moved.then(function () {
      // the legend took its room: give the plot back its height
      var short = minPlotPx - div._fullLayout._size.h;
      if (short > 0) {
        grow(div, div._fullLayout.height + short);
        return Plotly.Plots.resize(div);
      }
    });
  }

  function draw(spec) {
    var div = document.getElementById(spec.id);
    if (!div) { return Promise.resolve(); }
    return fetched(spec).then(function (extra) {
      var traces = (spec.traces || []).concat(extra).map(function (t) { return Object.assign({}, t); });
      var width = div.clientWidth || window.innerWidth;
      div.setAttribute("data-width", width);
      var planned = layoutOf(spec, traces, width);
      var layout = escaped(planned.layout);
      // the title from the top down, over the panels' own titles
      var lines = wrapped(escapeText(spec.title || ""), Math.floor((width - 40) / 9.5));
      // (plotly anchors a title of several lines a line higher)
      var pad = lines.length > 1 ? 24 : 12;
      layout.title = { text: lines.join("<br>"), yref: "container", y: 1, yanchor: "top", pad: { t: pad } };
      layout.margin.t = 7 + 22 * lines.length + (spec.panels ? 26 : 14);
      var legendChars = Math.floor((width - 130) / 6); // right of the y axis and the line sample
      var drawnTraces = escaped(traces).map(function (t) {
        delete t.panel;
        if (t.name && layout.legend && layout.legend.orientation === "h") {
          t.name = wrapped(t.name, legendChars).join("<br>");
        }
        return t;
      });
      if (planned.height > div.clientHeight) { grow(div, planned.height); }
      return Plotly.newPlot(div, drawnTraces, layout, configOf(spec, traces)).then(function () {
        return settle(div, planned.minPlotPx);
      });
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
    // plotly stretches a chart to a new width; a much wider or narrower one is drawn again,
    // its legend and panels placed for the width it has now
    var waiting = null;
    window.addEventListener("resize", function () {
      clearTimeout(waiting);
      waiting = setTimeout(function () {
        specs.forEach(function (spec) {
          var div = document.getElementById(spec.id);
          if (div && Math.abs(div.clientWidth - Number(div.getAttribute("data-width"))) > REDRAW_PX) {
            Plotly.purge(div);
            div.style.height = "";
            draw(spec);
          }
        });
      }, 250);
    });
  });
})();
